// The field stage (thesis 4.2.1): principal curvatures and directions at a chosen scale,
// then a smooth 4-RoSy cross-field that follows them where the surface is anisotropic.
//
// Curvature: a degree-2 to 4 jet (Cazals and Pouget 2005, CGAL Monge_via_jet_fitting)
// fitted per vertex to the points of a neighbourhood whose radius is a multiple of the mean
// edge length, then averaged per face as curvature tensors. The anisotropy
// 1 - |k_min| / |k_max| tells where the curvature directions matter.
//
// Cross-field: one sparse linear solve in which each face holds the fourth power
// u = exp(4 i theta) of its direction (Knöppel et al. 2013; Diamanti et al. 2014, "power
// fields"); a discrete connection Dirichlet energy keeps it smooth, soft constraints weighted
// by the anisotropy pull it to the principal directions, and boundary faces are fixed to
// their boundary edge (hard constraints). Singularities are the vertices where the field
// turns by a non-zero number of quarters.
#pragma once

#include "devfab/prepare.h"

#include <Eigen/Core>
#include <cstdint>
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

struct FieldOptions {
  // The field gives up curvature alignment for smoothness over distances of about
  // smoothing_length (a fraction of the bounding-box diagonal); alignment_weight scales the
  // soft alignment on top of that (per unit of anisotropy).
  double smoothing_length = 0.05;
  double alignment_weight = 1.0;
  // Fix the faces on the boundary to the direction of their boundary edge.
  bool align_boundary = true;
  // Singularities of opposite index closer than cancel_distance curvature radii are the
  // field following noise (a scan's curvature directions): the alignment is dropped within
  // that distance of them and the field solved again (on the same analysis), up to
  // cancel_rounds times; pairs still that close (the surface's own noise: curvature spikes
  // of opposite sign) are then merged into one singularity of their summed index, none
  // where they cancel. 0 keeps every singularity.
  double cancel_distance = 2.0;
  int cancel_rounds = 4;
};

struct Singularity {
  Index vertex;
  int index;  // in quarter turns: +1 for a +1/4 singularity (valence 3 in a quad mesh)
};

struct CrossField {
  std::vector<Eigen::Vector3d> face_direction;  // unit; the others by quarter turns about the face normal
  std::vector<Eigen::Vector3d> face_normal;
  std::vector<std::uint8_t> face_fixed;          // 1 where the boundary constraint holds it
  std::vector<Eigen::Vector3d> vertex_direction;  // in the vertex tangent plane
  std::vector<Eigen::Vector3d> vertex_normal;
  std::vector<Singularity> singularities;
  std::size_t initial_singularities = 0;  // before close pairs were released
  std::size_t released_pairs = 0;         // close pairs whose alignment was dropped (all rounds)
  std::size_t merged_pairs = 0;           // close pairs merged after that
  int index_sum() const;
};

// Throws fabcore::NumericalError if the system is not positive definite.
CrossField compute_cross_field(const TriangleSurface& surface, const Curvature& curvature,
                               const FieldOptions& options = {});

// Angle in [0, pi/4] between two cross directions taken modulo quarter turns, measured in the
// plane with normal `normal` (a and b are projected onto it).
double cross_angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& normal);

// The direction among the four of the cross (direction, normal) closest to `target`.
Eigen::Vector3d closest_cross_direction(const Eigen::Vector3d& direction, const Eigen::Vector3d& normal,
                                        const Eigen::Vector3d& target);

}  // namespace devfab
