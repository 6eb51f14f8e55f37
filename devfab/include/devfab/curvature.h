// Principal curvatures and directions of a triangle surface at a chosen scale: a degree-2
// jet (Cazals and Pouget 2005, CGAL Monge_via_jet_fitting) fitted per vertex to the points
// of a neighbourhood whose radius is a multiple of the mean edge length, then averaged per
// face as curvature tensors. The anisotropy 1 - |k_min| / |k_max| (thesis 4.2.1) tells where
// the curvature directions matter.
#pragma once

#include "devfab/surface.h"

#include <Eigen/Core>
#include <vector>

namespace devfab {

struct CurvatureOptions {
  // Neighbourhood radius in mean edge lengths (the "low scale" of thesis 4.2.1).
  double radius_factor = 2.5;
  // Degree of the fitted jet (2 to 4); degree d needs (d + 1)(d + 2) / 2 points at least.
  int jet_degree = 4;
  // The neighbourhood grows ring by ring until it holds at least this many points.
  std::size_t minimum_points = 20;
  // Curvatures below flat_threshold / (bounding-box diagonal) count as zero (flat).
  double flat_threshold = 1e-3;
};

// "Major" is the principal curvature of larger magnitude, "minor" the smaller one; the
// signs follow the outward normal (positive on a convex surface).
struct Curvature {
  double radius = 0.0;  // the neighbourhood radius used
  // Vertices whose neighbourhood has fewer than 6 points (tiny components): left flat.
  std::size_t unfitted_vertices = 0;
  std::vector<Eigen::Vector3d> vertex_normal;
  std::vector<Eigen::Vector3d> vertex_major_direction;
  std::vector<double> vertex_major_curvature;
  std::vector<double> vertex_minor_curvature;

  std::vector<Eigen::Vector3d> face_major_direction;  // unit, in the face plane
  std::vector<Eigen::Vector3d> face_minor_direction;
  std::vector<double> face_major_curvature;
  std::vector<double> face_minor_curvature;
  std::vector<double> face_anisotropy;  // in [0, 1]
};

Curvature compute_curvature(const TriangleSurface& surface, const CurvatureOptions& options = {});

// Area-weighted unit vertex normals (also used by the field and the graph).
std::vector<Eigen::Vector3d> vertex_normals(const TriangleSurface& surface);

}  // namespace devfab
