// Helpers the verification problems share (verify_internal.h): materials and settings, the
// rows of convergence.csv, a fitted slope and the quasi-static solver.
#include "verify/verify_internal.h"

#include "output/text_format.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace biofab::detail {

Material elastic_material(double young_modulus, double poisson_ratio, double volume_constant) {
  Material material;
  material.young_modulus = young_modulus;
  material.poisson_ratio = poisson_ratio;
  material.volume_constant = volume_constant;
  material.plastic_creep = 0.0;
  return material;
}

EngineSettings quiet_settings(int threads) {
  EngineSettings settings;
  settings.threads = threads;
  settings.medium.damping = 0.0;
  settings.medium.resistance = 0.0;
  return settings;
}

Material fluid_material(double stiffness, double rest_density, double viscosity) {
  Material material = elastic_material(1e-4, 0.0, 0.0);
  material.stiffness = stiffness;
  material.rest_density = rest_density;
  material.viscosity = viscosity;
  return material;
}

EngineSettings fluid_settings(int threads, double damping) {
  EngineSettings settings = quiet_settings(threads);
  settings.model = Model::Fluid;
  settings.medium.damping = damping;
  return settings;
}

EngineSettings with_engine(EngineSettings settings, Engine engine) {
  if (engine == Engine::Thesis) {
    settings.neighbours = 15;
    settings.hourglass_control = 0.0;
    settings.mls_order = 1;
    settings.rest_volumes = RestVolumes::Kernel;
  }
  return settings;
}

VerifyLevel level_result(int level, std::size_t particles, double spacing, double dt, std::size_t steps,
                         double seconds, double reference, double measured) {
  VerifyLevel result;
  result.level = level;
  result.particles = particles;
  result.spacing = spacing;
  result.dt = dt;
  result.steps = steps;
  result.seconds = seconds;
  result.reference = reference;
  result.measured = measured;
  result.error = std::abs(measured - reference) / std::abs(reference);
  return result;
}

double fitted_slope(const std::vector<double>& coordinates, const std::vector<double>& values) {
  const double count = static_cast<double>(coordinates.size());
  double mean_x = 0.0, mean_y = 0.0;
  for (std::size_t i = 0; i < coordinates.size(); ++i) {
    mean_x += coordinates[i];
    mean_y += values[i];
  }
  mean_x /= count;
  mean_y /= count;
  double sxy = 0.0, sxx = 0.0;
  for (std::size_t i = 0; i < coordinates.size(); ++i) {
    sxy += (coordinates[i] - mean_x) * (values[i] - mean_y);
    sxx += (coordinates[i] - mean_x) * (coordinates[i] - mean_x);
  }
  return sxy / sxx;
}

std::string percent(double fraction) { return format("%.2f", 100.0 * fraction) + " %"; }

namespace {

double dot(const Vectors& a, const Vectors& b) {
  double sum = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) sum += a[i].dot(b[i]);
  return sum;
}
double norm(const Vectors& a) { return std::sqrt(dot(a, a)); }

}  // namespace

StaticSolver::StaticSolver(Simulation& simulation, std::vector<char> fixed, Vectors external, double length_scale)
    : simulation_(simulation), fixed_(std::move(fixed)), external_(std::move(external)), length_(length_scale) {}

Vectors StaticSolver::solve(Vectors positions) {
  const Vectors start_residual = residual(positions);
  const double reference = std::max(norm(start_residual), std::numeric_limits<double>::min());
  for (int newton = 0; newton < 6; ++newton) {
    const Vectors r = residual(positions);
    if (norm(r) <= 1e-8 * reference) break;
    const Vectors step = conjugate_gradients(positions, r);
    for (std::size_t i = 0; i < positions.size(); ++i) positions[i] += step[i];
  }
  simulation_.set_positions(positions);
  return positions;
}

Vectors StaticSolver::forces(const Vectors& positions) {
  ++evaluations_;
  simulation_.set_positions(positions);
  return simulation_.conservative_forces();
}

void StaticSolver::mask(Vectors& values) const {
  for (std::size_t i = 0; i < values.size(); ++i)
    for (int d = 0; d < 3; ++d)
      if (fixed_[3 * i + static_cast<std::size_t>(d)]) values[i](d) = 0.0;
}

Vectors StaticSolver::residual(const Vectors& positions) {
  Vectors r = forces(positions);
  for (std::size_t i = 0; i < r.size(); ++i) r[i] += external_[i];
  mask(r);
  return r;
}

// Hessian of the potential times v: -(f(x + d v) - f(x - d v)) / (2 d).
Vectors StaticSolver::hessian_product(const Vectors& positions, const Vectors& v) {
  double largest = 0.0;
  for (const Eigen::Vector3d& value : v) largest = std::max(largest, value.cwiseAbs().maxCoeff());
  Vectors result(v.size(), Eigen::Vector3d::Zero());
  if (largest == 0.0) return result;
  const double delta = 1e-6 * length_ / largest;
  Vectors plus(positions), minus(positions);
  for (std::size_t i = 0; i < v.size(); ++i) {
    plus[i] += delta * v[i];
    minus[i] -= delta * v[i];
  }
  const Vectors forward = forces(plus);
  const Vectors backward = forces(minus);
  for (std::size_t i = 0; i < v.size(); ++i) result[i] = -(forward[i] - backward[i]) / (2.0 * delta);
  mask(result);
  return result;
}

Vectors StaticSolver::conjugate_gradients(const Vectors& positions, const Vectors& right) {
  Vectors x(right.size(), Eigen::Vector3d::Zero());
  Vectors r = right, p = right;
  double rr = dot(r, r);
  // Relative residual 1e-8 per Newton step: the finite-difference products are accurate to
  // about that, and the measured moduli change by less than 1e-6 below it.
  const double target = 1e-16 * rr;
  for (int iteration = 0; iteration < 20000 && rr > target; ++iteration) {
    const Vectors q = hessian_product(positions, p);
    const double curvature = dot(p, q);
    if (!(curvature > 0.0)) break;
    const double alpha = rr / curvature;
    for (std::size_t i = 0; i < x.size(); ++i) {
      x[i] += alpha * p[i];
      r[i] -= alpha * q[i];
    }
    const double next = dot(r, r);
    const double beta = next / rr;
    rr = next;
    for (std::size_t i = 0; i < p.size(); ++i) p[i] = r[i] + beta * p[i];
  }
  return x;
}

}  // namespace biofab::detail
