// The problems of `biofab verify`, listed once (a new problem is a new file and one line
// here), and the one place that checks a request and runs it level by level.
#include "verify/verify_internal.h"

#include "fabcore/error.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace biofab {

namespace {

using detail::Problem;

// In the order of the help text.
const std::vector<Problem>& registry() {
  static const std::vector<Problem> problems = {
      detail::patch_problem(),       detail::tension_problem(),     detail::torsion_problem(),
      detail::cantilever_problem(),  detail::hydrostatic_problem(), detail::coalescence_problem(),
      detail::fusion_problem()};
  return problems;
}

constexpr int most_levels = 5;

std::string problem_list() {
  std::string list;
  for (const Problem& problem : registry()) list += (list.empty() ? "" : ", ") + problem.name;
  return list;
}

const Problem& find_problem(const std::string& name) {
  for (const Problem& problem : registry())
    if (problem.name == name) return problem;
  throw fabcore::InputError("unknown verification problem '" + name + "'; choose one of " + problem_list());
}

}  // namespace

std::vector<std::string> verification_problems() {
  std::vector<std::string> names;
  for (const Problem& problem : registry()) names.push_back(problem.name);
  return names;
}

std::string verification_problem_help() {
  std::string text;
  for (const Problem& problem : registry()) {
    for (std::size_t line = 0; line < problem.help.size(); ++line) {
      std::string lead = line == 0 ? problem.name : std::string();
      lead.resize(11, ' ');
      text += "        " + lead + " " + problem.help[line] + "\n";
    }
  }
  return text;
}

void check_verification(const std::string& problem, int levels, int threads) {
  find_problem(problem);
  if (levels < 1 || levels > most_levels)
    throw fabcore::InputError("--levels " + std::to_string(levels) + ": must lie in 1.." + std::to_string(most_levels));
  if (threads < 0) throw fabcore::InputError("--threads must be >= 0");
}

VerifyResult run_verification(const std::string& name, int levels, int threads) {
  check_verification(name, levels, threads);
  const Problem& problem = find_problem(name);
  VerifyResult result;
  result.problem = problem.name;
  result.quantity = problem.quantity;
  if (problem.run_levels) {
    result.levels = problem.run_levels(levels, threads);
  } else {
    for (int level = 0; level < levels; ++level) result.levels.push_back(problem.run_level(level, threads));
  }
  result.notes = problem.findings;
  if (problem.target) {
    const VerifyLevel& finest = result.levels.back();
    const std::string figures = problem.target->figures ? problem.target->figures(finest) : std::string();
    result.target_met = problem.target->met(finest);
    result.notes.push_back("target: " + problem.target->text +
                           (figures.empty() ? std::string() : " (finest level: " + figures + ")") + ": " +
                           (*result.target_met ? "met" : "MISSED"));
  }
  return result;
}

double observed_order(const std::vector<VerifyLevel>& levels) {
  std::vector<double> x, y;
  for (const VerifyLevel& level : levels) {
    if (level.error > 0.0 && std::isfinite(level.error) && level.spacing > 0.0) {
      x.push_back(std::log(level.spacing));
      y.push_back(std::log(level.error));
    }
  }
  if (x.size() < 2) return std::numeric_limits<double>::quiet_NaN();
  return detail::fitted_slope(x, y);
}

}  // namespace biofab
