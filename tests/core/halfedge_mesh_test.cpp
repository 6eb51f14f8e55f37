// Tests of HalfedgeMesh: measures against analytic values, navigation invariants, round
// trips, and the validation report on hand-made broken meshes.
#include "fabcore/error.h"
#include "fabcore/halfedge_mesh.h"
#include "test_meshes.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <string>
#include <utility>
#include <vector>

namespace {

using fabcore::HalfedgeMesh;
using fabcore::Index;
using fabcore::MeshData;
using fabcore::MeshReport;
using Edge = std::pair<Index, Index>;
namespace meshes = fabcore::test_meshes;
constexpr double pi = meshes::pi;

// Names of the defect lists that are not empty, to check that a broken mesh shows exactly
// the defect it was built with.
std::vector<std::string> defect_kinds(const MeshReport& report) {
  std::vector<std::string> kinds;
  if (!report.non_finite_vertices.empty()) kinds.push_back("non_finite_vertices");
  if (!report.out_of_range_faces.empty()) kinds.push_back("out_of_range_faces");
  if (!report.degenerate_faces.empty()) kinds.push_back("degenerate_faces");
  if (!report.duplicate_faces.empty()) kinds.push_back("duplicate_faces");
  if (!report.non_manifold_edges.empty()) kinds.push_back("non_manifold_edges");
  if (!report.non_manifold_vertices.empty()) kinds.push_back("non_manifold_vertices");
  if (!report.inconsistent_edges.empty()) kinds.push_back("inconsistent_edges");
  if (!report.isolated_vertices.empty()) kinds.push_back("isolated_vertices");
  return kinds;
}

using Kinds = std::vector<std::string>;

std::vector<Index> polygon(const MeshData& data, std::size_t f) {
  return {data.face_vertices.begin() + data.face_offsets[f],
          data.face_vertices.begin() + data.face_offsets[f + 1]};
}

// Reverses polygon f in place.
void flip_face(MeshData& data, std::size_t f) {
  std::reverse(data.face_vertices.begin() + data.face_offsets[f],
               data.face_vertices.begin() + data.face_offsets[f + 1]);
}

MeshData flipped(MeshData data) {
  for (std::size_t f = 0; f < data.num_faces(); ++f) flip_face(data, f);
  return data;
}

std::vector<Edge> sorted_face_edges(const MeshData& data, std::size_t f) {
  const std::vector<Index> v = polygon(data, f);
  std::vector<Edge> edges;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Index a = v[i], b = v[(i + 1) % v.size()];
    edges.emplace_back(std::min(a, b), std::max(a, b));
  }
  std::sort(edges.begin(), edges.end());
  return edges;
}

// Invariants of any half-edge mesh built from `data`.
void expect_navigation_invariants(const MeshData& data) {
  const HalfedgeMesh mesh = HalfedgeMesh::from_data(data);
  ASSERT_EQ(mesh.num_faces(), data.num_faces());
  ASSERT_EQ(mesh.num_vertices(), data.num_vertices());
  std::size_t boundary_halfedges = 0;
  for (Index h = 0; h < mesh.num_halfedges(); ++h) {
    ASSERT_EQ(mesh.next(mesh.prev(h)), h);
    ASSERT_EQ(mesh.prev(mesh.next(h)), h);
    ASSERT_EQ(mesh.opposite(mesh.opposite(h)), h);
    ASSERT_NE(mesh.opposite(h), h);
    ASSERT_EQ(mesh.from_vertex(mesh.next(h)), mesh.to_vertex(h));
    ASSERT_EQ(mesh.face(mesh.next(h)), mesh.face(h));
    ASSERT_NE(mesh.from_vertex(h), mesh.to_vertex(h));
    ASSERT_FALSE(mesh.is_boundary_halfedge(h) && mesh.is_boundary_halfedge(mesh.opposite(h)));
    if (mesh.is_boundary_halfedge(h)) ++boundary_halfedges;
  }
  for (Index e = 0; e < mesh.num_edges(); ++e)
    EXPECT_LT(mesh.from_vertex(mesh.edge_halfedge(e)), mesh.to_vertex(mesh.edge_halfedge(e)));

  std::size_t degree_sum = 0;
  for (Index f = 0; f < mesh.num_faces(); ++f) {
    const std::vector<Index> expected = polygon(data, f);
    // The loop closes after exactly as many steps as the polygon has vertices.
    Index h = mesh.face_halfedge(f);
    for (std::size_t step = 0; step < expected.size(); ++step) {
      EXPECT_EQ(mesh.face(h), f);
      h = mesh.next(h);
    }
    EXPECT_EQ(h, mesh.face_halfedge(f));
    EXPECT_EQ(mesh.face_degree(f), expected.size());
    EXPECT_EQ(mesh.face_vertices(f), expected);
    degree_sum += mesh.face_degree(f);
  }
  EXPECT_EQ(degree_sum + boundary_halfedges, mesh.num_halfedges());

  std::size_t valence_sum = 0, boundary_vertices = 0;
  for (Index v = 0; v < mesh.num_vertices(); ++v) {
    if (mesh.is_isolated(v)) {
      EXPECT_EQ(mesh.vertex_valence(v), 0u);
      continue;
    }
    EXPECT_EQ(mesh.from_vertex(mesh.vertex_halfedge(v)), v);
    if (mesh.is_boundary_vertex(v)) ++boundary_vertices;
    const std::vector<Index> ring = mesh.vertex_neighbours(v);
    EXPECT_EQ(ring.size(), mesh.vertex_valence(v));
    std::vector<Index> unique_ring = ring;
    std::sort(unique_ring.begin(), unique_ring.end());
    EXPECT_EQ(std::adjacent_find(unique_ring.begin(), unique_ring.end()), unique_ring.end());
    valence_sum += mesh.vertex_valence(v);
  }
  EXPECT_EQ(valence_sum, 2 * mesh.num_edges());
  // On a manifold every boundary vertex has exactly one outgoing boundary half-edge.
  EXPECT_EQ(boundary_vertices, boundary_halfedges);
}

// Largest circumradius over the triangles.
double max_circumradius(const MeshData& data) {
  double largest = 0.0;
  for (std::size_t f = 0; f < data.num_faces(); ++f) {
    const std::vector<Index> v = polygon(data, f);
    const Eigen::Vector3d &a = data.positions[v[0]], &b = data.positions[v[1]],
                          &c = data.positions[v[2]];
    const double twice_area = (b - a).cross(c - a).norm();
    largest = std::max(largest, (a - b).norm() * (b - c).norm() * (c - a).norm() / (2.0 * twice_area));
  }
  return largest;
}

MeshData moebius_strip(Index segments) {
  MeshData data;
  for (Index i = 0; i < segments; ++i) {
    const double theta = 2.0 * pi * i / segments;
    const Eigen::Vector3d radial(std::cos(theta), std::sin(theta), 0.0);
    const Eigen::Vector3d across = std::cos(theta / 2) * radial + std::sin(theta / 2) * Eigen::Vector3d::UnitZ();
    data.positions.push_back(radial + 0.3 * across);  // 2i: top
    data.positions.push_back(radial - 0.3 * across);  // 2i + 1: bottom
  }
  for (Index i = 0; i < segments; ++i) {
    const Index top = 2 * i, bottom = 2 * i + 1;
    // After a full turn the strip comes back upside down: top meets bottom.
    const bool last = i + 1 == segments;
    const Index next_top = last ? 1 : 2 * (i + 1), next_bottom = last ? 0 : 2 * (i + 1) + 1;
    data.add_face({bottom, next_bottom, next_top});
    data.add_face({bottom, next_top, top});
  }
  return data;
}

// ---------------------------------------------------------------------------------------
// Generators

TEST(HalfedgeGenerators, ValidManifoldsWithExpectedBoundaries) {
  struct Case {
    const char* name;
    MeshData data;
    std::size_t boundary_loops;
  };
  const std::vector<Case> cases = {
      {"unit_cube_quads", meshes::unit_cube_quads(), 0},
      {"unit_cube", meshes::unit_cube(), 0},
      {"grid_plane", meshes::grid_plane(5, 3, 2.0, 1.0), 1},
      {"open_cylinder", meshes::open_cylinder(1.0, 2.0, 16, 4), 2},
      {"cone", meshes::cone(1.0, 2.0, 12), 1},
      {"capped cone", meshes::cone(1.0, 2.0, 12, true), 0},
      {"torus", meshes::torus(2.0, 0.5, 24, 12), 0},
      {"uv_sphere", meshes::uv_sphere(1.0, 16, 8), 0},
      {"icosphere", meshes::icosphere(1.0, 2), 0},
      {"disk", meshes::disk(1.0, 12, 3), 1},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const MeshReport report = fabcore::validate_mesh(c.data);
    EXPECT_TRUE(report.is_valid_manifold()) << report.summary();
    EXPECT_EQ(defect_kinds(report), Kinds{});
    EXPECT_EQ(report.boundary_loops, c.boundary_loops);
  }
}

// Closed convex surfaces: every face normal points away from an interior point.
TEST(HalfedgeGenerators, ClosedConvexSurfacesFaceOutwards) {
  struct Case {
    const char* name;
    MeshData data;
    Eigen::Vector3d inside;
  };
  const std::vector<Case> cases = {
      {"unit_cube_quads", meshes::unit_cube_quads(), {0.5, 0.5, 0.5}},
      {"unit_cube", meshes::unit_cube(), {0.5, 0.5, 0.5}},
      {"capped cone", meshes::cone(1.0, 2.0, 12, true), {0.0, 0.0, 0.5}},
      {"uv_sphere", meshes::uv_sphere(1.0, 16, 8), {0.0, 0.0, 0.0}},
      {"icosphere", meshes::icosphere(1.0, 3), {0.0, 0.0, 0.0}},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    for (std::size_t f = 0; f < c.data.num_faces(); ++f) {
      const std::vector<Index> v = polygon(c.data, f);
      Eigen::Vector3d normal = Eigen::Vector3d::Zero(), centroid = Eigen::Vector3d::Zero();
      for (std::size_t i = 0; i < v.size(); ++i) {
        normal += c.data.positions[v[i]].cross(c.data.positions[v[(i + 1) % v.size()]]);
        centroid += c.data.positions[v[i]] / static_cast<double>(v.size());
      }
      EXPECT_GT(normal.dot(centroid - c.inside), 0.0) << "face " << f;
    }
  }
}

TEST(HalfedgeGenerators, PlanarMeshesFacePlusZ) {
  for (const MeshData& data : {meshes::grid_plane(4, 3), meshes::disk(2.0, 10, 4)}) {
    for (std::size_t f = 0; f < data.num_faces(); ++f) {
      const std::vector<Index> v = polygon(data, f);
      const Eigen::Vector3d normal =
          (data.positions[v[1]] - data.positions[v[0]]).cross(data.positions[v[2]] - data.positions[v[0]]);
      EXPECT_GT(normal.z(), 0.0) << "face " << f;
    }
  }
}

TEST(HalfedgeGenerators, IcosphereCountsAndRadius) {
  for (int level = 0; level <= 3; ++level) {
    const MeshData data = meshes::icosphere(2.5, level);
    const std::size_t power = std::size_t{1} << (2 * level);
    EXPECT_EQ(data.num_vertices(), 10 * power + 2);
    EXPECT_EQ(data.num_faces(), 20 * power);
    for (const Eigen::Vector3d& p : data.positions) EXPECT_NEAR(p.norm(), 2.5, 1e-12);
  }
}

// ---------------------------------------------------------------------------------------
// Measures

TEST(HalfedgeMeasures, UnitCubeExact) {
  for (const MeshData& data : {meshes::unit_cube(), meshes::unit_cube_quads()}) {
    const HalfedgeMesh mesh = HalfedgeMesh::from_data(data);
    EXPECT_EQ(fabcore::surface_area(mesh), 6.0);
    EXPECT_EQ(fabcore::signed_volume(mesh), 1.0);
    EXPECT_EQ(fabcore::euler_characteristic(mesh), 2);
    EXPECT_EQ(fabcore::genus(mesh), 0);
    EXPECT_EQ(fabcore::boundary_loop_count(mesh), 0u);
    EXPECT_EQ(fabcore::connected_components(mesh), 1u);
    const fabcore::BoundingBox box = fabcore::bounding_box(mesh.positions());
    EXPECT_EQ(box.min, Eigen::Vector3d(0, 0, 0));
    EXPECT_EQ(box.max, Eigen::Vector3d(1, 1, 1));
    EXPECT_EQ(box.diagonal(), std::sqrt(3.0));
  }
}

TEST(HalfedgeMeasures, VolumeIndependentOfOriginAndSignedByOrientation) {
  const MeshData cube = meshes::translated(meshes::unit_cube(), {0.25, -3.0, 7.5});
  EXPECT_NEAR(fabcore::signed_volume(HalfedgeMesh::from_data(cube)), 1.0, 1e-12);
  EXPECT_EQ(fabcore::signed_volume(HalfedgeMesh::from_data(flipped(meshes::unit_cube()))), -1.0);
  const MeshData moved = meshes::translated(meshes::icosphere(1.0, 2), {10.0, 20.0, -30.0});
  const double at_origin = fabcore::signed_volume(HalfedgeMesh::from_data(meshes::icosphere(1.0, 2)));
  EXPECT_NEAR(fabcore::signed_volume(HalfedgeMesh::from_data(moved)), at_origin, 1e-10);
}

// The icosphere is inscribed in its sphere. A flat triangle with circumradius rho lies in
// a plane at distance d = sqrt(r^2 - rho^2) from the centre, and central projection onto
// the sphere enlarges area elements by at most (r / d)^2, so with the largest rho
//   4 pi r^2 (d / r)^2 <= area < 4 pi r^2,  4/3 pi r^3 (d / r)^3 <= volume < 4/3 pi r^3.
// Each level halves the arcs of the icosahedron's edges; the inner triangles grow a little
// relative to the corner ones, so rho / r * 2^level rises from 0.607 (the icosahedron) to
// a limit of about 0.764 and stays below 0.77. Hence the level alone bounds the relative
// errors by 0.77^2 / 4^level (area) and 1 - (1 - 0.77^2 / 4^level)^(3/2) (volume).
TEST(HalfedgeMeasures, IcosphereConvergesToSphere) {
  const double radius = 1.5;
  const double sphere_area = 4.0 * pi * radius * radius;
  const double sphere_volume = 4.0 / 3.0 * pi * radius * radius * radius;
  double previous_area_error = 0.0, previous_volume_error = 0.0;
  for (int level = 0; level <= 4; ++level) {
    SCOPED_TRACE("level " + std::to_string(level));
    const MeshData data = meshes::icosphere(radius, level);
    const HalfedgeMesh mesh = HalfedgeMesh::from_data(data);
    const double rho = max_circumradius(data) / radius;
    const double scaled_rho = rho * std::pow(2.0, level);
    EXPECT_GE(scaled_rho, 0.607);
    EXPECT_LT(scaled_rho, 0.77);
    const double squared_cosine = 1.0 - rho * rho;
    const double level_squared_cosine = 1.0 - 0.77 * 0.77 / std::pow(4.0, level);
    const double area = fabcore::surface_area(mesh), volume = fabcore::signed_volume(mesh);
    EXPECT_LT(area, sphere_area);
    EXPECT_GE(area, sphere_area * squared_cosine);
    EXPECT_GE(area, sphere_area * level_squared_cosine);
    EXPECT_LT(volume, sphere_volume);
    EXPECT_GE(volume, sphere_volume * std::pow(squared_cosine, 1.5));
    EXPECT_GE(volume, sphere_volume * std::pow(level_squared_cosine, 1.5));
    const double area_error = 1.0 - area / sphere_area, volume_error = 1.0 - volume / sphere_volume;
    std::printf("icosphere level %d: rho*2^level %.4f, relative area error %.3e (bound %.3e), "
                "volume error %.3e (bound %.3e)\n",
                level, scaled_rho, area_error, 1.0 - level_squared_cosine, volume_error,
                1.0 - std::pow(level_squared_cosine, 1.5));
    if (level >= 2) {
      EXPECT_NEAR(previous_area_error / area_error, 4.0, 0.4);
      EXPECT_NEAR(previous_volume_error / volume_error, 4.0, 0.4);
    }
    previous_area_error = area_error;
    previous_volume_error = volume_error;
    EXPECT_EQ(fabcore::euler_characteristic(mesh), 2);
    EXPECT_EQ(fabcore::genus(mesh), 0);
  }
}

TEST(HalfedgeMeasures, UvSphereIsGenusZero) {
  const HalfedgeMesh mesh = HalfedgeMesh::from_data(meshes::uv_sphere(1.0, 20, 10));
  EXPECT_EQ(fabcore::euler_characteristic(mesh), 2);
  EXPECT_EQ(fabcore::genus(mesh), 0);
  EXPECT_EQ(fabcore::boundary_loop_count(mesh), 0u);
  EXPECT_GT(fabcore::signed_volume(mesh), 0.0);
}

TEST(HalfedgeMeasures, TorusIsGenusOne) {
  const double major = 2.0, minor = 0.5;
  double previous_error = 0.0;
  for (Index n : {32u, 64u}) {
    const HalfedgeMesh mesh = HalfedgeMesh::from_data(meshes::torus(major, minor, 2 * n, n));
    EXPECT_EQ(fabcore::euler_characteristic(mesh), 0);
    EXPECT_EQ(fabcore::genus(mesh), 1);
    EXPECT_EQ(fabcore::boundary_loop_count(mesh), 0u);
    EXPECT_EQ(fabcore::connected_components(mesh), 1u);
    // Second-order convergence of the area to 4 pi^2 R r: doubling the resolution
    // divides the error by about 4.
    const double error = std::abs(fabcore::surface_area(mesh) / (4.0 * pi * pi * major * minor) - 1.0);
    EXPECT_LT(error, 0.01);
    if (previous_error > 0.0) {
      EXPECT_NEAR(previous_error / error, 4.0, 0.4);
    }
    previous_error = error;
  }
}

TEST(HalfedgeMeasures, OpenCylinderHasTwoBoundaryLoops) {
  const double radius = 0.7, height = 2.0;
  const Index segments = 24;
  const HalfedgeMesh mesh = HalfedgeMesh::from_data(meshes::open_cylinder(radius, height, segments, 5));
  EXPECT_EQ(fabcore::boundary_loop_count(mesh), 2u);
  EXPECT_EQ(fabcore::euler_characteristic(mesh), 0);
  EXPECT_EQ(fabcore::genus(mesh), 0);
  // Lateral area of the inscribed prism: perimeter of the polygon times the height.
  const double expected = segments * 2.0 * radius * std::sin(pi / segments) * height;
  EXPECT_NEAR(fabcore::surface_area(mesh), expected, 1e-12 * expected);
}

TEST(HalfedgeMeasures, DiskAndGridHaveOneBoundaryLoop) {
  const double radius = 1.3;
  const Index segments = 18;
  const HalfedgeMesh disk = HalfedgeMesh::from_data(meshes::disk(radius, segments, 4));
  EXPECT_EQ(fabcore::boundary_loop_count(disk), 1u);
  EXPECT_EQ(fabcore::euler_characteristic(disk), 1);
  EXPECT_EQ(fabcore::genus(disk), 0);
  const double polygon_area = 0.5 * segments * radius * radius * std::sin(2.0 * pi / segments);
  EXPECT_NEAR(fabcore::surface_area(disk), polygon_area, 1e-12 * polygon_area);

  const HalfedgeMesh grid = HalfedgeMesh::from_data(meshes::grid_plane(7, 4, 3.0, 2.0));
  EXPECT_EQ(fabcore::boundary_loop_count(grid), 1u);
  EXPECT_EQ(fabcore::euler_characteristic(grid), 1);
  EXPECT_NEAR(fabcore::surface_area(grid), 6.0, 1e-12);
  const fabcore::BoundingBox box = fabcore::bounding_box(grid.positions());
  EXPECT_EQ(box.extent(), Eigen::Vector3d(3.0, 2.0, 0.0));
}

TEST(HalfedgeMeasures, OpenConeLateralArea) {
  const double radius = 1.0, height = 2.0;
  const Index segments = 12;
  const HalfedgeMesh mesh = HalfedgeMesh::from_data(meshes::cone(radius, height, segments));
  EXPECT_EQ(fabcore::boundary_loop_count(mesh), 1u);
  EXPECT_EQ(fabcore::genus(mesh), 0);
  // Each side is a triangle over a chord 2 r sin(pi/n), its apex height above the chord
  // being sqrt(h^2 + (r cos(pi/n))^2).
  const double chord = 2.0 * radius * std::sin(pi / segments);
  const double slant = std::hypot(height, radius * std::cos(pi / segments));
  const double expected = segments * 0.5 * chord * slant;
  EXPECT_NEAR(fabcore::surface_area(mesh), expected, 1e-12 * expected);
}

TEST(HalfedgeMeasures, TwoDisjointCubesAreTwoComponents) {
  MeshData data = meshes::unit_cube();
  meshes::append(data, meshes::translated(meshes::unit_cube(), {3.0, 0.0, 0.0}));
  const HalfedgeMesh mesh = HalfedgeMesh::from_data(data);
  std::vector<Index> component;
  EXPECT_EQ(fabcore::connected_components(mesh, &component), 2u);
  ASSERT_EQ(component.size(), 16u);
  for (Index v = 0; v < 16; ++v) EXPECT_EQ(component[v], v < 8 ? 0u : 1u);
  EXPECT_EQ(fabcore::euler_characteristic(mesh), 4);
  EXPECT_NEAR(fabcore::signed_volume(mesh), 2.0, 1e-12);
  EXPECT_THROW(fabcore::genus(mesh), fabcore::InputError);
}

TEST(HalfedgeMeasures, EmptyInputs) {
  EXPECT_THROW(fabcore::bounding_box({}), fabcore::InputError);
  const HalfedgeMesh empty = HalfedgeMesh::from_data(MeshData{});
  EXPECT_EQ(empty.num_vertices(), 0u);
  EXPECT_EQ(fabcore::surface_area(empty), 0.0);
  EXPECT_EQ(fabcore::connected_components(empty), 0u);
  EXPECT_THROW(fabcore::genus(empty), fabcore::InputError);
}

// ---------------------------------------------------------------------------------------
// Round trip and navigation

TEST(HalfedgeRoundTrip, ToDataGivesTheInputBack) {
  for (const MeshData& data : {meshes::unit_cube_quads(), meshes::icosphere(1.0, 1), meshes::open_cylinder(1, 1, 8, 2),
                               meshes::disk(1.0, 7, 2), meshes::torus(2.0, 1.0, 9, 5)}) {
    const MeshData back = HalfedgeMesh::from_data(data).to_data();
    EXPECT_EQ(back.positions, data.positions);
    EXPECT_EQ(back.face_offsets, data.face_offsets);
    EXPECT_EQ(back.face_vertices, data.face_vertices);
  }
}

TEST(HalfedgeNavigation, Invariants) {
  MeshData with_isolated = meshes::cone(1.0, 1.0, 7, true);
  with_isolated.positions.emplace_back(5.0, 5.0, 5.0);
  MeshData mixed = meshes::unit_cube_quads();
  meshes::append(mixed, meshes::translated(meshes::grid_plane(3, 2), {2.0, 0.0, 0.0}));
  const std::vector<std::pair<const char*, MeshData>> cases = {
      {"cube quads", meshes::unit_cube_quads()}, {"grid", meshes::grid_plane(4, 3)},
      {"cylinder", meshes::open_cylinder(1.0, 1.0, 10, 3)}, {"disk", meshes::disk(1.0, 9, 3)},
      {"torus", meshes::torus(2.0, 0.5, 12, 6)},           {"icosphere", meshes::icosphere(1.0, 2)},
      {"uv sphere", meshes::uv_sphere(1.0, 9, 5)},         {"cone", meshes::cone(1.0, 1.0, 5)},
      {"cone + isolated vertex", with_isolated},        {"cube + grid", mixed}};
  for (const auto& [name, data] : cases) {
    SCOPED_TRACE(name);
    expect_navigation_invariants(data);
  }
}

// Angle of q - p in the xy plane.
double angle_around(const Eigen::Vector3d& p, const Eigen::Vector3d& q) {
  return std::atan2(q.y() - p.y(), q.x() - p.x());
}

// Counter-clockwise turn from angle a to angle b, in (-pi, pi].
double turn(double a, double b) {
  double d = b - a;
  while (d <= -pi) d += 2 * pi;
  while (d > pi) d -= 2 * pi;
  return d;
}

TEST(HalfedgeNavigation, NeighboursCounterClockwise) {
  const HalfedgeMesh grid = HalfedgeMesh::from_data(meshes::grid_plane(4, 4));
  const auto id = [](Index i, Index j) { return j * 5 + i; };
  // Interior vertex: the ring turns once around, counter-clockwise, by steps below pi.
  {
    const Index v = id(2, 2);
    EXPECT_FALSE(grid.is_boundary_vertex(v));
    const std::vector<Index> ring = grid.vertex_neighbours(v);
    ASSERT_EQ(ring.size(), 6u);
    double total = 0.0;
    for (std::size_t i = 0; i < ring.size(); ++i) {
      const double step = turn(angle_around(grid.position(v), grid.position(ring[i])),
                               angle_around(grid.position(v), grid.position(ring[(i + 1) % ring.size()])));
      EXPECT_GT(step, 0.0);
      total += step;
    }
    EXPECT_NEAR(total, 2 * pi, 1e-12);
  }
  // Boundary vertex in the middle of the bottom side: from the right neighbour across the
  // faces to the left one, half a turn.
  {
    const Index v = id(2, 0);
    EXPECT_TRUE(grid.is_boundary_vertex(v));
    const std::vector<Index> ring = grid.vertex_neighbours(v);
    ASSERT_EQ(ring.size(), 4u);
    EXPECT_EQ(ring.front(), id(3, 0));
    EXPECT_EQ(ring.back(), id(1, 0));
    double total = 0.0;
    for (std::size_t i = 0; i + 1 < ring.size(); ++i) {
      const double step = turn(angle_around(grid.position(v), grid.position(ring[i])),
                               angle_around(grid.position(v), grid.position(ring[i + 1])));
      EXPECT_GT(step, 0.0);
      total += step;
    }
    EXPECT_NEAR(total, pi, 1e-12);
  }
  // On a sphere: consecutive neighbours a, b of v turn counter-clockwise about the outward normal.
  const HalfedgeMesh sphere = HalfedgeMesh::from_data(meshes::icosphere(1.0, 2));
  for (Index v = 0; v < sphere.num_vertices(); ++v) {
    const std::vector<Index> ring = sphere.vertex_neighbours(v);
    const Eigen::Vector3d& p = sphere.position(v);
    for (std::size_t i = 0; i < ring.size(); ++i) {
      const Eigen::Vector3d a = sphere.position(ring[i]) - p;
      const Eigen::Vector3d b = sphere.position(ring[(i + 1) % ring.size()]) - p;
      EXPECT_GT(a.cross(b).dot(p), 0.0) << "vertex " << v;
    }
  }
}

// ---------------------------------------------------------------------------------------
// Validation

TEST(HalfedgeValidation, NonManifoldEdge) {
  MeshData data;
  data.positions = {{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, -1, 0}, {0.5, 0, 1}};
  data.add_face({0, 1, 2});
  data.add_face({1, 0, 3});
  data.add_face({0, 1, 4});
  const MeshReport report = fabcore::validate_mesh(data);
  EXPECT_EQ(defect_kinds(report), Kinds{"non_manifold_edges"});
  EXPECT_EQ(report.non_manifold_edges, (std::vector<Edge>{{0, 1}}));
  EXPECT_FALSE(report.is_valid_manifold());
  try {
    HalfedgeMesh::from_data(data);
    ADD_FAILURE() << "from_data took a non-manifold edge";
  } catch (const fabcore::InputError& error) {
    EXPECT_NE(std::string(error.what()).find("1 non-manifold edge"), std::string::npos) << error.what();
    EXPECT_NE(std::string(error.what()).find("(0,1)"), std::string::npos) << error.what();
  }
}

// Two closed cones whose tips touch: every edge is fine, the tip has two fans.
TEST(HalfedgeValidation, BowtieVertex) {
  const Index segments = 8;
  const MeshData upper = meshes::translated(meshes::cone(1.0, 1.0, segments, true), {0.0, 0.0, -1.0});
  MeshData data = upper;
  // The second cone is the first turned by 180 degrees about the x axis, sharing the first
  // one's apex (vertex `segments`): its other vertices follow the first cone's.
  const Index offset = static_cast<Index>(data.positions.size());
  const auto second = [&](Index v) {
    return v == segments ? segments : v < segments ? offset + v : offset + v - 1;
  };
  for (Index v = 0; v < upper.num_vertices(); ++v)
    if (v != segments) {
      const Eigen::Vector3d& p = upper.positions[v];
      data.positions.emplace_back(p.x(), -p.y(), -p.z());
    }
  for (std::size_t f = 0; f < upper.num_faces(); ++f) {
    std::vector<Index> face = polygon(upper, f);
    for (Index& v : face) v = second(v);
    data.add_face(face);
  }
  const MeshReport report = fabcore::validate_mesh(data);
  EXPECT_EQ(defect_kinds(report), Kinds{"non_manifold_vertices"});
  EXPECT_EQ(report.non_manifold_vertices, std::vector<Index>{segments});
  EXPECT_EQ(report.boundary_loops, 0u);
  EXPECT_THROW(HalfedgeMesh::from_data(data), fabcore::InputError);
}

TEST(HalfedgeValidation, TrianglesTouchingAtOneVertex) {
  MeshData data;
  data.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {-1, 0, 0}, {0, -1, 0}};
  data.add_face({0, 1, 2});
  data.add_face({0, 3, 4});
  const MeshReport report = fabcore::validate_mesh(data);
  EXPECT_EQ(defect_kinds(report), Kinds{"non_manifold_vertices"});
  EXPECT_EQ(report.non_manifold_vertices, std::vector<Index>{0});
  EXPECT_THROW(HalfedgeMesh::from_data(data), fabcore::InputError);
}

TEST(HalfedgeValidation, FlippedFace) {
  MeshData data = meshes::unit_cube();
  flip_face(data, 5);
  const MeshReport report = fabcore::validate_mesh(data);
  EXPECT_EQ(defect_kinds(report), Kinds{"inconsistent_edges"});
  EXPECT_EQ(report.inconsistent_edges, sorted_face_edges(data, 5));
  EXPECT_EQ(report.boundary_loops, 0u);
  EXPECT_THROW(HalfedgeMesh::from_data(data), fabcore::InputError);
}

TEST(HalfedgeValidation, MoebiusStripCannotBeOriented) {
  const MeshData data = moebius_strip(12);
  const MeshReport report = fabcore::validate_mesh(data);
  EXPECT_EQ(defect_kinds(report), Kinds{"inconsistent_edges"});
  // Whichever way the faces are turned, one seam stays inconsistent.
  EXPECT_EQ(report.inconsistent_edges.size(), 1u);
  EXPECT_EQ(report.boundary_loops, 1u);
  EXPECT_THROW(HalfedgeMesh::from_data(data), fabcore::InputError);
}

TEST(HalfedgeValidation, DegenerateFaces) {
  // A repeated vertex: the face is left out of the topology, the cube stays closed.
  {
    MeshData data = meshes::unit_cube();
    data.add_face({0, 1, 1});
    const MeshReport report = fabcore::validate_mesh(data);
    EXPECT_EQ(defect_kinds(report), Kinds{"degenerate_faces"});
    EXPECT_EQ(report.degenerate_faces, std::vector<Index>{12});
    EXPECT_EQ(report.boundary_loops, 0u);
    EXPECT_THROW(HalfedgeMesh::from_data(data), fabcore::InputError);
  }
  // A zero-area triangle with distinct vertices, part of a valid disk.
  {
    MeshData data;
    data.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {1, 1, 0}};
    data.add_face({0, 1, 3});
    data.add_face({1, 2, 3});
    data.add_face({0, 2, 1});
    const MeshReport report = fabcore::validate_mesh(data);
    EXPECT_EQ(defect_kinds(report), Kinds{"degenerate_faces"});
    EXPECT_EQ(report.degenerate_faces, std::vector<Index>{2});
    EXPECT_EQ(report.boundary_loops, 1u);
    EXPECT_THROW(HalfedgeMesh::from_data(data), fabcore::InputError);
  }
  // Faces with fewer than three vertices.
  {
    MeshData data = meshes::unit_cube();
    data.add_face({0, 1});
    data.add_face(std::vector<Index>{});
    const MeshReport report = fabcore::validate_mesh(data);
    EXPECT_EQ(defect_kinds(report), Kinds{"degenerate_faces"});
    EXPECT_EQ(report.degenerate_faces, (std::vector<Index>{12, 13}));
    EXPECT_THROW(HalfedgeMesh::from_data(data), fabcore::InputError);
  }
}

// The area test is relative: a tiny mesh is fine, a sliver is caught only at a coarse tolerance.
TEST(HalfedgeValidation, AreaToleranceIsRelative) {
  MeshData tiny = meshes::unit_cube();
  for (Eigen::Vector3d& p : tiny.positions) p *= 1e-9;
  EXPECT_EQ(defect_kinds(fabcore::validate_mesh(tiny)), Kinds{});
  MeshData sliver;
  sliver.positions = {{0, 0, 0}, {1, 0, 0}, {0.5, 1e-6, 0}};
  sliver.add_face({0, 1, 2});
  // area 5e-7, sum of squared edge lengths about 1.5.
  EXPECT_TRUE(fabcore::validate_mesh(sliver).degenerate_faces.empty());
  EXPECT_TRUE(fabcore::validate_mesh(sliver, 1e-7).degenerate_faces.empty());
  EXPECT_EQ(fabcore::validate_mesh(sliver, 1e-6).degenerate_faces, std::vector<Index>{0});
}

TEST(HalfedgeValidation, DuplicateFaces) {
  // The same triangle twice with opposite orientations: the copy is the defect, what is
  // left is one triangle with one boundary loop.
  {
    MeshData data;
    data.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    data.add_face({0, 1, 2});
    data.add_face({0, 2, 1});
    const MeshReport report = fabcore::validate_mesh(data);
    EXPECT_EQ(defect_kinds(report), Kinds{"duplicate_faces"});
    EXPECT_EQ(report.duplicate_faces, std::vector<Index>{1});
    EXPECT_EQ(report.boundary_loops, 1u);
    EXPECT_THROW(HalfedgeMesh::from_data(data), fabcore::InputError);
  }
  // A cube face repeated with a rotated start: a duplicate, not three non-manifold edges.
  {
    MeshData data = meshes::unit_cube();
    const std::vector<Index> face = polygon(data, 4);
    data.add_face({face[1], face[2], face[0]});
    const MeshReport report = fabcore::validate_mesh(data);
    EXPECT_EQ(defect_kinds(report), Kinds{"duplicate_faces"});
    EXPECT_EQ(report.duplicate_faces, std::vector<Index>{12});
    EXPECT_THROW(HalfedgeMesh::from_data(data), fabcore::InputError);
  }
}

TEST(HalfedgeValidation, NonFiniteCoordinates) {
  MeshData data = meshes::unit_cube();
  data.positions[5].y() = std::numeric_limits<double>::quiet_NaN();
  data.positions[2].z() = -std::numeric_limits<double>::infinity();
  const MeshReport report = fabcore::validate_mesh(data);
  EXPECT_EQ(defect_kinds(report), Kinds{"non_finite_vertices"});
  EXPECT_EQ(report.non_finite_vertices, (std::vector<Index>{2, 5}));
  EXPECT_THROW(HalfedgeMesh::from_data(data), fabcore::InputError);
}

TEST(HalfedgeValidation, OutOfRangeIndices) {
  MeshData data = meshes::unit_cube();
  data.add_face({0, 1, 8});  // the cube has vertices 0..7
  data.add_face({0, fabcore::invalid_index, 2});
  const MeshReport report = fabcore::validate_mesh(data);
  EXPECT_EQ(defect_kinds(report), Kinds{"out_of_range_faces"});
  EXPECT_EQ(report.out_of_range_faces, (std::vector<Index>{12, 13}));
  EXPECT_EQ(report.boundary_loops, 0u);
  EXPECT_THROW(HalfedgeMesh::from_data(data), fabcore::InputError);
}

TEST(HalfedgeValidation, BrokenFaceOffsets) {
  MeshData data = meshes::unit_cube();
  data.face_offsets.push_back(1000);  // past the end of face_vertices
  data.face_offsets.push_back(3);     // before its start
  const MeshReport report = fabcore::validate_mesh(data);
  EXPECT_EQ(defect_kinds(report), Kinds{"out_of_range_faces"});
  EXPECT_EQ(report.out_of_range_faces, (std::vector<Index>{12, 13}));
  EXPECT_THROW(HalfedgeMesh::from_data(data), fabcore::InputError);
}

TEST(HalfedgeValidation, IsolatedVertexIsAllowed) {
  MeshData data = meshes::unit_cube();
  data.positions.emplace_back(9.0, 9.0, 9.0);
  const MeshReport report = fabcore::validate_mesh(data);
  EXPECT_EQ(defect_kinds(report), Kinds{"isolated_vertices"});
  EXPECT_EQ(report.isolated_vertices, std::vector<Index>{8});
  EXPECT_TRUE(report.is_valid_manifold());
  const HalfedgeMesh mesh = HalfedgeMesh::from_data(data);
  EXPECT_TRUE(mesh.is_isolated(8));
  EXPECT_FALSE(mesh.is_isolated(7));
  EXPECT_TRUE(mesh.vertex_neighbours(8).empty());
  EXPECT_EQ(fabcore::euler_characteristic(mesh), 2);
  EXPECT_EQ(fabcore::genus(mesh), 0);
  EXPECT_EQ(fabcore::connected_components(mesh), 2u);
}

TEST(HalfedgeValidation, SummaryListsCountsAndFirstOffenders) {
  MeshData data = meshes::icosphere(1.0, 1);
  for (Index v = 0; v < 7; ++v) data.positions[3 * v].x() = std::numeric_limits<double>::quiet_NaN();
  const std::string summary = fabcore::validate_mesh(data).summary();
  EXPECT_NE(summary.find("7 vertices with non-finite coordinates"), std::string::npos) << summary;
  EXPECT_NE(summary.find(": 0, 3, 6, 9, 12, ...\n"), std::string::npos) << summary;
  EXPECT_EQ(std::count(summary.begin(), summary.end(), '\n'), 1);
  EXPECT_EQ(fabcore::validate_mesh(meshes::unit_cube()).summary(), "no defects\n");
  EXPECT_EQ(fabcore::validate_mesh(meshes::open_cylinder(1, 1, 6, 1)).summary(),
            "no defects\n2 boundary loops\n");
}

// Random polygon soups, and valid meshes with random faces removed or flipped: validation
// and construction never crash, and from_data accepts exactly what validate_mesh passes.
TEST(HalfedgeValidation, RandomInputsNeverCrash) {
  std::mt19937 random(12345);
  int built_count = 0, rejected_count = 0;
  const auto check = [&](const MeshData& data) {
    const MeshReport report = fabcore::validate_mesh(data);
    bool built = false;
    try {
      const HalfedgeMesh mesh = HalfedgeMesh::from_data(data);
      built = true;
      EXPECT_EQ(fabcore::boundary_loop_count(mesh), report.boundary_loops);
      for (Index h = 0; h < mesh.num_halfedges(); ++h) ASSERT_EQ(mesh.next(mesh.prev(h)), h);
      EXPECT_EQ(mesh.to_data().face_vertices, data.face_vertices);
    } catch (const fabcore::InputError&) {
    }
    EXPECT_EQ(built, report.is_valid_manifold()) << report.summary();
    ++(built ? built_count : rejected_count);
  };
  for (int trial = 0; trial < 200; ++trial) {
    MeshData data;
    const Index vertex_count = random() % 12;
    for (Index v = 0; v < vertex_count; ++v)
      data.positions.emplace_back(random() % 3, random() % 3, random() % 3);
    const int face_count = static_cast<int>(random() % 10);
    for (int f = 0; f < face_count; ++f) {
      std::vector<Index> face(random() % 6);
      for (Index& v : face) v = static_cast<Index>(random() % (vertex_count + 2));
      data.add_face(face);
    }
    check(data);
  }
  // Holes punched at random: valid unless two holes touch at a vertex only. Then one
  // face flipped, never valid.
  const MeshData sphere = meshes::icosphere(1.0, 1);
  for (int trial = 0; trial < 100; ++trial) {
    MeshData data;
    data.positions = sphere.positions;
    const std::size_t flipped_face = trial < 50 ? sphere.num_faces() : random() % sphere.num_faces();
    for (std::size_t f = 0; f < sphere.num_faces(); ++f) {
      std::vector<Index> face = polygon(sphere, f);
      if (f == flipped_face) std::reverse(face.begin(), face.end());
      if (trial < 50 && random() % 20 == 0) continue;
      data.add_face(face);
    }
    check(data);
  }
  // Both outcomes occur, so both paths were exercised.
  EXPECT_GT(built_count, 20);
  EXPECT_GT(rejected_count, 20);
  std::printf("random soups: %d built, %d rejected\n", built_count, rejected_count);
}

}  // namespace
