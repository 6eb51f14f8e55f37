// Procedural test and example surfaces with known curvature: cylinder, cone, torus, disk,
// ellipsoid, square, saddle, helicoid band and capsule, triangulated with well-shaped (offset-row or ring) triangles and oriented
// with outward normals. Used by the tests, the benchmark and the shipped examples.
#pragma once

#include "fabcore/mesh_data.h"

namespace devfab {

// Open cylinder around the z axis, z in [0, height]; `around` vertices per ring, `rings`
// rings; every other ring is turned by half a step so the triangles are nearly equilateral.
fabcore::MeshData make_cylinder(double radius, double height, int around, int rings);
// Open truncated cone around the z axis, radius bottom_radius at z = 0 and top_radius at z = height.
fabcore::MeshData make_cone(double bottom_radius, double top_radius, double height, int around, int rings);
// Torus around the z axis (major radius `major`, tube radius `minor`), `around_major` x
// `around_minor` vertices; around_minor must be even.
fabcore::MeshData make_torus(double major, double minor, int around_major, int around_minor);
// Torus with about `faces` faces (R = 3, r = 1), for benchmarks.
fabcore::MeshData make_torus_with_faces(std::size_t faces);
// Flat disk in the z = 0 plane: a centre vertex and `rings` rings of 6 k vertices.
fabcore::MeshData make_disk(double radius, int rings);
// Ellipsoid with half-axes a, b, c: an icosahedron subdivided `subdivisions` times
// (20 * 4^subdivisions faces), projected to the sphere and scaled.
fabcore::MeshData make_ellipsoid(double a, double b, double c, int subdivisions);

// Flat square [0, side]^2 in the z = 0 plane, `cells` x `cells` squares each split by a
// diagonal, the diagonals alternating like a checkerboard.
fabcore::MeshData make_square(double side, int cells);
// The saddle z = curvature / 2 * (x^2 - y^2) over the square [-side/2, side/2]^2 (principal
// curvatures +-curvature at the centre), triangulated as make_square.
fabcore::MeshData make_saddle(double side, double curvature, int cells);
// A band of the helicoid (u cos v, u sin v, pitch v / (2 pi)) for u in [inner, outer] and v
// over `turns` turns: a ruled surface (rulings along u) that is not developable (Gaussian
// curvature -c^2 / (c^2 + u^2)^2 with c = pitch / (2 pi)). `across` vertices along u,
// `along` along v.
fabcore::MeshData make_helicoid_band(double inner, double outer, double pitch, double turns, int across, int along);
// Closed capsule around the z axis: a cylinder of the given radius and length between two
// hemispheres, rings of vertices spaced by about `spacing` along the profile, each ring with
// as many vertices as keep its triangles close to equilateral.
fabcore::MeshData make_capsule(double radius, double length, double spacing);

}  // namespace devfab
