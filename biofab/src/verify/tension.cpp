// tension: a block of n x n x 2n particles on a regular lattice (spacing s = 1 / n, cross
// section 1 x 1) is stretched by prescribing the axial coordinate of its two end layers
// (lateral coordinates free, so the continuum solution is homogeneous uniaxial stress) and
// relaxed to equilibrium. E = (end force / cross section) / axial strain and
// nu = -lateral strain / axial strain, the strains fitted over the middle half.

#include "verify/verify_internal.h"

#include "fabcore/stage_timer.h"
#include "output/text_format.h"

#include <cmath>
#include <string>
#include <vector>

namespace biofab::detail {

namespace {

using fabcore::Clock;
using fabcore::seconds_since;

struct TensionMeasure {
  double young_modulus = 0.0;
  double poisson_ratio = 0.0;
  std::size_t evaluations = 0;
};

constexpr double tension_strain = 1e-3;
constexpr double tension_young = 3.0;
constexpr double tension_poisson = 0.45;
constexpr double tension_volume_constant = 1.4;

// One block: across particles across, the volume term, the interior jitter (a fraction of
// the spacing; 0.25 is the scene sampling's) and the engine's numerical choices.
struct TensionBlock {
  int across = 4;
  double volume_constant = 0.0;
  double jitter = 0.0;
  Engine engine = Engine::Defaults;
};

TensionMeasure tension_measure(const TensionBlock& block, int threads) {
  const int across = block.across;
  const double jitter = block.jitter;
  const int along = 2 * across;
  const double spacing = 1.0 / across;
  // The cell-centred simple cubic lattice of the block, centred on the origin.
  Lattice lattice;
  lattice.cell = spacing;
  lattice.offset = -0.5 * Eigen::Vector3d(along - 1, across - 1, across - 1);
  Vectors points = lattice_points(lattice, Eigen::Vector3i::Zero(), Eigen::Vector3i(along - 1, across - 1, across - 1));
  // Jitter moves the interior only, so the end layers stay planes at the prescribed ends.
  UniformRandom random(31);
  const double end = 0.5 * (along - 1) * spacing;
  jitter_points(points, spacing, jitter, random, [&](const Eigen::Vector3d& point) {
    return std::abs(std::abs(point.x()) - end) > 0.25 * spacing;
  });
  const double volume = along * spacing * 1.0;
  ParticleSystem particles;
  particles.add_spheroid(points, elastic_material(tension_young, tension_poisson, block.volume_constant), volume);
  Simulation simulation(std::move(particles), with_engine(quiet_settings(threads), block.engine));

  const std::size_t n = points.size();
  std::vector<char> fixed(3 * n, 0);
  Vectors start(points);
  for (std::size_t a = 0; a < n; ++a) {
    start[a].x() *= 1.0 + tension_strain;
    if (std::abs(std::abs(points[a].x()) - end) < 0.25 * spacing) fixed[3 * a] = 1;
  }
  StaticSolver solver(simulation, fixed, Vectors(n, Eigen::Vector3d::Zero()), spacing);
  const Vectors solution = solver.solve(start);
  const Vectors forces = simulation.conservative_forces();

  double right = 0.0, left = 0.0;
  std::vector<double> x0, ux, lateral0, lateral;
  for (std::size_t a = 0; a < n; ++a) {
    if (fixed[3 * a]) (points[a].x() > 0.0 ? right : left) += forces[a].x();
    if (std::abs(points[a].x()) <= 0.25 * along * spacing + 1e-12) {
      x0.push_back(points[a].x());
      ux.push_back(solution[a].x() - points[a].x());
      for (int d = 1; d < 3; ++d) {
        lateral0.push_back(points[a](d));
        lateral.push_back(solution[a](d) - points[a](d));
      }
    }
  }
  // One fit over the y and z offsets together: their mean lateral strain.
  const double axial = fitted_slope(x0, ux);
  const double transverse = fitted_slope(lateral0, lateral);
  const double force = 0.5 * (left - right);  // tension pulls the right end back (-x), the left end +x
  TensionMeasure result;
  result.young_modulus = force / 1.0 / axial;
  result.poisson_ratio = -transverse / axial;
  result.evaluations = solver.evaluations();
  return result;
}

VerifyLevel tension_level(int level, int threads) {
  static const int across[] = {4, 6, 8, 12, 16};
  const Clock::time_point start = Clock::now();
  TensionBlock regular;
  regular.across = across[level];
  const TensionMeasure off = tension_measure(regular, threads);
  const double seconds = seconds_since(start);
  TensionBlock with_volume = regular;
  with_volume.volume_constant = tension_volume_constant;
  const TensionMeasure on = tension_measure(with_volume, threads);
  TensionBlock scene = regular;
  scene.jitter = 0.25;
  const TensionMeasure sampled = tension_measure(scene, threads);
  TensionBlock thesis = scene;
  thesis.engine = Engine::Thesis;
  const TensionMeasure thesis_jittered = tension_measure(thesis, threads);
  TensionBlock thesis_regular = regular;
  thesis_regular.engine = Engine::Thesis;
  const TensionMeasure thesis_lattice = tension_measure(thesis_regular, threads);
  VerifyLevel result =
      level_result(level, static_cast<std::size_t>(2 * across[level] * across[level] * across[level]),
                   1.0 / across[level], 0.0, off.evaluations, seconds, tension_young, off.young_modulus);
  result.second_error = std::abs(off.poisson_ratio - tension_poisson) / tension_poisson;
  result.quantities = {{"scene_sampling_E", sampled.young_modulus}, {"scene_sampling_nu", sampled.poisson_ratio}};
  result.details = "nu " + format("%.4f", off.poisson_ratio) + " (error " + format("%.2f", 100.0 * result.second_error) +
                   " %); scene sampling (jitter 0.25): E " + format("%.4f", sampled.young_modulus) + ", nu " +
                   format("%.4f", sampled.poisson_ratio) + "; with volume term: E " + format("%.4f", on.young_modulus) +
                   ", nu " + format("%.4f", on.poisson_ratio) + "; thesis engine on the scene sampling: E " +
                   format("%.4f", thesis_jittered.young_modulus) + ", nu " + format("%.4f", thesis_jittered.poisson_ratio) +
                   ", on the lattice: E " + format("%.4f", thesis_lattice.young_modulus) + ", nu " +
                   format("%.4f", thesis_lattice.poisson_ratio);
  return result;
}

}  // namespace

Problem tension_problem() {
  const Material material = elastic_material(tension_young, tension_poisson, tension_volume_constant);
  // With the volume term, 1/2 k_v (det F - 1)^2 ~ 1/2 k_v tr(eps)^2 adds k_v to lambda.
  const double lambda = lame_lambda(material) + tension_volume_constant;
  const double mu = lame_mu(material);
  Problem problem;
  problem.name = "tension";
  problem.help = {"uniaxial tension of a block at strain 1e-3: E and nu against the",
                  "material's (E = 3, nu = 0.45) on a lattice and on the scene sampling"};
  problem.quantity = "Young's modulus E (volume term off)";
  problem.findings = {
      "engine defaults (30 neighbours, quadratic MLS gradient, hourglass control 16, rest volumes Sampled: "
      "v_i = m_i / density, the lattice cell); error and order on the regular lattice, the scene sampling (the "
      "lattice jittered by a quarter spacing) as its second target",
      "the thesis engine (15 neighbours, no hourglass control, kernel rest volumes) relaxes a jittered block "
      "non-affinely through the soft modes of the nodal MLS integration, about 40 % soft",
      "volume term k_v = 1.4 adds k_v to lambda at small strain: expected effective E " +
          format("%.4f", mu * (3.0 * lambda + 2.0 * mu) / (lambda + mu)) + ", nu " +
          format("%.4f", lambda / (2.0 * (lambda + mu)))};
  problem.target = Target{
      "E within 3 %, nu within 5 % on the lattice; E within 5 %, nu within 0.02 on the scene sampling",
      [](const VerifyLevel& finest) {
        return "E error " + percent(finest.error) + ", nu error " + percent(finest.second_error) +
               "; scene sampling: E error " + percent(std::abs(finest.quantity("scene_sampling_E") / tension_young - 1.0)) +
               ", nu " + format("%.4f", finest.quantity("scene_sampling_nu"));
      },
      [](const VerifyLevel& finest) {
        return finest.error < 0.03 && finest.second_error < 0.05 &&
               std::abs(finest.quantity("scene_sampling_E") / tension_young - 1.0) < 0.05 &&
               std::abs(finest.quantity("scene_sampling_nu") - tension_poisson) < 0.02;
      }};
  problem.run_level = tension_level;
  return problem;
}

}  // namespace biofab::detail
