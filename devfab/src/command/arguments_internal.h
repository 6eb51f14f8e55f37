// The command lines of the devfab command (see command.h), read and validated into what each
// command runs, before any mesh is read or anything computed: devfab_main runs what
// parse_command returns. Every bad argument is a fabcore::InputError naming the argument and
// the rule; nothing here reads a file or starts a stage of the pipeline.
#pragma once

#include "devfab/blueprint.h"
#include "devfab/field.h"
#include "devfab/layout.h"
#include "devfab/prepare.h"

#include <cstddef>
#include <string>
#include <vector>

namespace devfab::internal {

// Completes every message about the arguments.
inline const char* const command_help = "see devfab --help";

// devfab field MESH --out DIR [options], or devfab field --bench [--sizes ...] [--paths N].
struct FieldArguments {
  std::string mesh;
  std::string out;
  std::size_t paths = 200;
  bool bench = false;
  bool quiet = false;
  std::vector<std::size_t> sizes{10000, 50000, 200000};
  PrepareOptions prepare;
  FieldOptions field;
};

// devfab layout, and devfab run, sweep and compare (which add the blueprint's options).
struct LayoutArguments {
  std::string mesh;
  std::string out;
  std::size_t paths = 200;
  bool quiet = false;
  int threads = 0;  // 0: OpenMP's default
  std::string symmetry;
  PrepareOptions prepare;
  FieldOptions field;
  LayoutOptions layout;
  // devfab run only.
  double result_emax = 0.0;  // the bound of the strips, of which layout.emax is a share
  BlueprintOptions blueprint;
  std::size_t refinements = 4;
};

// devfab sweep: the error bounds of --emax E,E,... and the options of devfab run.
struct SweepArguments {
  std::vector<double> bounds;
  LayoutArguments run;
};

// devfab generate SHAPE FILE [--faces N].
struct GenerateArguments {
  std::string shape;
  std::string file;
  std::size_t faces = 0;  // 0: the shape's own size
};

// `arguments` is the whole command line (without the program name), its first word the command.
FieldArguments parse_field(const std::vector<std::string>& arguments);
// `devfab layout` (run false) or `devfab run` (run true: the mesh may be left out, emax has
// a default, and the blueprint's options are read).
LayoutArguments parse_layout(const std::vector<std::string>& arguments, bool run);
SweepArguments parse_sweep(const std::vector<std::string>& arguments);
GenerateArguments parse_generate(const std::vector<std::string>& arguments);

// The command a command line asks for, with its arguments (only those of `kind` are read).
struct Command {
  enum class Kind { Usage, Help, Version, Field, Layout, Run, Sweep, Compare, Generate };
  Kind kind = Kind::Usage;  // Usage: no arguments at all
  FieldArguments field;
  LayoutArguments layout;  // layout, run and compare
  SweepArguments sweep;
  GenerateArguments generate;
};
Command parse_command(const std::vector<std::string>& arguments);

}  // namespace devfab::internal
