// Scene file parsing and validation (see scene.h; the schema is in biofab/README.md).
#include "biofab/scene.h"

#include "biofab/particles.h"

#include "fabcore/error.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <set>
#include <sstream>

namespace biofab {

namespace {

using Json = nlohmann::json;

std::string shorten(const Json& value) {
  std::string text = value.dump();
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  return text;
}

// Walks a parsed scene, turning every problem into one InputError line:
// "<file>: <json path> = <value>: <what is allowed>".
class Reader {
public:
  explicit Reader(std::string source) : source_(std::move(source)) {}

  [[noreturn]] void fail(const std::string& path, const Json& value, const std::string& allowed) const {
    throw fabcore::InputError(source_ + ": " + path + " = " + shorten(value) + ": " + allowed);
  }
  [[noreturn]] void fail(const std::string& path, const std::string& problem) const {
    throw fabcore::InputError(source_ + ": " + path + ": " + problem);
  }

  void require_object(const Json& value, const std::string& path) const {
    if (!value.is_object()) fail(path, value, "must be an object {...}");
  }

  // Unknown keys are refused (a misspelt key would otherwise be silently ignored).
  void check_keys(const Json& object, const std::string& path, const std::vector<std::string>& allowed) const {
    require_object(object, path.empty() ? "scene" : path);
    for (const auto& item : object.items()) {
      if (std::find(allowed.begin(), allowed.end(), item.key()) != allowed.end()) continue;
      std::string list;
      for (const std::string& key : allowed) list += (list.empty() ? "" : ", ") + key;
      fail(join(path, item.key()), "unknown key; allowed keys here: " + list);
    }
  }

  static std::string join(const std::string& path, const std::string& key) {
    return path.empty() ? key : path + "." + key;
  }

  double number(const Json& value, const std::string& path) const {
    if (!value.is_number()) fail(path, value, "must be a number");
    const double x = value.get<double>();
    if (!std::isfinite(x)) fail(path, value, "must be a finite number");
    return x;
  }
  double positive(const Json& value, const std::string& path) const {
    const double x = number(value, path);
    if (!(x > 0.0)) fail(path, value, "must be a number > 0");
    return x;
  }
  double non_negative(const Json& value, const std::string& path) const {
    const double x = number(value, path);
    if (!(x >= 0.0)) fail(path, value, "must be a number >= 0");
    return x;
  }
  double in_closed(const Json& value, const std::string& path, double low, double high) const {
    const double x = number(value, path);
    if (!(x >= low && x <= high))
      fail(path, value, "must be a number in [" + format(low) + ", " + format(high) + "]");
    return x;
  }
  long long integer(const Json& value, const std::string& path, long long minimum) const {
    long long x = 0;
    if (value.is_number_integer()) {
      if (value.is_number_unsigned() && value.get<unsigned long long>() > 1000000000000ull)
        fail(path, value, "must be an integer >= " + std::to_string(minimum) + " (and at most 10^12)");
      x = value.get<long long>();
    } else if (value.is_number_float() && std::floor(value.get<double>()) == value.get<double>() &&
               std::fabs(value.get<double>()) <= 1e12) {
      x = static_cast<long long>(value.get<double>());
    } else {
      fail(path, value, "must be an integer >= " + std::to_string(minimum));
    }
    if (x < minimum) fail(path, value, "must be an integer >= " + std::to_string(minimum));
    return x;
  }
  // integer() for a field held as an int: also at most INT_MAX, beyond which the cast to int
  // would wrap (time.frames = 2^32 read as 0 frames).
  int int_integer(const Json& value, const std::string& path, int minimum) const {
    const long long x = integer(value, path, minimum);
    constexpr long long largest = std::numeric_limits<int>::max();
    if (x > largest)
      fail(path, value, "must be an integer in [" + std::to_string(minimum) + ", " + std::to_string(largest) + "]");
    return static_cast<int>(x);
  }
  bool boolean(const Json& value, const std::string& path) const {
    if (!value.is_boolean()) fail(path, value, "must be true or false");
    return value.get<bool>();
  }
  std::string string(const Json& value, const std::string& path) const {
    if (!value.is_string()) fail(path, value, "must be a string");
    return value.get<std::string>();
  }
  Eigen::Vector3d vector3(const Json& value, const std::string& path) const {
    if (!value.is_array() || value.size() != 3) fail(path, value, "must be an array of three numbers [x, y, z]");
    Eigen::Vector3d v;
    for (int k = 0; k < 3; ++k) v[k] = number(value[static_cast<std::size_t>(k)], path + "[" + std::to_string(k) + "]");
    return v;
  }

  static std::string format(double x) {
    std::ostringstream out;
    out << x;
    return out.str();
  }

private:
  std::string source_;
};

void read_material(const Reader& reader, const Json& object, const std::string& path, Material& material) {
  reader.check_keys(object, path,
                    {"young_modulus", "poisson_ratio", "volume_constant", "elastic_limit", "plastic_limit",
                     "plastic_max", "plastic_creep", "stiffness", "rest_density", "viscosity", "surface_tension",
                     "density"});
  for (const auto& item : object.items()) {
    const std::string& key = item.key();
    const Json& value = item.value();
    const std::string where = Reader::join(path, key);
    if (key == "young_modulus") {
      material.young_modulus = reader.positive(value, where);
    } else if (key == "poisson_ratio") {
      const double nu = reader.number(value, where);
      if (!(nu > -1.0 && nu < 0.5))
        reader.fail(where, value, "must lie in (-1, 0.5) (0.5 is incompressible, which an explicit solid cannot take)");
      material.poisson_ratio = nu;
    } else if (key == "volume_constant") {
      material.volume_constant = reader.non_negative(value, where);
    } else if (key == "elastic_limit") {
      material.elastic_limit = reader.non_negative(value, where);
    } else if (key == "plastic_limit") {
      material.plastic_limit = reader.non_negative(value, where);
    } else if (key == "plastic_max") {
      // The first releases read plastic_limit as the yield and plastic_max as the largest
      // plastic strain; the thesis' PL is the latter (thesis 7.1).
      reader.fail(where, value,
                  "no longer a key: plastic_limit is now the largest plastic strain (thesis PL, gamma2) and "
                  "elastic_limit the yield (gamma1); rename plastic_max to plastic_limit and the old plastic_limit "
                  "to elastic_limit");
    } else if (key == "plastic_creep") {
      material.plastic_creep = reader.in_closed(value, where, 0.0, 1.0);
    } else if (key == "stiffness") {
      material.stiffness = reader.non_negative(value, where);
    } else if (key == "rest_density") {
      material.rest_density = reader.positive(value, where);
    } else if (key == "viscosity") {
      material.viscosity = reader.non_negative(value, where);
    } else if (key == "surface_tension") {
      material.surface_tension = reader.non_negative(value, where);
    } else if (key == "density") {
      material.density = reader.positive(value, where);
    }
  }
}

// An interaction is false (absent), true (documented defaults) or an object overriding
// some of the defaults.
template <typename Term>
void read_interaction(const Reader& reader, const Json& value, const std::string& path, std::optional<Term>& slot,
                      const Term& defaults, const std::vector<std::string>& keys,
                      const std::function<void(const std::string&, const Json&, const std::string&, Term&)>& field) {
  if (value.is_boolean()) {
    if (value.get<bool>()) slot = defaults;
    else slot.reset();
    return;
  }
  if (!value.is_object()) reader.fail(path, value, "must be true (defaults), false (off) or an object of parameters");
  reader.check_keys(value, path, keys);
  Term term = defaults;
  for (const auto& item : value.items()) field(item.key(), item.value(), Reader::join(path, item.key()), term);
  slot = term;
}

std::string read_text(const std::string& path) {
  std::ifstream file(path, std::ios::binary);
  if (!file) throw fabcore::InputError(path + ": cannot open the scene file (does it exist and is it readable?)");
  std::ostringstream contents;
  contents << file.rdbuf();
  if (file.bad()) throw fabcore::InputError(path + ": cannot read the scene file");
  return contents.str();
}

// Tracks the JSON path during parsing to refuse duplicate keys, which the parser would
// otherwise resolve silently by keeping the last one, and nesting deeper than any scene
// needs, which the recursive parts of the JSON library (dump(), used by the messages) would
// follow until the stack runs out.
class DuplicateKeyCheck {
public:
  explicit DuplicateKeyCheck(std::string source) : source_(std::move(source)) {}

  // A scene nests 4 levels (spheroids[i].material.key).
  static constexpr std::size_t max_depth = 64;

  bool operator()(int /*depth*/, Json::parse_event_t event, Json& parsed) {
    switch (event) {
      case Json::parse_event_t::object_start:
      case Json::parse_event_t::array_start:
        count_element();
        if (frames_.size() == max_depth)
          throw fabcore::InputError(source_ + ": the JSON nests arrays and objects deeper than " +
                                    std::to_string(max_depth) + " levels (a scene has 4)");
        frames_.push_back({event == Json::parse_event_t::array_start, -1, "", {}});
        break;
      case Json::parse_event_t::object_end:
      case Json::parse_event_t::array_end:
        if (!frames_.empty()) frames_.pop_back();
        break;
      case Json::parse_event_t::key: {
        Frame& frame = frames_.back();
        frame.key = parsed.get<std::string>();
        if (!frame.seen.insert(frame.key).second)
          throw fabcore::InputError(source_ + ": " + path() + ": duplicate key; give each key once");
        break;
      }
      case Json::parse_event_t::value:
        count_element();
        break;
    }
    return true;
  }

  // The JSON path of the value being read: after its key in an object, the next element in
  // an array ("scene" at the top).
  std::string path() const {
    std::string text;
    for (std::size_t k = 0; k < frames_.size(); ++k) {
      const Frame& frame = frames_[k];
      const bool innermost = k + 1 == frames_.size();
      if (frame.array) text += "[" + std::to_string(frame.index + (innermost ? 1 : 0)) + "]";
      else text += (text.empty() ? "" : ".") + frame.key;
    }
    return text.empty() ? "scene" : text;
  }

private:
  struct Frame {
    bool array;
    long index;
    std::string key;
    std::set<std::string> seen;  // a set: an object of many keys is checked in n log n
  };
  void count_element() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
  }
  std::string source_;
  std::vector<Frame> frames_;
};

Json parse_json(const std::string& text, const std::string& source) {
  DuplicateKeyCheck check(source);
  try {
    return Json::parse(text, std::ref(check));
  } catch (const Json::parse_error& error) {
    // Line and column of the byte where parsing stopped.
    const std::size_t end = std::min<std::size_t>(error.byte == 0 ? 0 : error.byte - 1, text.size());
    std::size_t line = 1, column = 1;
    for (std::size_t i = 0; i < end; ++i) {
      if (text[i] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    std::string message = error.what();
    const std::size_t colon = message.find(": ", message.find("parse error"));
    if (colon != std::string::npos) message = message.substr(colon + 2);
    throw fabcore::InputError(source + ":" + std::to_string(line) + ":" + std::to_string(column) +
                              ": JSON syntax error: " + message);
  } catch (const Json::out_of_range& error) {
    // A number beyond the range of a double, such as 1e400: the parser stops at it, with no
    // position, so the message names the value's path.
    std::string message = error.what();
    const std::size_t bracket = message.find("] ");
    if (bracket != std::string::npos) message = message.substr(bracket + 2);
    throw fabcore::InputError(source + ": " + check.path() + ": " + message + ": must be a finite number");
  }
}

// One reader per block of the scene file, in the order parse_scene() applies them.

// "description", "model", "seed", "units".
void read_header(const Reader& reader, const Json& root, Scene& scene) {
  if (root.contains("description")) scene.description = reader.string(root["description"], "description");
  if (root.contains("model")) {
    const Json& value = root["model"];
    const std::string model = value.is_string() ? value.get<std::string>() : std::string();
    if (model == "solid") scene.engine.model = Model::Solid;
    else if (model == "fluid") scene.engine.model = Model::Fluid;
    else reader.fail("model", value, "must be \"solid\" or \"fluid\"");
  }
  if (root.contains("seed")) scene.seed = static_cast<std::uint64_t>(reader.integer(root["seed"], "seed", 0));
  if (root.contains("units")) {
    reader.check_keys(root["units"], "units", {"length"});
    if (root["units"].contains("length")) {
      const Json& value = root["units"]["length"];
      const std::vector<std::string> units = {"simulation", "nm", "um", "mm", "m"};
      const std::string unit = value.is_string() ? value.get<std::string>() : std::string();
      if (std::find(units.begin(), units.end(), unit) == units.end())
        reader.fail("units.length", value, "must be one of \"simulation\", \"nm\", \"um\", \"mm\", \"m\"");
      scene.length_unit = unit;
    }
  }
}

// "sampling" and "neighbours": how the spheroids become particles.
void read_sampling(const Reader& reader, const Json& root, Scene& scene) {
  if (root.contains("sampling")) {
    reader.check_keys(root["sampling"], "sampling", {"jitter"});
    if (root["sampling"].contains("jitter"))
      scene.jitter = reader.in_closed(root["sampling"]["jitter"], "sampling.jitter", 0.0, 0.5);
  }
  if (root.contains("neighbours"))
    scene.engine.neighbours = reader.int_integer(root["neighbours"], "neighbours", 4);
}

// "gravity" and "engine": the numerical choices, whose defaults are the thesis' scheme.
void read_engine(const Reader& reader, const Json& root, Scene& scene) {
  if (root.contains("gravity")) scene.engine.gravity = reader.vector3(root["gravity"], "gravity");
  if (root.contains("engine")) {
    const Json& object = root["engine"];
    reader.check_keys(object, "engine",
                      {"integrator", "newton_iterations", "hourglass_control", "rest_volumes", "gradient_correction",
                       "mls_order"});
    auto choice = [&](const char* key, const std::vector<std::string>& names) -> std::size_t {
      const Json& value = object[key];
      const std::string name = value.is_string() ? value.get<std::string>() : std::string();
      for (std::size_t k = 0; k < names.size(); ++k)
        if (name == names[k]) return k;
      std::string list;
      for (std::size_t k = 0; k < names.size(); ++k) list += (k ? ", \"" : "\"") + names[k] + "\"";
      reader.fail(std::string("engine.") + key, value, "must be one of " + list);
    };
    if (object.contains("integrator"))
      scene.engine.integrator = choice("integrator", {"explicit", "implicit"}) == 0 ? Integrator::Explicit : Integrator::Implicit;
    if (object.contains("newton_iterations"))
      scene.engine.newton_iterations =
          reader.int_integer(object["newton_iterations"], "engine.newton_iterations", 1);
    if (object.contains("hourglass_control"))
      scene.engine.hourglass_control = reader.non_negative(object["hourglass_control"], "engine.hourglass_control");
    if (object.contains("rest_volumes")) {
      const std::size_t k = choice("rest_volumes", {"kernel", "normalised", "sampled"});
      scene.engine.rest_volumes = k == 0 ? RestVolumes::Kernel : k == 1 ? RestVolumes::Normalised : RestVolumes::Sampled;
    }
    if (object.contains("mls_order")) {
      const long long order = reader.integer(object["mls_order"], "engine.mls_order", 1);
      if (order > 2) reader.fail("engine.mls_order", object["mls_order"], "must be 1 (linear, the thesis') or 2 (quadratic)");
      scene.engine.mls_order = static_cast<int>(order);
    }
    if (object.contains("gradient_correction"))
      scene.engine.gradient_correction = reader.boolean(object["gradient_correction"], "engine.gradient_correction");
  }
}

// "spheroids", each with the scene "material" and its own overrides; at least "neighbours"
// particles each.
void read_spheroids(const Reader& reader, const Json& root, Scene& scene) {
  if (!root.contains("spheroids")) reader.fail("spheroids", "missing; give an array of spheroids [{\"center\": [x, y, z], \"radius\": r, \"particles\": n}, ...]");
  const Json& spheroids = root["spheroids"];
  if (!spheroids.is_array() || spheroids.empty())
    reader.fail("spheroids", spheroids, "must be a non-empty array of spheroid objects");
  for (std::size_t i = 0; i < spheroids.size(); ++i) {
    const std::string path = "spheroids[" + std::to_string(i) + "]";
    const Json& object = spheroids[i];
    reader.check_keys(object, path, {"center", "radius", "particles", "spacing", "material", "velocity"});
    SpheroidSpec spec;
    spec.material = scene.material;
    if (!object.contains("center")) reader.fail(path + ".center", "missing; give the centre as [x, y, z]");
    spec.center = reader.vector3(object["center"], path + ".center");
    if (!object.contains("radius")) reader.fail(path + ".radius", "missing; give the radius, a number > 0");
    spec.radius = reader.positive(object["radius"], path + ".radius");
    if (object.contains("particles") && object.contains("spacing"))
      reader.fail(path, "give either \"particles\" or \"spacing\", not both");
    if (object.contains("particles")) {
      spec.particles = static_cast<std::size_t>(reader.integer(object["particles"], path + ".particles", 1));
    } else if (object.contains("spacing")) {
      const double spacing = reader.positive(object["spacing"], path + ".spacing");
      const double count = std::round(4.0 / 3.0 * pi * std::pow(spec.radius, 3) / std::pow(spacing, 3));
      if (count > 1e8) reader.fail(path + ".spacing", object["spacing"], "gives more than 10^8 particles; use a larger spacing");
      spec.particles = static_cast<std::size_t>(std::max(1.0, count));
    }
    if (object.contains("material")) read_material(reader, object["material"], path + ".material", spec.material);
    if (object.contains("velocity")) spec.velocity = reader.vector3(object["velocity"], path + ".velocity");
    scene.spheroids.push_back(spec);
  }
  for (std::size_t i = 0; i < scene.spheroids.size(); ++i) {
    if (scene.spheroids[i].particles < static_cast<std::size_t>(scene.engine.neighbours)) {
      const std::string path = "spheroids[" + std::to_string(i) + "].particles";
      reader.fail(path, Json(scene.spheroids[i].particles),
                  "must be at least \"neighbours\" = " + std::to_string(scene.engine.neighbours) +
                      " (the nearest neighbours that fix each support radius); add particles or lower \"neighbours\"");
    }
  }
}

// "interactions", whose defaults scale with the smallest particle spacing.
void read_interactions(const Reader& reader, const Json& root, Scene& scene) {
  const double radius = mean_radius(scene);
  Interactions& terms = scene.engine.interactions;
  // A solid scene of several spheroids has contact unless it says otherwise.
  if (scene.engine.model == Model::Solid && scene.spheroids.size() > 1) terms.contact = default_contact();
  if (!root.contains("interactions")) return;
  const Json& object = root["interactions"];
  reader.check_keys(object, "interactions", {"contact", "lennard_jones", "attraction", "adhesion", "elastic_collisions"});
  if (object.contains("contact"))
    read_interaction<Contact>(reader, object["contact"], "interactions.contact", terms.contact, default_contact(),
                              {"modulus_scale"},
                              [&](const std::string&, const Json& value, const std::string& where, Contact& term) {
                                term.modulus_scale = reader.positive(value, where);
                              });
  if (object.contains("lennard_jones"))
    read_interaction<LennardJones>(
        reader, object["lennard_jones"], "interactions.lennard_jones", terms.lennard_jones, default_lennard_jones(radius),
        {"epsilon", "sigma", "cutoff"},
        [&](const std::string& key, const Json& value, const std::string& where, LennardJones& term) {
          if (key == "epsilon") term.epsilon = reader.non_negative(value, where);
          else if (key == "sigma") term.sigma = reader.positive(value, where);
          else term.cutoff = reader.positive(value, where);
        });
  if (object.contains("attraction"))
    read_interaction<Attraction>(
        reader, object["attraction"], "interactions.attraction", terms.attraction, default_attraction(radius),
        {"strength", "range"}, [&](const std::string& key, const Json& value, const std::string& where, Attraction& term) {
          if (key == "strength") term.strength = reader.non_negative(value, where);
          else term.range = reader.non_negative(value, where);
        });
  if (object.contains("adhesion"))
    read_interaction<Adhesion>(
        reader, object["adhesion"], "interactions.adhesion", terms.adhesion, default_adhesion(),
        {"modulus", "break_strain", "yield_strain"},
        [&](const std::string& key, const Json& value, const std::string& where, Adhesion& term) {
          if (key == "modulus") term.modulus = reader.non_negative(value, where);
          else if (key == "break_strain") term.break_strain = reader.positive(value, where);
          else term.yield_strain = reader.non_negative(value, where);
        });
  if (object.contains("elastic_collisions"))
    read_interaction<ElasticCollisions>(
        reader, object["elastic_collisions"], "interactions.elastic_collisions", terms.elastic_collisions,
        default_elastic_collisions(), {"restitution"},
        [&](const std::string&, const Json& value, const std::string& where, ElasticCollisions& term) {
          term.restitution = reader.in_closed(value, where, 0.0, 1.0);
        });
}

// "medium".
void read_medium(const Reader& reader, const Json& root, Scene& scene) {
  if (root.contains("medium")) {
    const Json& object = root["medium"];
    reader.check_keys(object, "medium", {"damping", "resistance"});
    if (object.contains("damping")) {
      const double damping = reader.number(object["damping"], "medium.damping");
      if (!(damping >= 0.0 && damping < 1.0)) reader.fail("medium.damping", object["damping"], "must lie in [0, 1)");
      scene.engine.medium.damping = damping;
    }
    if (object.contains("resistance"))
      scene.engine.medium.resistance = reader.non_negative(object["resistance"], "medium.resistance");
  }
}

// "time".
void read_time(const Reader& reader, const Json& root, Scene& scene) {
  if (root.contains("time")) {
    const Json& object = root["time"];
    reader.check_keys(object, "time", {"dt", "frames", "steps_per_frame", "frame_time"});
    if (object.contains("dt")) {
      const Json& value = object["dt"];
      if (value.is_string() && value.get<std::string>() == "auto") {
        scene.time.automatic = true;
      } else if (value.is_number()) {
        const double dt = reader.number(value, "time.dt");
        if (!(dt > 0.0)) reader.fail("time.dt", value, "must be a number > 0 or \"auto\"");
        scene.time.dt = dt;
      } else {
        reader.fail("time.dt", value, "must be a number > 0 or \"auto\"");
      }
    }
    if (object.contains("frames")) scene.time.frames = reader.int_integer(object["frames"], "time.frames", 1);
    if (object.contains("steps_per_frame"))
      scene.time.steps_per_frame = reader.int_integer(object["steps_per_frame"], "time.steps_per_frame", 1);
    if (object.contains("frame_time")) {
      const Json& value = object["frame_time"];
      if (!scene.time.automatic)
        reader.fail("time.frame_time", value,
                    "needs \"dt\": \"auto\" (with a fixed dt a frame spans dt x steps_per_frame); remove it or set "
                    "\"dt\": \"auto\"");
      const double frame_time = reader.number(value, "time.frame_time");
      if (!(frame_time > 0.0)) reader.fail("time.frame_time", value, "must be a number > 0 (simulated time per frame)");
      scene.time.frame_time = frame_time;
    }
    if (static_cast<long long>(scene.time.frames) * scene.time.steps_per_frame > 100000000ll)
      reader.fail("time", "frames * steps_per_frame exceeds 10^8 steps");
  }
}

// "output".
void read_output(const Reader& reader, const Json& root, Scene& scene) {
  if (root.contains("output")) {
    const Json& object = root["output"];
    reader.check_keys(object, "output", {"particles", "metrics", "accuracy", "surface", "view"});
    if (object.contains("particles")) scene.output.particles = reader.boolean(object["particles"], "output.particles");
    if (object.contains("metrics")) scene.output.metrics = reader.boolean(object["metrics"], "output.metrics");
    if (object.contains("accuracy")) scene.output.accuracy = reader.boolean(object["accuracy"], "output.accuracy");
    if (object.contains("view")) {
      scene.output.view = reader.vector3(object["view"], "output.view");
      if (scene.output.view.norm() == 0.0) reader.fail("output.view", object["view"], "must be a non-zero direction");
    }
    if (object.contains("surface")) {
      const Json& value = object["surface"];
      SurfaceSettings& surface = scene.output.surface;
      if (value.is_boolean()) {
        surface.enabled = value.get<bool>();
      } else if (value.is_object()) {
        reader.check_keys(value, "output.surface",
                          {"mode", "voxel_size", "voxels_per_diameter", "half_width", "adaptivity", "every"});
        surface.enabled = true;
        if (value.contains("mode")) {
          const Json& mode = value["mode"];
          if (mode == surface_mode_name(SurfaceMode::Advect)) surface.mode = SurfaceMode::Advect;
          else if (mode == surface_mode_name(SurfaceMode::Particles)) surface.mode = SurfaceMode::Particles;
          else reader.fail("output.surface.mode", mode, "must be \"advect\" (the thesis) or \"particles\"");
        }
        if (value.contains("voxel_size") && value.contains("voxels_per_diameter"))
          reader.fail("output.surface.voxels_per_diameter", value["voxels_per_diameter"],
                      "cannot be given with voxel_size: give one of the two");
        if (value.contains("voxel_size")) surface.voxel_size = reader.positive(value["voxel_size"], "output.surface.voxel_size");
        if (value.contains("voxels_per_diameter")) {
          surface.voxels_per_diameter =
              reader.in_closed(value["voxels_per_diameter"], "output.surface.voxels_per_diameter", 4.0, 1000.0);
        }
        if (value.contains("half_width")) {
          surface.half_width = reader.in_closed(value["half_width"], "output.surface.half_width", 2.0, 100.0);
        }
        if (value.contains("adaptivity"))
          surface.adaptivity = reader.in_closed(value["adaptivity"], "output.surface.adaptivity", 0.0, 1.0);
        if (value.contains("every")) {
          const long long every = reader.integer(value["every"], "output.surface.every", 1);
          if (every > 1000000) reader.fail("output.surface.every", value["every"], "must be an integer in [1, 10^6] (frames)");
          surface.every = static_cast<int>(every);
        }
      } else {
        reader.fail("output.surface", value,
                    "must be true, false or an object {\"mode\", \"voxel_size\" or \"voxels_per_diameter\", "
                    "\"half_width\", \"adaptivity\", \"every\"}");
      }
    }
  }
}

// The engine's own checks: the one place of the rules that relate several fields (a
// Lennard-Jones cutoff beyond the cap of its core, say); they name the field.
void validate_with_engine(const Scene& scene) {
  try {
    for (std::size_t i = 0; i < scene.spheroids.size(); ++i)
      validate(scene.spheroids[i].material, "spheroids[" + std::to_string(i) + "].material");
    validate(scene.engine.interactions);
    validate(scene.engine.medium);
  } catch (const fabcore::InputError& error) {
    throw fabcore::InputError(scene.source + ": " + error.what());
  }
}

}  // namespace


const char* model_name(Model model) { return model == Model::Fluid ? "fluid" : "solid"; }
const char* surface_mode_name(SurfaceMode mode) { return mode == SurfaceMode::Particles ? "particles" : "advect"; }

double particle_spacing(const Scene& scene) {
  double spacing = std::numeric_limits<double>::infinity();
  for (const SpheroidSpec& s : scene.spheroids) spacing = std::min(spacing, particle_spacing(s.radius, s.particles));
  return spacing;
}

double mean_radius(const Scene& scene) {
  double sum = 0.0;
  for (const SpheroidSpec& s : scene.spheroids) sum += s.radius;
  return scene.spheroids.empty() ? 0.0 : sum / static_cast<double>(scene.spheroids.size());
}

std::size_t total_particles(const Scene& scene) {
  std::size_t total = 0;
  for (const SpheroidSpec& s : scene.spheroids) total += s.particles;
  return total;
}

Scene parse_scene(const std::string& text, const std::string& source) {
  const Json root = parse_json(text, source);
  const Reader reader(source);
  reader.check_keys(root, "",
                    {"description", "model", "spheroids", "material", "interactions", "medium", "time", "output",
                     "units", "seed", "sampling", "neighbours", "gravity", "engine"});
  Scene scene;
  scene.source = source;
  scene.text = text;
  read_header(reader, root, scene);
  read_sampling(reader, root, scene);
  read_engine(reader, root, scene);
  if (root.contains("material")) read_material(reader, root["material"], "material", scene.material);
  read_spheroids(reader, root, scene);
  read_interactions(reader, root, scene);
  read_medium(reader, root, scene);
  read_time(reader, root, scene);
  read_output(reader, root, scene);
  validate_with_engine(scene);
  return scene;
}

Scene load_scene(const std::string& path) { return parse_scene(read_text(path), path); }

ParticleSystem build_particles(const Scene& scene) {
  ParticleSystem particles;
  SphereSampling sampling;
  sampling.jitter = scene.jitter;
  for (std::size_t i = 0; i < scene.spheroids.size(); ++i) {
    const SpheroidSpec& spec = scene.spheroids[i];
    const auto points = sample_sphere(spec.center, spec.radius, spec.particles, spheroid_seed(scene.seed, i), sampling);
    const std::size_t first = particles.size();
    particles.add_spheroid(points, spec.material, 4.0 / 3.0 * pi * std::pow(spec.radius, 3));
    for (std::size_t p = first; p < particles.size(); ++p) particles.velocities[p] = spec.velocity;
  }
  particles.validate_and_complete();
  return particles;
}

}  // namespace biofab
