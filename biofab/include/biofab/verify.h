// Verification problems of the biofab engine with analytic or exact references (`biofab
// verify`): each runs at increasing resolutions and reports its error per level, the run time
// and the observed order of convergence, as convergence.csv and a log-log plot.
#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace biofab {

// One resolution of a verification problem: one row of convergence.csv.
struct VerifyLevel {
  int level = 0;
  std::size_t particles = 0;
  double spacing = 0.0;   // particle spacing, the length scale of the order of convergence
  double dt = 0.0;        // time step (0 for a static problem)
  std::size_t steps = 0;  // time steps, or the solver's force evaluations for a static problem
  double seconds = 0.0;   // wall seconds of this level
  double error = 0.0;     // relative error of `measured` against `reference`
  double reference = 0.0;
  double measured = 0.0;
  // Relative error of the problem's second target quantity where it has one (tension:
  // Poisson's ratio; coalescence: 1 - the moment ratio, the merged drop's departure from a
  // sphere), else 0.
  double second_error = 0.0;
  // Further measured quantities by name, those a problem's target judges beside the error
  // (tension: E and nu on the scene sampling); extra columns of convergence.csv.
  std::vector<std::pair<std::string, double>> quantities;
  std::string details;  // further measured figures of the level, for the printed table
  double quantity(const std::string& name) const;  // NaN when the level has none of that name
};

struct VerifyResult {
  std::string problem;
  std::string quantity;  // what reference and measured are, e.g. "Young's modulus E"
  std::vector<VerifyLevel> levels;
  std::vector<std::string> notes;  // summary lines (findings, the target) printed after the table
  // Whether the finest level met the problem's target; empty for a problem without one.
  std::optional<bool> target_met;
};

// The problems `biofab verify` knows, in the order of the help text.
std::vector<std::string> verification_problems();
// One line per problem: name and what it checks.
std::string verification_problem_help();

// Throws fabcore::InputError for an unknown problem (naming the known ones), a level count
// outside 1..5 or negative threads: the checks of run_verification(), for a front end that
// wants them before it starts.
void check_verification(const std::string& problem, int levels, int threads);

// Runs `problem` at its `levels` coarsest default resolutions (1 <= levels <= 5) with
// `threads` OpenMP threads (0 = the engine's default). fabcore::InputError for an unknown
// problem or a bad level count; fabcore::NumericalError when the engine fails.
VerifyResult run_verification(const std::string& problem, int levels, int threads);

// Least-squares slope of log(error) against log(spacing) over the levels with a positive
// error; NaN with fewer than two such levels.
double observed_order(const std::vector<VerifyLevel>& levels);

std::string convergence_csv(const VerifyResult& result);
// Error against wall seconds, log-log, one labelled point per level, with tick labels.
std::string convergence_svg(const VerifyResult& result);
// The table and the observed order as printed by `biofab verify`.
std::string convergence_table(const VerifyResult& result);

}  // namespace biofab
