// Time stepping of spheroid fusion by SPH (thesis 3.1 and 4.1): the elastic-plastic solid
// of Müller et al. 2004 (plasticity of O'Brien et al. 2002), optionally with the fluid terms
// of Müller et al. 2003, plus the inter-spheroid interactions a scene asks for.
//
// Conventions (thesis eqs. 3.1-3.6 with the errata of DESIGN.md section 7):
// - Support radius: h_i is the distance from particle i to its `neighbours`-th nearest
//   particle of the same spheroid (the particle itself counted as the first), in the rest
//   shape; kernels are Müller's, zero at r >= h (h is the support radius, not a smoothing
//   length). Rest neighbours (fixed for the whole run) are the particles within h_i.
// - Strain: F_i = I + grad u_i from the moving-least-squares gradient, Green-Saint-Venant
//   strain eps = 1/2 (F^T F - I) (with the 1/2, unlike the text of eq. 3.1), elastic strain
//   eps_e = eps - eps_p, stress sigma = lambda tr(eps_e) I + 2 mu eps_e with the Lame
//   constants of E and nu. Energy of particle i: v_i (1/2 eps_e : sigma) +
//   v_i 1/2 k_v (det F_i - 1)^2. Forces are the exact negative gradient of the sum.
// - Plasticity (thesis algorithm 2): with eps' the deviatoric part of eps_e, if
//   |eps'| > gamma1 then eps_p += creep (|eps'| - gamma1) / |eps'| eps', and eps_p is scaled
//   back to |eps_p| <= gamma2. Plastic strain lives in the fixed rest frame and is bounded,
//   so the rest neighbours are never refreshed.
// - Fluid model: the same elastic-plastic and volume force (thesis 5.1.2 varies VolC in
//   fluid runs, although 4.1 says the volume term is dropped) plus poly6 density, pressure
//   p = k (rho - rho0) with the symmetric spiky-gradient force (eq. 4.6) and the
//   viscosity-kernel Laplacian (eq. 4.8) over all particles within the pair support
//   radius (h_i + h_j) / 2, neighbours searched every step; where a material sets
//   surface_tension, the cohesion and curvature terms of Akinci et al. 2013 as well
//   (not in the thesis; computed only then).
// - Optional hourglass control: see EngineSettings::hourglass_control.
// - Integration: symplectic Euler (v += dt a, then x += dt v) as in algorithm 1, or, with
//   EngineSettings::integrator = Implicit, backward Euler for the elastic, volume and
//   hourglass terms (see EngineSettings::integrator).
// Results do not depend on the number of threads.
#pragma once

#include "biofab/forces.h"
#include "biofab/particles.h"

#include <Eigen/Core>
#include <cstddef>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace biofab {

enum class Model { Solid, Fluid };

enum class RestVolumes { Kernel, Normalised, Sampled };

enum class Integrator { Explicit, Implicit };

struct EngineSettings {
  Model model = Model::Solid;
  Interactions interactions;
  Medium medium;
  // Nearest neighbours fixing each support radius (>= 4). The thesis (4.1) takes 15; on the
  // scene sampling (a lattice jittered by a quarter spacing) so few leave the nodal MLS
  // integration soft modes through which a solid relaxes non-affinely, 40 % to 50 % too soft
  // in uniaxial tension and torsion; 30, with the hourglass control below, make the
  // simulated material the material asked for (E within 2 %, nu within 0.01, the torsion
  // period within 1.5 % from 3 600 particles: `biofab verify tension` and `torsion`).
  int neighbours = 30;
  Eigen::Vector3d gravity = Eigen::Vector3d::Zero();  // uniform acceleration
  // Rest volume v_i of each particle, the weight of its strain energy.
  // Kernel: the kernel density v_i = m_i / rho_i of Müller et al. 2004. Surface particles
  //   are inflated by the truncated kernel, so the volumes sum to more than the sampled
  //   volume and a body comes out stiff (33 % at 128 particles, 13 % at 432 in uniaxial
  //   tension).
  // Normalised: the kernel volumes rescaled per spheroid to sum to mass / density.
  // Sampled (default): v_i = m_i / density, each particle's share of the sampled volume
  //   (exact for a regular lattice), so an affine deformation has the continuum energy.
  // The diagnostics total_volume() and particle_densities() are scaled to the sampled volume
  // whichever is chosen.
  RestVolumes rest_volumes = RestVolumes::Sampled;
  // Penalty c >= 0 on the zero-energy (hourglass) modes of the nodal MLS integration
  // (after Ganzenmüller 2015): energy 1/2 k_i sum_j w_ij |r_ij|^2 with k_i = c E_i v_i /
  // sum_j w_ij |x0_j - x0_i|^2, r_ij the misfit of the offset x_j - x_i by the weighted
  // least-squares quadratic field of i's neighbourhood (Ganzenmüller fits a linear one, which
  // also penalises bending at the scale of the support: a coarse beam came out 28 % stiff).
  // Zero for every affine and quadratic motion, so it leaves the continuum response (and the
  // patch, rigid, uniaxial and bending behaviour) unchanged. 0 is the thesis model, whose
  // jittered solids relax through these modes; the default 16 removes them (4 leaves a
  // jittered block 5 % soft in tension).
  // Its particle-scale modes bound the explicit time step (stable_time_step()).
  double hourglass_control = 16.0;
  // Order of the moving-least-squares fit of the displacement gradient: 1 is Müller et al.
  // 2004's linear fit anchored at the particle, whose gradient is that of the neighbourhood's
  // centroid (on the surface, inside the body: thin parts bend too easily); 2 (default) fits
  // a quadratic field and takes its gradient at the particle, exact for quadratic fields
  // (bending), so a coarse beam bends as Euler-Bernoulli's (biofab verify cantilever).
  // Where a one-sided surface neighbourhood makes the quadratic gradient's gain |G|^2 more
  // than 4 times the linear one's, its weights are blended toward the linear fit's, so the
  // particle-scale modes stay within the acoustic time step limit.
  int mls_order = 2;
  // Fluid model only: the pressure force with the kernel gradient correction of Bonet & Lok
  // 1999 (see src/forces/fluid_pressure.cpp), exact for a linear pressure field. The plain spiky gradient
  // (false, default, the thesis model) underestimates a pressure gradient by the lattice sum
  // sum_j V_j |W'_ij| x_ij^2 / r_ij (0.956 on a regular lattice at h = 2 s), so a settled
  // column carries about 5 % too steep a pressure. Costs one more pass over the pairs.
  bool gradient_correction = false;
  // Explicit (default): symplectic Euler of every term, the thesis' scheme.
  // Implicit: backward Euler for the elastic, volume and hourglass terms (Baraff & Witkin
  //   1998), for stiff or nearly incompressible materials whose acoustic time step is far
  //   below the thesis' dt = 0.01. Each step minimises the incremental potential
  //   1/(2 dt^2) |x - x_n - dt v_n|_M^2 + r/(2 dt) |x - x_n|^2 + U(x) - f_e . x by Newton
  //   iterations from x_n, each with a backtracking line search, where U is the elastic,
  //   volume and hourglass energy, M the particle masses, r the medium resistance and f_e
  //   the remaining terms (Lennard-Jones, adhesion, attraction, fluid pressure and
  //   viscosity, gravity), taken explicitly at x_n. The Newton matrix M + dt r I + dt^2 K
  //   uses the Hessian K of U with each particle's 9x9 Hessian in F projected to positive
  //   semi-definite (Teran et al. 2005), and is factorised by CHOLMOD with one symbolic
  //   analysis for the run. One iteration is the linearised backward Euler step of Baraff
  //   & Witkin. Then v = (x - x_n) / dt, collisions and damping act on v as in the explicit
  //   scheme and x = x_n + dt v; plastic flow uses the strain at x_n, as explicitly.
  Integrator integrator = Integrator::Explicit;
  // Implicit only: the most Newton iterations per step (>= 1); they stop earlier when a
  // step moves no particle by more than 1e-9 times the largest support radius.
  int newton_iterations = 1;
  int threads = 0;  // OpenMP threads; 0 = the OpenMP default from 2000 particles on, else 1
};

class Simulation {
public:
  // Fixes support radii, rest neighbours, rest volumes and MLS weights from the rest
  // positions. Throws fabcore::InputError on bad settings or particles (naming the field),
  // and when a spheroid has fewer particles than `neighbours`.
  Simulation(ParticleSystem particles, EngineSettings settings);
  ~Simulation();
  Simulation(Simulation&&) noexcept;
  Simulation& operator=(Simulation&&) noexcept;
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // One step of the chosen integrator. Throws fabcore::NumericalError with the message
  // "<quantity> of particle <i> is <value> at step <n> (time <t>); ..." when a force, a
  // velocity, a position or (fluid) a density or pressure is not finite, or when a particle
  // has moved more than 1e12 times the scene size (the diagonal of the rest positions'
  // bounding box) from its rest position, where deformation gradients would overflow;
  // positions and velocities are then those from before the failed step, all finite.
  // The implicit integrator also fails, in the same way, when a particle's stiffness is not
  // finite or the Newton matrix is not positive definite ("implicit system ... at step <n>").
  // Throws fabcore::InputError when dt is not positive.
  void step(double dt);
  // Advances by `duration` in sub-steps no longer than max_dt nor than
  // safety * stable_time_step(), re-estimated before each sub-step (what is left is split
  // evenly). Returns the number of sub-steps. Throws what step() throws, and
  // fabcore::NumericalError when the stable time step is not positive. When `taken` is not
  // null, its extremes are widened by every sub-step.
  struct StepRange {
    double smallest = std::numeric_limits<double>::infinity();
    double largest = 0.0;
    double largest_over_stable = 0.0;  // dt / the stable step estimated before it
  };
  std::size_t advance(double duration, double max_dt, double safety = 1.0, StepRange* taken = nullptr);

  double time() const;
  std::size_t steps() const;
  int threads() const;  // the OpenMP threads its loops run on (EngineSettings::threads resolved)
  // Explicit stability limit: the minimum of the acoustic limit 0.25 hs / (c + |v|max),
  // the viscous limit 0.125 hs^2 / nu_kin (fluid) and the force limit 0.25 sqrt(hs / |a|max)
  // over all particles, with hs = h_i / 2 the smoothing length of the support radius h_i,
  // c the P-wave speed sqrt((lambda + 2 mu + k_v) / rho) (and sqrt(k) for the fluid), and
  // |a| from the last force evaluation, and 1 / omega_hg, omega_hg a bound on the frequency of
  // the hourglass penalty's modes (EngineSettings::hourglass_control).
  // With the implicit integrator the elastic and volume terms set no limit: the acoustic
  // limit is 0.25 hs / (c + |v|max) with c = 0 for the solid and sqrt(k) for the fluid
  // pressure, the viscous limit is unchanged, and |a| is the acceleration of the explicit
  // terms alone (interactions, fluid, gravity), and the pair springs of the explicit
  // interactions add 0.5 / omega with omega^2 = 2 k / m (m the smallest particle mass, k
  // the adhesion stiffness or the Lennard-Jones curvature at its minimum,
  // 36 2^(2/3) epsilon / sigma^2); a solid at rest with none of these has no limit
  // (infinity).
  double stable_time_step() const;

  const ParticleSystem& particles() const;
  const EngineSettings& settings() const;
  void set_positions(const std::vector<Eigen::Vector3d>& positions);    // InputError on size
  void set_velocities(const std::vector<Eigen::Vector3d>& velocities);  // InputError on size

  // What the steps change (time, step count, positions, velocities, the last forces and
  // fluid densities, plastic strains, adhesion links) as bytes, and back: a Simulation made
  // from the same particles and settings that restores these bytes steps on bit for bit as
  // the one that saved them (biofab run --checkpoint-every, --resume). restore_state throws
  // fabcore::InputError naming `source` for bytes that do not fit these particles.
  std::string save_state() const;
  void restore_state(const std::string& bytes, const std::string& source);

  // Diagnostics for metrics.csv / report.json (fixed-order sums).
  double kinetic_energy() const;
  // Solid: s_k sum v_i |det F_i|, with s_k per spheroid such that the rest shape has the
  // sampled volume sum m_i / density; fluid: sum m_i / rho_i.
  double total_volume() const;
  double mean_density() const;  // total mass / total_volume()
  Eigen::Vector3d linear_momentum() const;
  Eigen::Vector3d angular_momentum() const;  // about the origin
  // Wall seconds spent per stage: neighbours, elasticity, fluid, interactions, integrate,
  // implicit_solve (assembly, factorisation and solves of the implicit integrator).
  std::vector<std::pair<std::string, double>> stage_seconds() const;

  // Per-particle fields for outputs.
  const std::vector<double>& support_radii() const;
  std::vector<double> particle_densities() const;  // m_i / (s_k v_i |det F_i|) (solid), rho_i (fluid)
  std::vector<double> volume_ratios() const;       // det F_i
  std::vector<Eigen::Matrix3d> deformation_gradients() const;  // F_i = I + grad u_i
  std::vector<double> plastic_strain_norms() const;
  std::size_t adhesion_links() const;
  // Particles whose moment matrix stayed ill-conditioned with twice the neighbours; their
  // gradient uses the pseudo-inverse (rank-deficient directions get no stiffness).
  std::size_t ill_conditioned_particles() const;

  // Const queries reuse internal scratch space: do not call them concurrently on one
  // Simulation.
  //
  // The conservative part of the model at the current positions with the current plastic
  // strain: elastic, volume, Lennard-Jones and adhesion energy, and its exact negative
  // gradient. Pressure, viscosity, attraction, collisions, gravity and the medium are not
  // included.
  double potential_energy() const;
  std::vector<Eigen::Vector3d> conservative_forces() const;
  // K d: the Hessian K of the elastic, volume and hourglass energy at the current positions
  // with the current plastic strain (per-particle projection included), the stiffness of
  // the implicit integrator, applied to one vector per particle. Without projection it
  // is minus the derivative of conservative_forces() along d (no interaction terms).
  // InputError on size; NumericalError when the stiffness is not finite.
  std::vector<Eigen::Vector3d> stiffness_product(const std::vector<Eigen::Vector3d>& direction) const;

  // The implicit integrator's linear algebra so far (all zero for the explicit one).
  struct ImplicitStatistics {
    std::size_t analyses = 0;          // symbolic analyses of the sparsity pattern
    std::size_t factorisations = 0;    // numeric factorisations
    std::size_t refactorisations = 0;  // of which reused the analysis
    std::size_t newton_iterations = 0;
    std::size_t projected_particles = 0;  // in the last assembly: Hessians that needed the clamp
  };
  ImplicitStatistics implicit_statistics() const;

private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace biofab
