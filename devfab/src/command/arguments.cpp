// The command lines of the devfab command (see arguments_internal.h): read left to right by
// fabcore::CommandLine, each value checked against its rule as it is read.
#include "command/arguments_internal.h"

#include "fabcore/command_line.h"
#include "fabcore/error.h"

#include <algorithm>

namespace devfab::internal {
namespace {

// The options devfab field and devfab layout share (preparation, field, --quiet): true when
// the current argument was one of them.
bool read_field_option(fabcore::CommandLine& line, PrepareOptions& prepare, FieldOptions& field, bool& quiet) {
  if (line.is("--alignment")) {
    field.alignment_weight = line.number();
    if (field.alignment_weight < 0) line.fail("--alignment must be >= 0");
  } else if (line.is("--smoothing-length")) {
    field.smoothing_length = line.number();
    if (!(field.smoothing_length > 0)) line.fail("--smoothing-length must be > 0");
  } else if (line.is("--target-edge")) {
    prepare.target_edge_fraction = line.number();
    if (!(prepare.target_edge_fraction > 0)) line.fail("--target-edge must be > 0");
  } else if (line.is("--remesh")) {
    prepare.force_remesh = true;
  } else if (line.is("--no-remesh")) {
    prepare.allow_remesh = false;
  } else if (line.is("--quiet")) {
    quiet = true;
  } else {
    return false;
  }
  return true;
}

}  // namespace

FieldArguments parse_field(const std::vector<std::string>& arguments) {
  FieldArguments parsed;
  bool paths_given = false;
  fabcore::CommandLine line(arguments, command_help, 1);
  while (line.next()) {
    if (line.is("--out")) {
      parsed.out = line.value();
    } else if (line.is("--paths")) {
      const double count = line.number();
      if (count < 0) line.fail("--paths must be >= 0");
      // The cast of a larger double is undefined; devfab layout takes at most as many.
      if (count > 1000000) line.fail("--paths must be at most 1000000");
      parsed.paths = static_cast<std::size_t>(count);
      paths_given = true;
    } else if (read_field_option(line, parsed.prepare, parsed.field, parsed.quiet)) {
    } else if (line.is("--bench")) {
      parsed.bench = true;
    } else if (line.is("--sizes")) {
      parsed.sizes.clear();
      for (double size : line.numbers()) {
        if (size < 100) line.fail("--sizes entries must be >= 100");
        // The cast of a larger double is undefined (and no torus of more faces is made).
        if (size > 100000000) line.fail("--sizes entries must be at most 100000000 (faces of the torus)");
        parsed.sizes.push_back(static_cast<std::size_t>(size));
      }
    } else if (line.is_option()) {
      line.unknown_option("devfab field");
    } else if (parsed.mesh.empty()) {
      parsed.mesh = line.current();
    } else {
      line.fail("more than one mesh given: " + line.current());
    }
  }
  if (parsed.bench) {
    if (!paths_given) parsed.paths = 1000;
    return parsed;
  }
  if (parsed.mesh.empty()) line.fail("devfab field needs a MESH");
  if (parsed.out.empty()) line.fail("devfab field needs --out DIR");
  return parsed;
}

LayoutArguments parse_layout(const std::vector<std::string>& arguments, bool run) {
  LayoutArguments parsed;
  bool emax_given = false;
  const std::string command = run ? "devfab run" : "devfab layout";
  if (run) parsed.layout.emax = 0.02;
  fabcore::CommandLine line(arguments, command_help, 1);
  while (line.next()) {
    if (run && line.is("--page")) {
      parsed.blueprint.page = parse_page_size(line.value());
      continue;
    }
    if (run && line.is("--size")) {
      parsed.blueprint.size_mm = line.number();
      if (!(parsed.blueprint.size_mm > 0)) line.fail("--size must be > 0 (millimetres: the real object's largest extent)");
      continue;
    }
    if (run && line.is("--scale")) {
      parsed.blueprint.scale = line.number();
      if (!(parsed.blueprint.scale > 0)) line.fail("--scale must be > 0 (millimetres per unit of the mesh)");
      continue;
    }
    if (run && line.is("--tabs")) {
      parsed.blueprint.tabs = true;
      continue;
    }
    if (run && line.is("--refinements")) {
      parsed.refinements = static_cast<std::size_t>(line.integer(0, 20));
      continue;
    }
    if (line.is("--out")) {
      parsed.out = line.value();
    } else if (line.is("--emax")) {
      parsed.layout.emax = line.number();
      if (!(parsed.layout.emax > 0 && parsed.layout.emax < 1)) line.fail("--emax must be a fraction in (0, 1) of the bounding-box diagonal");
      emax_given = true;
    } else if (line.is("--max-arcs")) {
      parsed.layout.max_arcs = static_cast<std::size_t>(line.integer(2, 1000));
    } else if (line.is("--max-insertions")) {
      parsed.layout.max_insertions = static_cast<std::size_t>(line.integer(1, 100000));
    } else if (line.is("--max-seconds")) {
      parsed.layout.max_seconds = line.number();
      if (!(parsed.layout.max_seconds > 0)) line.fail("--max-seconds must be > 0");
    } else if (line.is("--tjunctions")) {
      parsed.layout.tjunctions = true;
    } else if (line.is("--reshape")) {
      parsed.layout.reshape = true;
    } else if (line.is("--symmetry")) {
      parsed.symmetry = line.value();
      if (parsed.symmetry != "x" && parsed.symmetry != "y" && parsed.symmetry != "z")
        line.fail("--symmetry must be x, y or z (the normal of the mirror plane through the centre)");
    } else if (line.is("--threads")) {
      parsed.threads = static_cast<int>(line.integer(1, 1024));
    } else if (line.is("--paths")) {
      parsed.paths = static_cast<std::size_t>(line.integer(1, 1000000));
    } else if (read_field_option(line, parsed.prepare, parsed.field, parsed.quiet)) {
    } else if (line.is_option()) {
      line.unknown_option(command);
    } else if (parsed.mesh.empty()) {
      parsed.mesh = line.current();
    } else {
      line.fail("more than one mesh given: " + line.current());
    }
  }
  if (!run && parsed.mesh.empty()) line.fail("devfab layout needs a MESH");
  if (!run && !emax_given) line.fail("devfab layout needs --emax E (a fraction of the bounding-box diagonal, e.g. 0.01)");
  if (parsed.out.empty()) line.fail(command + " needs --out DIR");
  return parsed;
}

SweepArguments parse_sweep(const std::vector<std::string>& arguments) {
  SweepArguments parsed;
  std::vector<std::string> rest;
  for (std::size_t k = 0; k < arguments.size(); ++k) {
    if (arguments[k] == "--emax" && k + 1 < arguments.size()) {
      fabcore::CommandLine line({"sweep", "--emax", arguments[k + 1]}, command_help, 1);
      line.next();
      for (double e : line.numbers()) {
        if (!(e > 0 && e < 1)) line.fail("--emax entries must be fractions in (0, 1) of the bounding-box diagonal");
        parsed.bounds.push_back(e);
      }
      ++k;
      continue;
    }
    rest.push_back(arguments[k]);
  }
  if (parsed.bounds.empty()) parsed.bounds = {0.005, 0.01, 0.02, 0.05};
  parsed.run = parse_layout(rest, true);
  return parsed;
}

GenerateArguments parse_generate(const std::vector<std::string>& arguments) {
  fabcore::CommandLine line(arguments, command_help, 1);
  std::vector<std::string> operands;
  GenerateArguments parsed;
  while (line.next()) {
    if (line.is("--faces")) {
      parsed.faces = static_cast<std::size_t>(line.integer(100, 100000000));
      continue;
    }
    if (line.is_option()) line.unknown_option("devfab generate");
    operands.push_back(line.current());
  }
  if (operands.size() != 2) line.fail("devfab generate needs SHAPE and FILE");
  parsed.shape = operands[0];
  parsed.file = operands[1];
  if (parsed.faces > 0 && parsed.shape != "torus") line.fail("--faces is for the torus only");
  const std::vector<std::string> shapes = {"cylinder", "cone",   "torus",    "disk",   "ellipsoid",
                                           "square",   "saddle", "helicoid", "capsule"};
  if (std::find(shapes.begin(), shapes.end(), parsed.shape) == shapes.end())
    line.fail("unknown shape '" + parsed.shape +
              "' (cylinder, cone, torus, disk, ellipsoid, square, saddle, helicoid, capsule)");
  return parsed;
}

Command parse_command(const std::vector<std::string>& arguments) {
  Command parsed;
  if (arguments.empty()) return parsed;
  const std::string& command = arguments.front();
  if (command == "--help" || command == "-h" || command == "help") {
    parsed.kind = Command::Kind::Help;
  } else if (command == "--version") {
    parsed.kind = Command::Kind::Version;
  } else if (command == "field") {
    parsed.kind = Command::Kind::Field;
    parsed.field = parse_field(arguments);
  } else if (command == "layout") {
    parsed.kind = Command::Kind::Layout;
    parsed.layout = parse_layout(arguments, false);
  } else if (command == "run") {
    parsed.kind = Command::Kind::Run;
    parsed.layout = parse_layout(arguments, true);
  } else if (command == "sweep") {
    parsed.kind = Command::Kind::Sweep;
    parsed.sweep = parse_sweep(arguments);
  } else if (command == "compare") {
    parsed.kind = Command::Kind::Compare;
    parsed.layout = parse_layout(arguments, true);
  } else if (command == "generate") {
    parsed.kind = Command::Kind::Generate;
    parsed.generate = parse_generate(arguments);
  } else {
    fabcore::CommandLine(arguments, command_help).fail("unknown command '" + command + "'");
  }
  return parsed;
}

}  // namespace devfab::internal
