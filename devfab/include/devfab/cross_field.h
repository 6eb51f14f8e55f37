// A smooth 4-RoSy cross-field per face from one sparse linear solve (thesis 4.2.1): each
// face holds the fourth power u = exp(4 i theta) of its direction (Knöppel et al. 2013;
// Diamanti et al. 2014, "power fields"), a discrete connection Dirichlet energy keeps it
// smooth, soft constraints weighted by the curvature anisotropy pull it to the principal
// directions, and boundary faces are fixed to their boundary edge (hard constraints).
// Singularities are the vertices where the field turns by a non-zero number of quarters.
#pragma once

#include "devfab/curvature.h"
#include "devfab/surface.h"

#include <Eigen/Core>
#include <vector>

namespace devfab {

struct FieldOptions {
  // The field gives up curvature alignment for smoothness over distances of about
  // smoothing_length (a fraction of the bounding-box diagonal); alignment_weight scales the
  // soft alignment on top of that (per unit of anisotropy).
  double smoothing_length = 0.05;
  double alignment_weight = 1.0;
  // Fix the faces on the boundary to the direction of their boundary edge.
  bool align_boundary = true;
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
