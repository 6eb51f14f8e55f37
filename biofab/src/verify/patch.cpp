// patch: the MLS displacement gradient of a linear displacement field is exact (Müller et
// al. 2004: the moving-least-squares fit reproduces linear fields), so F - I equals the
// prescribed gradient up to round-off on any particle set with a regular moment matrix.

#include "verify/verify_internal.h"

#include "fabcore/constants.h"
#include "fabcore/stage_timer.h"
#include "output/text_format.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace biofab::detail {

namespace {

using fabcore::Clock;
using fabcore::pi;
using fabcore::seconds_since;

// Points on a sphere by the golden-angle spiral: a surface-only particle set whose MLS
// neighbourhoods are thin curved caps.
Vectors fibonacci_sphere(std::size_t count, double radius) {
  Vectors points(count);
  const double golden = pi * (3.0 - std::sqrt(5.0));
  for (std::size_t i = 0; i < count; ++i) {
    const double z = 1.0 - (2.0 * static_cast<double>(i) + 1.0) / static_cast<double>(count);
    const double ring = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double angle = golden * static_cast<double>(i);
    points[i] = radius * Eigen::Vector3d(ring * std::cos(angle), ring * std::sin(angle), z);
  }
  return points;
}

struct PatchSetError {
  double error = 0.0;  // max |F - I - G| / max |G|
  double largest = 0.0;  // largest |entry| of the measured F - I
  std::size_t ill_conditioned = 0;
};

PatchSetError patch_error(const Vectors& points, double volume, int threads) {
  ParticleSystem particles;
  particles.add_spheroid(points, elastic_material(3.0, 0.45, 1.4), volume);
  Simulation simulation(std::move(particles), quiet_settings(threads));
  Eigen::Matrix3d gradient;
  gradient << 0.12, -0.07, 0.031, 0.045, -0.09, 0.11, -0.06, 0.023, 0.08;
  const Eigen::Vector3d translation(0.3, -0.2, 0.1);
  Vectors moved(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) moved[i] = points[i] + gradient * points[i] + translation;
  simulation.set_positions(moved);
  const std::vector<Eigen::Matrix3d> measured = simulation.deformation_gradients();
  PatchSetError result;
  result.ill_conditioned = simulation.ill_conditioned_particles();
  const double scale = gradient.cwiseAbs().maxCoeff();
  for (const Eigen::Matrix3d& f : measured) {
    const Eigen::Matrix3d displacement_gradient = f - Eigen::Matrix3d::Identity();
    result.error = std::max(result.error, (displacement_gradient - gradient).cwiseAbs().maxCoeff() / scale);
    result.largest = std::max(result.largest, displacement_gradient.cwiseAbs().maxCoeff());
  }
  return result;
}

VerifyLevel patch_level(int level, int threads) {
  static const std::size_t counts[] = {250, 1000, 4000, 16000, 64000};
  const std::size_t count = counts[level];
  const double radius = 1.0;
  const double volume = 4.0 / 3.0 * pi * radius * radius * radius;
  const Clock::time_point start = Clock::now();
  SphereSampling regular;
  regular.jitter = 0.0;
  SphereSampling jittered;
  jittered.jitter = 0.45;
  const Eigen::Vector3d centre(0.2, -0.1, 0.05);
  const PatchSetError on_regular = patch_error(sample_sphere(centre, radius, count, 11, regular), volume, threads);
  const PatchSetError on_jittered = patch_error(sample_sphere(centre, radius, count, 12, jittered), volume, threads);
  Vectors shell = fibonacci_sphere(count, radius);
  for (Eigen::Vector3d& point : shell) point += centre;
  const PatchSetError on_surface = patch_error(shell, volume, threads);

  VerifyLevel result;
  result.level = level;
  result.particles = 3 * count;
  result.spacing = particle_spacing(radius, count);
  result.seconds = seconds_since(start);
  result.error = std::max({on_regular.error, on_jittered.error, on_surface.error});
  result.reference = 0.12;  // largest |entry| of the prescribed gradient
  result.measured = std::max({on_regular.largest, on_jittered.largest, on_surface.largest});
  result.details = "regular " + format("%.2e", on_regular.error) + ", jittered " + format("%.2e", on_jittered.error) +
                   ", surface " + format("%.2e", on_surface.error);
  const std::size_t ill = on_regular.ill_conditioned + on_jittered.ill_conditioned + on_surface.ill_conditioned;
  if (ill > 0) result.details += ", " + std::to_string(ill) + " ill-conditioned";
  return result;
}

}  // namespace

Problem patch_problem() {
  Problem problem;
  problem.name = "patch";
  problem.help = {"MLS gradient of a linear displacement on regular, jittered and",
                  "surface particles against the exact gradient (round-off)"};
  problem.quantity = "max |grad u - G| / max |G| over all particles of the three sets";
  problem.findings = {"the error is round-off: its growth with resolution follows the conditioning of the "
                      "moment matrices of the surface set (thinner caps), not a discretisation order"};
  problem.target = Target{"error below 1e-10 (round-off)", nullptr,
                          [](const VerifyLevel& finest) { return finest.error < 1e-10; }};
  problem.run_level = patch_level;
  return problem;
}

}  // namespace biofab::detail
