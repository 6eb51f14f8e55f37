// `biofab verify PROBLEM`: the problem's convergence table, printed and written as CSV and SVG.
#include "biofab/verify.h"

#include "command/command_internal.h"
#include "fabcore/mesh_io.h"

#include <ostream>

namespace biofab::detail {

namespace {

// Four levels keep the finest default level of every problem within about two minutes on two cores.
constexpr int default_verify_levels = 4;

}  // namespace

int verify_command(const VerifyOptions& options, std::ostream& out) {
  const int levels = options.levels > 0 ? options.levels : default_verify_levels;
  const std::string out_dir = options.out_dir.empty() ? "biofab-verify-" + options.problem : options.out_dir;
  check_verification(options.problem, levels, options.threads);
  require_folder_or_nothing(out_dir);
  const VerifyResult result = run_verification(options.problem, levels, options.threads);
  make_folder(out_dir);
  fabcore::write_file_atomic(join_path(out_dir, "convergence.csv"), convergence_csv(result));
  fabcore::write_file_atomic(join_path(out_dir, "convergence.svg"), convergence_svg(result));
  out << convergence_table(result);
  out << "wrote " << join_path(out_dir, "convergence.csv") << " and " << join_path(out_dir, "convergence.svg") << "\n";
  // A missed target is a result, not an error: the table is written, and the status says so.
  return result.target_met.has_value() && !*result.target_met ? 1 : 0;
}

}  // namespace biofab::detail
