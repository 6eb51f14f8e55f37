// Morphology of fusing spheroid doublets (thesis 6.2, after Susienka et al. 2016 and
// Ongenae et al. 2021): doublet length, width, contact (neck) length and sin^2(theta),
// measured on the silhouette a microscope sees of the material the particles sample.
#pragma once

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <utility>
#include <vector>

namespace biofab {

struct MorphologyOptions {
  // Microscope direction: the viewing direction is the component of `view` perpendicular
  // to the doublet axis (the y axis when `view` is parallel to the axis).
  Eigen::Vector3d view = Eigen::Vector3d::UnitZ();
};

struct DoubletMorphology {
  std::uint32_t first = 0, second = 0;  // spheroid ids of the pair
  double length = 0.0;                  // extent of the silhouette along the doublet axis
  double width = 0.0;                   // largest extent of the silhouette across the axis
  double contact_length = 0.0;          // width where the spheroids meet (0: the silhouette is split)
  double lobe_radius = 0.0;             // a: radius of the truncated spheres of the doublet's volume
  double sin2theta = 0.0;               // (contact_length / 2 / lobe_radius)^2, at most 1
};

// Morphology of the doublet made by two spheroids' particles: positions and the volume of
// material each particle stands for (its mass over the material density). The material is
// the body where the kernel sum c(x) = sum_j V_j W_j(x - x_j) reaches 1/2 (W_j cubic
// B-splines of the particle's spacing V_j^(1/3), reach two spacings), seen along the view;
// biofab/README.md ("Morphology") gives every definition. The axis runs through the two
// volume-weighted centres; when they coincide (to 1e-9 of the extent) the axis is the
// principal direction of largest spread. InputError for an empty spheroid, sizes that
// differ, a volume that is not positive and finite or a position that is not finite.
DoubletMorphology measure_doublet(const std::vector<Eigen::Vector3d>& first, const std::vector<double>& first_volumes,
                                  const std::vector<Eigen::Vector3d>& second,
                                  const std::vector<double>& second_volumes, const MorphologyOptions& options = {});

// The lobe radius a of a doublet of two equal spheres truncated at their contact, of total
// volume `volume` and neck radius `neck_radius` x (Pokluda et al. 1997): each lobe a sphere
// of radius a cut at h = sqrt(a^2 - x^2) from its centre, volume = 2 pi/3 (a + h)^2 (2a - h).
// x = 0 gives two whole spheres, (3 volume / 8 pi)^(1/3); a neck at least as wide as the
// sphere of that volume gives a = x (complete fusion). InputError for a volume that is not
// positive or a negative neck radius.
double truncated_sphere_radius(double volume, double neck_radius);

// The pairs measured when a scene has more than two spheroids: the edges of the minimum
// spanning tree of the centres (adjacent spheroids by centre distance), each as (i, j)
// with i < j, in the order the tree adds them (shortest first). Two spheroids give one pair.
std::vector<std::pair<std::uint32_t, std::uint32_t>> adjacent_pairs(
    const std::vector<Eigen::Vector3d>& centres);

// Morphology of each listed pair from particle positions, spheroid ids and particle volumes
// (as in measure_doublet). InputError when the arrays differ in length or a pair names a
// spheroid without particles.
std::vector<DoubletMorphology> measure_pairs(const std::vector<Eigen::Vector3d>& positions,
                                             const std::vector<std::uint32_t>& spheroid,
                                             const std::vector<double>& volumes,
                                             const std::vector<std::pair<std::uint32_t, std::uint32_t>>& pairs,
                                             const MorphologyOptions& options = {});

}  // namespace biofab
