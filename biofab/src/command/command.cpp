// The `biofab` command line (command.h, biofab/README.md): one parser for run, check and
// verify, then the sub-command; every error becomes one line and an exit status.
#include "biofab/command.h"

#include "biofab/verify.h"
#include "biofab/version.h"

#include "command/command_internal.h"
#include "fabcore/command_line.h"
#include "fabcore/error.h"
#include "output/text_format.h"

#include <ostream>

namespace biofab {

namespace {

using detail::format;

// What the command line asks for.
struct Invocation {
  std::string command;  // run, check, verify, help or version
  std::string scene;    // run, check: the scene file; empty for run: the built-in scene
  RunOptions run;
  std::string resume;   // run --resume DIR
  detail::VerifyOptions verify;
};

std::string verify_synopsis() {
  std::string problems;
  for (const std::string& name : verification_problems()) problems += (problems.empty() ? "" : ", ") + name;
  return "biofab verify PROBLEM --out DIR [--levels N] [--threads N]; problems: " + problems;
}

Invocation parse_command_line(const std::vector<std::string>& arguments, bool terminal) {
  Invocation invocation;
  const std::string& command = arguments.front();
  if (command == "--help" || command == "-h" || command == "help") invocation.command = "help";
  else if (command == "--version") invocation.command = "version";
  else if (command == "run" || command == "check" || command == "verify") invocation.command = command;
  else throw fabcore::InputError("unknown command '" + command + "'; use run, check or verify (see biofab --help)");
  if (invocation.command == "help" || invocation.command == "version") return invocation;

  const bool run = command == "run", verify = command == "verify";
  fabcore::CommandLine line(arguments, verify ? verify_synopsis() : "see biofab --help", 1);
  if (line.contains("--help") || line.contains("-h")) {
    invocation.command = "help";
    return invocation;
  }
  invocation.run.terminal = terminal;
  std::string& positional = verify ? invocation.verify.problem : invocation.scene;
  while (line.next()) {
    if ((run || verify) && line.is("--out")) {
      std::string& out = verify ? invocation.verify.out_dir : invocation.run.out_dir;
      out = line.value();
      if (out.empty()) line.fail("--out needs a folder name");
    } else if ((run || verify) && line.is("--threads")) {
      (verify ? invocation.verify.threads : invocation.run.threads) = static_cast<int>(line.integer(1));
    } else if (verify && line.is("--levels")) {
      invocation.verify.levels = static_cast<int>(line.integer(1, 5));
    } else if (run && line.is("--frames")) {
      invocation.run.frames = static_cast<int>(line.integer(1));
    } else if (run && line.is("--force")) {
      invocation.run.force = true;
    } else if (run && line.is("--checkpoint-every")) {
      invocation.run.checkpoint_every = static_cast<int>(line.integer(1));
    } else if (run && line.is("--resume")) {
      invocation.resume = line.value();
      if (invocation.resume.empty()) line.fail("--resume needs the output folder of the run to continue");
    } else if (run && line.is("--quiet")) {
      invocation.run.quiet = true;
    } else if (line.is_option()) {
      line.unknown_option("biofab " + command);
    } else if (positional.empty()) {
      positional = line.current();
    } else if (verify) {
      line.fail("biofab verify takes one problem; got '" + positional + "' and '" + line.current() + "'");
    } else {
      line.fail("biofab " + command + " takes one scene file; got '" + positional + "' and '" + line.current() + "'");
    }
  }
  if (verify && positional.empty()) line.fail("biofab verify needs a problem");
  if (!invocation.resume.empty()) {
    if (!positional.empty())
      line.fail("biofab run --resume takes the scene from the checkpoint; leave out '" + positional + "'");
    if (line.contains("--out")) line.fail("biofab run --resume DIR writes into DIR; leave out --out");
    if (line.contains("--force")) line.fail("biofab run --resume keeps the --force of the run it continues; leave it out");
    invocation.run.out_dir = invocation.resume;
  }
  if (command == "check" && positional.empty())
    throw fabcore::InputError("biofab check needs a scene file: biofab check SCENE.json");
  return invocation;
}

void print_run_summary(const RunReport& report, const RunOptions& options, std::ostream& out, std::ostream& err) {
  out << "wrote " << report.frames + 1 << " frames of " << report.particles << " particles to " << options.out_dir
      << " (" << report.steps << " steps, " << format("%.2f", report.wall_seconds) << " s)\n";
  if (report.has_indicators) {
    const RunIndicators& a = report.indicators;
    out << "accuracy: largest " << (report.fluid ? "density" : "volume") << " drift "
        << format("%.3g", 100.0 * (report.fluid ? a.largest_density_drift : a.largest_volume_drift))
        << " %, momentum drift "
        << format("%.3g", a.momentum_scale > 0.0 ? a.largest_momentum_drift / a.momentum_scale : 0.0)
        << " of sum m|v|, largest energy increase per step " << format("%.3g", a.largest_energy_increase_per_step)
        << ", neighbour change " << a.largest_neighbour_change << ", dt / stable step "
        << format("%.3g", a.largest_dt_over_stable) << " (report.json: accuracy)\n";
  }
  if (report.resolution.done) {
    const ResolutionCheck& r = report.resolution;
    out << "resolution: against half the particles the doublet length differs by up to "
        << format("%.3g", r.length_difference) << " R and the contact length by " << format("%.3g", r.contact_difference)
        << " R; this run's own error is about " << format("%.3g", r.estimated_error)
        << " R (report.json: resolution)\n";
  }
  if (report.surface.enabled) {
    const SurfaceSummary& s = report.surface;
    out << "surfaces: " << s.frames << " in surface/ (" << s.mode << ", voxel " << format("%g", s.voxel_size)
        << "), volume change up to " << format("%.3g", 100.0 * s.largest_volume_change) << " %";
    if (s.has_drift)
      out << ", drift from the particles' own surface up to " << format("%.3g", 100.0 * s.largest_volume_difference)
          << " % in volume and " << format("%.3g", s.largest_distance_voxels) << " voxels";
    out << ", at least " << format("%.3g", 100.0 * s.smallest_inside_share)
        << " % of the particles inside their surface (report.json: surface)\n";
  }
  for (const std::string& warning : report.warnings) err << "biofab: warning: " << warning << "\n";
}

}  // namespace

std::string usage() {
  return "biofab " + version() +
         ": SPH simulation of the fusion of bioprinted cell spheroids\n"
         "\n"
         "usage:\n"
         "  biofab run [SCENE.json] [--out DIR] [--threads N] [--frames N] [--force] [--quiet]\n"
         "             [--checkpoint-every K]\n"
         "      run the scene (without SCENE: the built-in scene of thesis figure 5.4) and write\n"
         "      DIR/particles/frame_%05d.ply, DIR/metrics.csv and DIR/report.json\n"
         "      (DIR defaults to biofab-output)\n"
         "  biofab run --resume DIR [--threads N] [--frames N] [--quiet] [--checkpoint-every K]\n"
         "      continue a run that was stopped from its last checkpoint in DIR; its frames and\n"
         "      tables come out as those of a run that was never stopped\n"
         "  biofab check SCENE.json\n"
         "      validate the scene and print its particles and stable time step, without running;\n"
         "      refuses (exit status 2) a fixed time.dt above the stable time step\n"
         "  biofab verify PROBLEM [--out DIR] [--levels N] [--threads N]\n"
         "      run a verification problem at N increasing resolutions (default 4, at most 5) and\n"
         "      write DIR/convergence.csv and DIR/convergence.svg (DIR defaults to\n"
         "      biofab-verify-PROBLEM); prints the errors and the observed order. Problems:\n" +
         verification_problem_help() +
         "  biofab --help | --version\n"
         "\n"
         "options:\n"
         "  --out DIR      output folder (created; existing files of the same names are replaced)\n"
         "  --threads N    OpenMP threads (results do not depend on N)\n"
         "  --levels N     verify: number of resolutions, coarsest first\n"
         "  --frames N     run N frames instead of the scene's time.frames\n"
         "  --force        run a fixed time.dt above the stable time step (refused otherwise)\n"         "  --checkpoint-every K  run: keep the whole state in DIR/checkpoint.bin every K frames\n"
         "                 (removed when the run completes), for --resume\n"
         "  --quiet        no progress output\n"
         "\n"
         "exit status: 0 done, 1 a verification target missed (biofab verify), 2 bad input (scene,\n"
         "arguments), 3 numerical failure\n";
}

int biofab_main(const std::vector<std::string>& arguments, std::ostream& out, std::ostream& err, bool terminal) {
  try {
    if (arguments.empty()) {
      err << usage();
      return 2;
    }
    const Invocation invocation = parse_command_line(arguments, terminal);
    if (invocation.command == "help") {
      out << usage();
      return 0;
    }
    if (invocation.command == "version") {
      out << "biofab " << version() << "\n";
      return 0;
    }
    if (invocation.command == "verify") return detail::verify_command(invocation.verify, out);
    if (invocation.command == "check") {
      const Scene scene = load_scene(invocation.scene);
      std::string refusal;
      out << check_scene(scene, &refusal);
      if (!refusal.empty()) throw fabcore::InputError(scene.source + ": " + refusal);
      return 0;
    }
    if (!invocation.resume.empty()) {
      const RunReport report = resume_run(invocation.run, err);
      if (!invocation.run.quiet) print_run_summary(report, invocation.run, out, err);
      return 0;
    }
    const Scene scene = invocation.scene.empty() ? parse_scene(builtin_scene_text(), builtin_scene_name)
                                                 : load_scene(invocation.scene);
    const RunReport report = run_scene(scene, invocation.run, err);
    if (!invocation.run.quiet) print_run_summary(report, invocation.run, out, err);
    return 0;
  } catch (const fabcore::Error& error) {
    err << "biofab: " << (fabcore::exit_status(error) == 3 ? "numerical failure: " : "error: ") << error.what() << "\n";
    return fabcore::exit_status(error);
  } catch (const std::exception& error) {
    err << "biofab: internal error: " << error.what() << "\n";
    return 1;
  }
}

}  // namespace biofab
