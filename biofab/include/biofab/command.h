// The `biofab` command: `biofab run`, `biofab check`, --help and --version. The logic
// lives here, not in main(), so tests drive the command exactly as a user does.
#pragma once

#include "biofab/output.h"
#include "biofab/scene.h"

#include <iosfwd>
#include <string>
#include <vector>

namespace biofab {

struct RunOptions {
  std::string out_dir = "biofab-output";  // --out DIR
  int threads = 0;                        // --threads N; 0 = the OpenMP default
  int frames = 0;                         // --frames N overrides time.frames; 0 = the scene's
  bool quiet = false;                     // --quiet: no progress
  bool force = false;                     // --force: run a fixed dt above the stable time step
  bool terminal = false;                  // progress as a bar (stderr is a terminal) or as lines
  // --checkpoint-every K: DIR/checkpoint.bin holds the whole state of the run after every K-th
  // frame and after the last (replaced atomically, so a killed run keeps the one before);
  // 0 = none.
  int checkpoint_every = 0;
};

// Runs a validated scene and writes its outputs under options.out_dir (created here, only
// after the particles and the engine were set up, so a scene the engine refuses leaves
// nothing behind). A fixed dt above the stable time step is refused (InputError) unless
// options.force, then it is a warning of the report. fabcore::InputError before anything is written; on a
// fabcore::NumericalError the frames so far, metrics.csv and report.json (status
// "numerical failure") are kept and the error is rethrown with the output folder named.
RunReport run_scene(const Scene& scene, const RunOptions& options, std::ostream& progress);

// biofab run --resume DIR: continues the run whose checkpoint is options.out_dir/checkpoint.bin
// from the frame after it, with the scene, the frame count, --force and --checkpoint-every of
// the run that wrote it (options.frames, when set, runs a complete run on to more frames;
// options.checkpoint_every, when set, replaces its K). The frames, metrics.csv and pairs.csv
// come out bit for bit as those of a run that was never stopped, whatever the thread counts.
// fabcore::InputError when there is no checkpoint, it is not one of this biofab, or the run
// already stands at its last frame.
RunReport resume_run(const RunOptions& options, std::ostream& progress);

// What `biofab check` prints: particles per spheroid and the stable time step against the
// scene's dt. Builds the particles and the engine but runs no step. `refusal`, when given,
// receives why a fixed dt above the stable time step is refused (empty when it is not).
std::string check_scene(const Scene& scene, std::string* refusal = nullptr);

// The whole command line (arguments without the program name). Returns the exit status:
// 1 when `biofab verify` misses its target (the table and files are written all the same),
// 0 done, 2 bad input (one line on `err`), 3 numerical failure (one line on `err`).
// `terminal`: stderr is a terminal, so progress is drawn as a bar.
int biofab_main(const std::vector<std::string>& arguments, std::ostream& out, std::ostream& err,
                bool terminal = false);

std::string usage();

}  // namespace biofab
