// modes: zero-energy (hourglass) modes of the nodal MLS integration. The torsion sphere on
// the scene sampling (jitter 0.25) runs for 30 analytic periods without damping, without
// and with hourglass control 0.1. Measured: the amplitude of the upper hemisphere's
// angular velocity over the last period against the first (1 for a linear undamped mode;
// energy leaking into other, spurious modes lowers it), and the particle disorder as the
// non-affine fraction of the velocity field (NonAffineMeter) averaged over the first and
// the last period. The error is 1 - amplitude ratio without hourglass control.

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

constexpr double modes_periods = 30.0;
constexpr double modes_hourglass = 0.1;

VerifyLevel modes_level(int level, int threads) {
  static const std::size_t counts[] = {250, 500, 1000, 2000, 4000};
  const std::size_t count = counts[level];
  const double radius = 1.0;
  const double period = torsion_period();
  const Clock::time_point start = Clock::now();
  TorsionRun plain_run;
  plain_run.count = count;
  plain_run.jitter = 0.25;
  plain_run.periods = modes_periods;
  plain_run.track_modes = true;
  const TorsionMeasure plain = torsion_measure(plain_run, threads);
  const double seconds = seconds_since(start);
  TorsionRun controlled_run = plain_run;
  controlled_run.hourglass = modes_hourglass;
  const TorsionMeasure controlled = torsion_measure(controlled_run, threads);
  VerifyLevel result = level_result(level, count, particle_spacing(radius, count), plain.dt, plain.steps, seconds,
                                    1.0, plain.last_amplitude / plain.first_amplitude);
  result.details = "non-affine fraction of the mode " + format("%.4f", plain.initial_non_affine) + ", first period " +
                   format("%.4f", plain.first_non_affine) + ", last period " +
                   format("%.4f", plain.last_non_affine) + "; with hourglass control 0.1: amplitude ratio " +
                   format("%.4f", controlled.last_amplitude / controlled.first_amplitude) + ", non-affine " +
                   format("%.4f", controlled.first_non_affine) + " -> " + format("%.4f", controlled.last_non_affine) +
                   "; periods " + format("%.4f", plain.period) + " / " + format("%.4f", controlled.period) +
                   " (analytic " + format("%.4f", period) + ")";
  return result;
}

}  // namespace

Problem modes_problem() {
  Problem problem;
  problem.name = "modes";
  problem.help = {"zero-energy modes: torsion amplitude of a jittered sphere after",
                  "30 periods, without and with hourglass control"};
  problem.quantity = "torsion amplitude after 30 periods / first period (jitter 0.25)";
  problem.findings = {"E = 3, nu = 0.3, volume term off, kernel rest volumes, no damping; error = 1 - amplitude "
                      "ratio without hourglass control",
                      "non-affine fraction: the part of the neighbours' relative velocities (15 nearest) that no "
                      "local affine field explains; zig-zag (zero-energy) motion raises it toward 1"};
  problem.run_level = modes_level;
  return problem;
}

}  // namespace biofab::detail
