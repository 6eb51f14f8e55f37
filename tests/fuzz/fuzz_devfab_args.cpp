// libFuzzer target of devfab's command lines: every input is an argument vector, one argument
// per line ('\n' separates them; a last empty line is dropped), the first the command word,
// read by devfab::internal::parse_command exactly as devfab_main reads it before it runs
// anything. Bad arguments must end in a fabcore::InputError; arguments that are accepted
// must hold the rules `devfab --help` gives for every option.
#include "fuzz_support.h"

#include "command/arguments_internal.h"

#include "fabcore/error.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace {

using devfab::internal::Command;
using fab_fuzz::require;

std::vector<std::string> split_arguments(const std::uint8_t* data, std::size_t size) {
  std::vector<std::string> arguments;
  const std::string text(reinterpret_cast<const char*>(data), size);
  std::size_t start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    arguments.push_back(text.substr(start, end - start));
    start = end + 1;
  }
  return arguments;
}

bool positive(double x) { return std::isfinite(x) && x > 0.0; }

void check_field_options(const devfab::PrepareOptions& prepare, const devfab::FieldOptions& field) {
  require(std::isfinite(field.alignment_weight) && field.alignment_weight >= 0.0, "--alignment not a finite number >= 0");
  require(positive(field.smoothing_length), "--smoothing-length not a finite number > 0");
  require(positive(prepare.target_edge_fraction), "--target-edge not a finite number > 0");
}

void check_layout(const devfab::internal::LayoutArguments& parsed) {
  require(!parsed.out.empty(), "accepted without --out");
  require(parsed.layout.emax > 0.0 && parsed.layout.emax < 1.0, "--emax outside (0, 1)");
  require(parsed.layout.max_arcs >= 2 && parsed.layout.max_arcs <= 1000, "--max-arcs outside 2..1000");
  require(parsed.layout.max_insertions >= 1 && parsed.layout.max_insertions <= 100000,
          "--max-insertions outside 1..100000");
  require(parsed.layout.max_seconds == 0.0 || positive(parsed.layout.max_seconds), "--max-seconds not > 0");
  require(parsed.symmetry.empty() || parsed.symmetry == "x" || parsed.symmetry == "y" || parsed.symmetry == "z",
          "--symmetry not x, y or z");
  require(parsed.threads >= 0 && parsed.threads <= 1024, "--threads outside 1..1024");
  require(parsed.paths >= 1 && parsed.paths <= 1000000, "--paths outside 1..1000000");
  require(parsed.refinements <= 20, "--refinements outside 0..20");
  require(positive(parsed.blueprint.page.width_mm) && positive(parsed.blueprint.page.height_mm),
          "--page not a finite page size");
  require(parsed.blueprint.size_mm == 0.0 || positive(parsed.blueprint.size_mm), "--size not > 0");
  require(parsed.blueprint.scale == 0.0 || positive(parsed.blueprint.scale), "--scale not > 0");
  check_field_options(parsed.prepare, parsed.field);
}

void check_command(const Command& command) {
  switch (command.kind) {
    case Command::Kind::Usage:
    case Command::Kind::Help:
    case Command::Kind::Version: break;
    case Command::Kind::Field:
      if (!command.field.bench) {
        require(!command.field.mesh.empty(), "devfab field accepted without a MESH");
        require(!command.field.out.empty(), "devfab field accepted without --out");
      }
      for (std::size_t size : command.field.sizes) require(size >= 100, "--sizes entry < 100");
      check_field_options(command.field.prepare, command.field.field);
      break;
    case Command::Kind::Layout:
      require(!command.layout.mesh.empty(), "devfab layout accepted without a MESH");
      check_layout(command.layout);
      break;
    case Command::Kind::Run:
    case Command::Kind::Compare: check_layout(command.layout); break;
    case Command::Kind::Sweep:
      require(!command.sweep.bounds.empty(), "devfab sweep without error bounds");
      for (double e : command.sweep.bounds) require(e > 0.0 && e < 1.0, "a sweep --emax entry outside (0, 1)");
      check_layout(command.sweep.run);
      break;
    case Command::Kind::Generate: {
      const std::vector<std::string> shapes = {"cylinder", "cone",   "torus",    "disk",   "ellipsoid",
                                               "square",   "saddle", "helicoid", "capsule"};
      require(std::find(shapes.begin(), shapes.end(), command.generate.shape) != shapes.end(), "an unknown shape");
      require(command.generate.faces == 0 || (command.generate.faces >= 100 && command.generate.faces <= 100000000),
              "--faces outside 100..10^8");
      break;
    }
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::vector<std::string> arguments = split_arguments(data, size);
  try {
    check_command(devfab::internal::parse_command(arguments));
  } catch (const fabcore::InputError& error) {
    require(error.what()[0] != '\0', "an InputError without a message");
  }
  return 0;
}
