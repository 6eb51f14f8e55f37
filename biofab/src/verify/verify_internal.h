// The registry of `biofab verify`: each verification problem is one file that defines one
// Problem (its name, help text, measured quantity, findings, target and how one level runs),
// listed once in registry.cpp; and the helpers the problems share (materials and settings,
// the quasi-static solver, the torsion sphere).
#pragma once

#include "biofab/particles.h"
#include "biofab/simulation.h"
#include "biofab/verify.h"

#include <Eigen/Core>
#include <cstddef>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

namespace biofab::detail {

using Vectors = std::vector<Eigen::Vector3d>;

// What a problem must reach at its finest level.
struct Target {
  std::string text;  // e.g. "E within 3 %, nu within 5 %"
  // The finest level's figures against it (e.g. "E error 1.88 %, nu error 1.57 %"); empty
  // when the text says all there is.
  std::function<std::string(const VerifyLevel& finest)> figures;
  std::function<bool(const VerifyLevel& finest)> met;
};

struct Problem {
  std::string name;
  std::vector<std::string> help;  // the lines of `biofab --help`
  std::string quantity;           // what `measured` is
  std::vector<std::string> findings;  // printed after the table, before the target
  std::optional<Target> target;       // none: the problem measures, it does not judge
  std::function<VerifyLevel(int level, int threads)> run_level;  // level 0 the coarsest of five
  // For a problem whose levels are judged against each other (no analytic reference): all
  // the levels at once; when set it runs instead of run_level.
  std::function<std::vector<VerifyLevel>(int levels, int threads)> run_levels;
};

// The problems, one per file.
Problem patch_problem();
Problem tension_problem();
Problem torsion_problem();
Problem cantilever_problem();
Problem hydrostatic_problem();
Problem coalescence_problem();
Problem fusion_problem();

// ---------------------------------------------------------------------------------------
// Shared by the problems.

// A purely elastic material: plasticity off (creep 0) so that the response is Hooke's law.
Material elastic_material(double young_modulus, double poisson_ratio, double volume_constant);
// No damping, no medium resistance.
EngineSettings quiet_settings(int threads);
// A fluid without memory of its shape (elastic and volume terms off: E = 1e-4, nu = 0,
// k_v = 0) with the equation of state p = k (rho - rho0) and viscosity mu.
Material fluid_material(double stiffness, double rest_density, double viscosity);
EngineSettings fluid_settings(int threads, double damping);
// The engine's numerical choices a solid problem runs with: the defaults (30 neighbours, the
// quadratic fit, hourglass control 16, sampled rest volumes), or the thesis' (15 neighbours,
// the linear fit, no hourglass control, kernel rest volumes), printed beside them.
enum class Engine { Defaults, Thesis };
EngineSettings with_engine(EngineSettings settings, Engine engine);

// A level's row of convergence.csv, with the relative error |measured - reference| / |reference|.
VerifyLevel level_result(int level, std::size_t particles, double spacing, double dt, std::size_t steps,
                         double seconds, double reference, double measured);
// Least-squares slope of values against coordinates.
double fitted_slope(const std::vector<double>& coordinates, const std::vector<double>& values);
// "12.34 %" of a fraction.
std::string percent(double fraction);

// Quasi-static equilibrium through the engine's conservative forces: Newton iterations on
// the free coordinates, each solved by conjugate gradients with matrix-free Hessian
// products (central differences of the forces). Prescribed coordinates stay where they are.
class StaticSolver {
public:
  // fixed: 3 flags per particle (x, y, z prescribed); external: a force per particle;
  // length_scale: the particle spacing, the scale of the finite differences.
  StaticSolver(Simulation& simulation, std::vector<char> fixed, Vectors external, double length_scale);
  // Returns the positions at equilibrium, starting from `positions`, and leaves them in the
  // simulation.
  Vectors solve(Vectors positions);
  std::size_t evaluations() const { return evaluations_; }

private:
  Vectors forces(const Vectors& positions);
  void mask(Vectors& values) const;
  Vectors residual(const Vectors& positions);
  Vectors hessian_product(const Vectors& positions, const Vectors& v);
  Vectors conjugate_gradients(const Vectors& positions, const Vectors& right);

  Simulation& simulation_;
  std::vector<char> fixed_;
  Vectors external_;
  double length_;
  std::size_t evaluations_ = 0;
};

// The free elastic sphere of torsion (E = 3, nu = 0.3, a = 1, volume term off)
// and its first torsional mode l = 2 (Lamb 1882).
inline constexpr double torsion_young = 3.0;
inline constexpr double torsion_poisson = 0.3;
// k a, the first root of x j_1(x) - 4 j_2(x) = 0 (the traction-free surface).
double torsion_root();
// c_s = sqrt(mu / rho) of the sphere's material.
double torsion_shear_speed();
// The analytic period 2 pi a / (k a c_s).
double torsion_period();

struct TorsionMeasure {
  double period = std::numeric_limits<double>::quiet_NaN();
  double dt = 0.0;
  std::size_t steps = 0;
  std::size_t crossings = 0;
};

struct TorsionRun {
  std::size_t count = 0;    // particles
  double jitter = 0.0;      // of the sampling
  double periods = 3.0;     // analytic periods run
  Engine engine = Engine::Defaults;
};

// The sphere started with the mode's velocity and run without damping; the period from the
// zero crossings of the upper hemisphere's angular velocity about z.
TorsionMeasure torsion_measure(const TorsionRun& run, int threads);

}  // namespace biofab::detail
