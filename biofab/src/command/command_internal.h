// Pieces of the `biofab` command shared by its sub-commands (run, check, verify): progress
// on a terminal or as lines, the output folder, and the scene checks that refuse or warn
// before anything runs.
#pragma once

#include "biofab/command.h"
#include "biofab/scene.h"

#include "fabcore/stage_timer.h"

#include <iosfwd>
#include <string>
#include <vector>

namespace biofab::detail {

// Progress of a loop over frames: a redrawn bar on a terminal, a line every tenth of the run
// otherwise, nothing when quiet.
class Progress {
public:
  Progress(std::ostream& stream, bool quiet, bool terminal, int frames);
  void update(int frame, double time);
  // Ends a bar that a failure interrupted.
  void abandon();

private:
  std::ostream& stream_;
  bool quiet_, terminal_;
  int frames_;
  fabcore::Clock::time_point start_;
  double last_draw_ = -1.0;
};

std::string join_path(const std::string& folder, const std::string& name);
// Creates the output folder (and its parents); InputError naming --out when it cannot.
void make_folder(const std::string& path);
// InputError naming --out when `path` exists and is not a folder.
void require_folder_or_nothing(const std::string& path);

// The refusal of a fixed time step above the explicit limit, naming both; empty when the
// step is within it or automatic.
std::string time_step_excess(const Scene& scene, double stable);
// Fields a scene sets that its model leaves out: they cost nothing, but the user should know.
std::vector<std::string> ignored_fields(const Scene& scene);

// The memory a run of the scene is expected to take at its peak, from its particle counts
// alone (before anything is sampled): the engine's per-particle state (about 1000 + 96 k
// bytes a particle with k rest neighbours, measured), the step's pair table and the list
// with a skin it is taken from (about 9 + 8 (1 + skin)^3 bytes a pair, each particle paired
// with those within the largest range among the fluid's support, the contact's and the
// Lennard-Jones cutoff) and, with the resolution check, the engine of its companion run with
// half the particles (whose smaller pair table fits where the run's own was built).
struct MemoryEstimate {
  double particles = 0.0;
  double engine = 0.0, pairs = 0.0, companion = 0.0;  // bytes
  double pairs_per_particle = 0.0;                    // of the largest spheroid, within the ranges
  double pair_count = 0.0;                            // all particles' pairs within the ranges
  double total() const { return engine + pairs + companion; }
};
MemoryEstimate expected_memory(const Scene& scene);
// InputError naming the scene when the estimate exceeds what the machine has free.
void require_memory_for(const Scene& scene);

// `biofab verify`: runs the problem, writes DIR/convergence.csv and .svg, prints the table;
// returns 1 when the problem's target is missed at the finest level, else 0.
struct VerifyOptions {
  std::string problem;
  std::string out_dir;  // empty: biofab-verify-PROBLEM
  int levels = 0;       // 0: the default
  int threads = 0;
};
int verify_command(const VerifyOptions& options, std::ostream& out);

}  // namespace biofab::detail
