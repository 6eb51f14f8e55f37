// Morphology of fusing spheroid doublets (thesis 6.2, after Susienka et al. 2016 and
// Ongenae et al. 2021): doublet length, width, contact (neck) length and sin^2(theta),
// measured on the 2D projection a microscope sees, from particle positions.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <vector>

namespace biofab {

struct MorphologyOptions {
  // Particle radius: the slabs along the axis in which the neck width is measured are
  // 2 * tolerance thick (0: 1/100 of the doublet length), and two spheroids whose closest
  // particles are more than 2 * tolerance apart have no contact.
  double tolerance = 0.0;
  // Added on each side of every extent (length, width, the width of a non-empty slab):
  // the particle radius, since a particle covers its surroundings and a microscope sees the
  // outline of the particles, not their centres. 0 measures the points themselves.
  double padding = 0.0;
  // Microscope direction: the viewing direction is the component of `view` perpendicular
  // to the doublet axis (the y axis when `view` is parallel to the axis).
  Eigen::Vector3d view = Eigen::Vector3d::UnitZ();
};

struct DoubletMorphology {
  std::uint32_t first = 0, second = 0;  // spheroid ids of the pair
  double length = 0.0;                  // extent along the axis through the two centres
  double width = 0.0;                   // largest extent perpendicular to the axis
  double contact_length = 0.0;          // neck width at its narrowest point between the centres
  double sin2theta = 0.0;               // (contact_length / 2 / initial_radius)^2
};

// Morphology of the doublet made by the points `first` and `second` (the particles of two
// spheroids), with initial spheroid radius `initial_radius` (a in sin^2 theta = (x/a)^2).
// The axis runs through the two centres of mass; when they coincide (to 1e-9 of the
// extent) the axis is the principal direction of largest spread. InputError for an empty
// point set or a non-positive radius.
DoubletMorphology measure_doublet(const std::vector<Eigen::Vector3d>& first,
                                  const std::vector<Eigen::Vector3d>& second, double initial_radius,
                                  const MorphologyOptions& options = {});

// The pairs measured when a scene has more than two spheroids: the edges of the minimum
// spanning tree of the centres (adjacent spheroids by centre distance), each as (i, j)
// with i < j, in the order the tree adds them (shortest first). Two spheroids give one pair.
std::vector<std::pair<std::uint32_t, std::uint32_t>> adjacent_pairs(
    const std::vector<Eigen::Vector3d>& centres);

// Morphology of each listed pair from particle positions and spheroid ids; the initial
// radius of a pair is the mean of its two spheroids' initial radii.
std::vector<DoubletMorphology> measure_pairs(
    const std::vector<Eigen::Vector3d>& positions, const std::vector<std::uint32_t>& spheroid,
    const std::vector<double>& initial_radii,
    const std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairs,
    const MorphologyOptions& options = {});

}  // namespace biofab
