// Scene files: defaults, overrides, interactions, and every validation error naming its
// JSON path.
#include "biofab_test_support.h"
#include "fabcore/constants.h"
#include "biofab/scene.h"

#include "biofab/particles.h"

#include "fabcore/error.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <string>

namespace {

using fabcore::pi;

const std::string minimal = R"({"spheroids": [{"center": [0, 0, 0], "radius": 1, "particles": 50},
                                               {"center": [2.1, 0, 0], "radius": 1, "particles": 50}]})";

// The message of the InputError the scene raises ("" if it parses).
std::string error_of(const std::string& text) {
  try {
    biofab::parse_scene(text, "scene.json");
  } catch (const fabcore::InputError& error) {
    return error.what();
  }
  return "";
}

// `minimal` with one more top-level member.
std::string with(const std::string& member) {
  return R"({"spheroids": [{"center": [0, 0, 0], "radius": 1, "particles": 50},
                          {"center": [2.1, 0, 0], "radius": 1, "particles": 50}], )" + member + "}";
}

// Two spheroids, the second given by `second`.
std::string with_second(const std::string& second) {
  return R"({"spheroids": [{"center": [0, 0, 0], "radius": 1, "particles": 50}, )" + second + "]}";
}

void expect_error(const std::string& text, const std::string& path, const std::string& also = "") {
  const std::string message = error_of(text);
  ASSERT_FALSE(message.empty()) << "accepted: " << text;
  EXPECT_TRUE(message.rfind("scene.json: " + path + " ", 0) == 0 || message.rfind("scene.json: " + path + ":", 0) == 0)
      << message;
  EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  if (!also.empty()) {
    EXPECT_NE(message.find(also), std::string::npos) << message;
  }
}

// The thesis' time stepping and damping; the numerical choices that make the simulated
// material the one asked for (30 neighbours, the quadratic fit, hourglass control 16, sampled
// rest volumes) where the thesis' own (15, linear, none, kernel volumes) leave it 40 % soft.
TEST(AppScene, DefaultsMatchTheThesis) {
  const biofab::Scene scene = biofab::parse_scene(minimal, "scene.json");
  ASSERT_EQ(scene.spheroids.size(), 2u);
  EXPECT_EQ(scene.engine.model, biofab::Model::Solid);
  EXPECT_EQ(scene.time.dt, 0.01);
  EXPECT_FALSE(scene.time.automatic);
  EXPECT_EQ(scene.time.frames, 500);
  EXPECT_EQ(scene.time.steps_per_frame, 1);
  EXPECT_EQ(scene.engine.medium.damping, 0.01);
  EXPECT_EQ(scene.engine.neighbours, 30);
  EXPECT_EQ(scene.seed, 1u);
  EXPECT_EQ(scene.length_unit, "simulation");
  EXPECT_TRUE(scene.output.particles);
  EXPECT_TRUE(scene.output.metrics);
  EXPECT_FALSE(scene.output.surface.enabled);
  EXPECT_FALSE(scene.engine.interactions.lennard_jones.has_value());
  EXPECT_FALSE(scene.engine.interactions.attraction.has_value());
  const biofab::Material defaults;
  EXPECT_EQ(scene.spheroids[1].material.young_modulus, defaults.young_modulus);
  EXPECT_EQ(scene.spheroids[1].material.poisson_ratio, defaults.poisson_ratio);
  EXPECT_EQ(scene.spheroids[0].center, Eigen::Vector3d::Zero());
  EXPECT_EQ(scene.spheroids[1].center, Eigen::Vector3d(2.1, 0, 0));
  EXPECT_EQ(biofab::total_particles(scene), 100u);
}

TEST(AppScene, MaterialOverridesAndInteractions) {
  const std::string text = R"({
    "description": "test", "model": "fluid", "seed": 9, "units": {"length": "um"},
    "material": {"young_modulus": 2, "poisson_ratio": 0.4, "stiffness": 0.5, "surface_tension": 0.25},
    "spheroids": [{"center": [0, 0, 0], "radius": 1, "particles": 64},
                  {"center": [2, 0, 0], "radius": 2, "particles": 100, "material": {"poisson_ratio": 0.3},
                   "velocity": [-1, 0, 0]}],
    "interactions": {"lennard_jones": true, "attraction": {"strength": 0.7}, "adhesion": false,
                     "elastic_collisions": {"restitution": 0.5}},
    "medium": {"damping": 0.02, "resistance": 0.1},
    "time": {"dt": "auto", "frames": 20, "steps_per_frame": 3},
    "output": {"particles": false, "metrics": true, "surface": {"voxel_size": 0.1}}
  })";
  const biofab::Scene scene = biofab::parse_scene(text, "scene.json");
  EXPECT_EQ(scene.description, "test");
  EXPECT_EQ(scene.engine.model, biofab::Model::Fluid);
  EXPECT_EQ(scene.seed, 9u);
  EXPECT_EQ(scene.length_unit, "um");
  EXPECT_EQ(scene.spheroids[0].material.young_modulus, 2.0);
  EXPECT_EQ(scene.spheroids[0].material.poisson_ratio, 0.4);
  EXPECT_EQ(scene.spheroids[1].material.young_modulus, 2.0);  // inherited
  EXPECT_EQ(scene.spheroids[1].material.poisson_ratio, 0.3);  // overridden
  EXPECT_EQ(scene.spheroids[1].material.stiffness, 0.5);
  EXPECT_EQ(scene.spheroids[1].material.surface_tension, 0.25);
  EXPECT_EQ(biofab::Material().surface_tension, 0.0);  // off unless a scene asks for it
  EXPECT_EQ(scene.spheroids[1].velocity, Eigen::Vector3d(-1, 0, 0));
  // Defaults of `true` are fractions of the mean spheroid radius (1 and 2 here): sigma 0.2 R,
  // the attraction's range 0.7 R. This scene is fluid: no contact, its pressure acts between
  // the spheroids.
  EXPECT_DOUBLE_EQ(biofab::mean_radius(scene), 1.5);
  ASSERT_TRUE(scene.engine.interactions.lennard_jones.has_value());
  EXPECT_DOUBLE_EQ(scene.engine.interactions.lennard_jones->sigma, 0.3);
  EXPECT_DOUBLE_EQ(scene.engine.interactions.lennard_jones->cutoff, 0.75);
  ASSERT_TRUE(scene.engine.interactions.attraction.has_value());
  EXPECT_EQ(scene.engine.interactions.attraction->strength, 0.7);
  EXPECT_DOUBLE_EQ(scene.engine.interactions.attraction->range, 1.05);
  EXPECT_FALSE(scene.engine.interactions.contact.has_value());
  // A solid scene of several spheroids has contact unless it says "contact": false.
  const biofab::Scene solid = biofab::parse_scene(minimal, "scene.json");
  ASSERT_TRUE(solid.engine.interactions.contact.has_value());
  EXPECT_EQ(solid.engine.interactions.contact->modulus_scale, 1.0);
  EXPECT_FALSE(biofab::parse_scene(with(R"("interactions": {"contact": false})"), "scene.json")
                   .engine.interactions.contact.has_value());
  EXPECT_FALSE(scene.engine.interactions.adhesion.has_value());
  ASSERT_TRUE(scene.engine.interactions.elastic_collisions.has_value());
  EXPECT_EQ(scene.engine.interactions.elastic_collisions->restitution, 0.5);
  EXPECT_EQ(scene.engine.medium.damping, 0.02);
  EXPECT_EQ(scene.engine.medium.resistance, 0.1);
  EXPECT_TRUE(scene.time.automatic);
  EXPECT_EQ(scene.time.frames, 20);
  EXPECT_EQ(scene.time.steps_per_frame, 3);
  EXPECT_DOUBLE_EQ(scene.time.automatic_frame_time(), 0.03);  // steps_per_frame x the thesis' 0.01
  EXPECT_FALSE(scene.output.particles);
  EXPECT_TRUE(scene.output.surface.enabled);
  EXPECT_EQ(scene.output.surface.voxel_size, 0.1);
}

TEST(AppScene, SpacingGivesTheParticleCount) {
  const biofab::Scene scene = biofab::parse_scene(
      R"({"spheroids": [{"center": [0, 0, 0], "radius": 1, "spacing": 0.2}]})", "scene.json");
  EXPECT_EQ(scene.spheroids[0].particles, static_cast<std::size_t>(std::round(4.0 / 3.0 * pi / 0.008)));
}

TEST(AppScene, RejectsPoissonRatioOutsideItsRange) {
  expect_error(with_second(R"({"center": [2, 0, 0], "radius": 1, "particles": 50, "material": {"poisson_ratio": 0.5}})"),
               "spheroids[1].material.poisson_ratio", "(-1, 0.5)");
  expect_error(with(R"("material": {"poisson_ratio": -1})"), "material.poisson_ratio", "(-1, 0.5)");
  expect_error(with(R"("material": {"poisson_ratio": 0.7})"), "material.poisson_ratio", "0.7");
}

TEST(AppScene, RejectsNonPositiveYoungModulus) {
  expect_error(with(R"("material": {"young_modulus": 0})"), "material.young_modulus", "> 0");
  expect_error(with_second(R"({"center": [2, 0, 0], "radius": 1, "particles": 50, "material": {"young_modulus": -3}})"),
               "spheroids[1].material.young_modulus", "-3");
}

TEST(AppScene, RejectsNonPositiveRadius) {
  expect_error(with_second(R"({"center": [2, 0, 0], "radius": -1, "particles": 50})"), "spheroids[1].radius", "> 0");
  expect_error(with_second(R"({"center": [2, 0, 0], "radius": 0, "particles": 50})"), "spheroids[1].radius", "= 0");
  expect_error(with_second(R"({"center": [2, 0, 0], "particles": 50})"), "spheroids[1].radius", "missing");
}

TEST(AppScene, RejectsTooFewParticles) {
  expect_error(with_second(R"({"center": [2, 0, 0], "radius": 1, "particles": 0})"), "spheroids[1].particles", ">= 1");
  expect_error(with_second(R"({"center": [2, 0, 0], "radius": 1, "particles": -5})"), "spheroids[1].particles", ">= 1");
  expect_error(with_second(R"({"center": [2, 0, 0], "radius": 1, "particles": 2.5})"), "spheroids[1].particles",
               "integer");
  // Fewer particles than the neighbours that fix each support radius.
  expect_error(with_second(R"({"center": [2, 0, 0], "radius": 1, "particles": 10})"), "spheroids[1].particles",
               "neighbours");
}

TEST(AppScene, RejectsBadTimeStep) {
  expect_error(with(R"("time": {"dt": 0})"), "time.dt", "\"auto\"");
  expect_error(with(R"("time": {"dt": -0.01})"), "time.dt", "> 0");
  expect_error(with(R"("time": {"dt": "fast"})"), "time.dt", "\"auto\"");
  expect_error(with(R"("time": {"frames": 0})"), "time.frames", ">= 1");
  expect_error(with(R"("time": {"steps_per_frame": "2"})"), "time.steps_per_frame", "integer");
  expect_error(with(R"("time": {"dt": 0.01, "frame_time": 0.05})"), "time.frame_time", "\"auto\"");
  expect_error(with(R"("time": {"dt": "auto", "frame_time": 0})"), "time.frame_time", "> 0");
}

TEST(AppScene, EngineChoices) {
  const biofab::Scene defaults = biofab::parse_scene(with(R"("seed": 1)"), "scene.json");
  EXPECT_EQ(defaults.engine.integrator, biofab::Integrator::Explicit);  // the thesis' scheme
  EXPECT_EQ(defaults.engine.rest_volumes, biofab::RestVolumes::Sampled);
  EXPECT_EQ(defaults.engine.hourglass_control, 16.0);
  EXPECT_EQ(defaults.engine.mls_order, 2);
  EXPECT_FALSE(defaults.engine.gradient_correction);
  const biofab::Scene scene = biofab::parse_scene(
      with(R"("engine": {"integrator": "implicit", "newton_iterations": 3, "hourglass_control": 0.1,
                         "rest_volumes": "kernel", "gradient_correction": true, "mls_order": 1})"),
      "scene.json");
  EXPECT_EQ(scene.engine.integrator, biofab::Integrator::Implicit);
  EXPECT_EQ(scene.engine.newton_iterations, 3);
  EXPECT_EQ(scene.engine.hourglass_control, 0.1);
  EXPECT_EQ(scene.engine.rest_volumes, biofab::RestVolumes::Kernel);
  EXPECT_EQ(scene.engine.mls_order, 1);
  EXPECT_TRUE(scene.engine.gradient_correction);
  expect_error(with(R"("engine": {"mls_order": 3})"), "engine.mls_order", "quadratic");
  expect_error(with(R"("engine": {"gradient_correction": 1})"), "engine.gradient_correction", "true or false");
  expect_error(with(R"("engine": {"integrator": "rk4"})"), "engine.integrator", "\"implicit\"");
  expect_error(with(R"("engine": {"newton_iterations": 0})"), "engine.newton_iterations", ">= 1");
  expect_error(with(R"("engine": {"hourglass_control": -1})"), "engine.hourglass_control", ">= 0");
  expect_error(with(R"("engine": {"rest_volumes": "voronoi"})"), "engine.rest_volumes", "\"sampled\"");
  expect_error(with(R"("engine": {"solver": "cg"})"), "engine.solver", "unknown key");
}

TEST(AppScene, RejectsUnknownModel) {
  expect_error(with(R"("model": "elastic")"), "model", "\"solid\" or \"fluid\"");
  expect_error(with(R"("model": 1)"), "model", "\"solid\" or \"fluid\"");
}

TEST(AppScene, RejectsUnknownKeys) {
  expect_error(with(R"("modle": "solid")"), "modle", "unknown key");
  expect_error(with_second(R"({"center": [2, 0, 0], "radus": 1, "particles": 50})"), "spheroids[1].radus",
               "allowed keys");
  expect_error(with(R"("material": {"youngs_modulus": 1})"), "material.youngs_modulus", "young_modulus");
  expect_error(with(R"("interactions": {"gravity": true})"), "interactions.gravity", "lennard_jones");
  expect_error(with(R"("interactions": {"lennard_jones": {"epsilon": 1, "sigm": 1}})"),
               "interactions.lennard_jones.sigm", "unknown key");
  expect_error(with(R"("output": {"surface": {"voxels": 1}})"), "output.surface.voxels", "voxel_size");
  expect_error(with(R"("output": {"surface": {"mode": "marching"}})"), "output.surface.mode", "\"particles\"");
  expect_error(with(R"("output": {"surface": {"voxel_size": 0.1, "voxels_per_diameter": 40}})"),
               "output.surface.voxels_per_diameter", "one of the two");
  expect_error(with(R"("output": {"surface": {"every": 0}})"), "output.surface.every", ">= 1");
  expect_error(with(R"("output": {"surface": {"half_width": 1}})"), "output.surface.half_width", "[2, 100]");
  expect_error(with(R"("time": {"dt": 0.01, "end": 5})"), "time.end", "unknown key");
}

TEST(AppScene, RejectsDuplicateKeys) {
  expect_error(with_second(R"({"center": [2, 0, 0], "radius": 1, "radius": 2, "particles": 50})"),
               "spheroids[1].radius", "duplicate");
  expect_error(with(R"("time": {"dt": 0.01}, "time": {"dt": 0.02})"), "time", "duplicate");
}

TEST(AppScene, RejectsWrongTypes) {
  expect_error(with_second(R"({"center": [2, 0], "radius": 1, "particles": 50})"), "spheroids[1].center", "three numbers");
  expect_error(with_second(R"({"center": [2, "0", 0], "radius": 1, "particles": 50})"), "spheroids[1].center[1]",
               "number");
  expect_error(with_second(R"({"center": [2, 0, 0], "radius": "1", "particles": 50})"), "spheroids[1].radius", "number");
  expect_error(with(R"("interactions": {"attraction": 1})"), "interactions.attraction", "true");
  expect_error(with(R"("output": {"particles": "yes"})"), "output.particles", "true or false");
  expect_error(with(R"("medium": [0.01])"), "medium", "object");
  expect_error(with(R"("units": {"length": "inch"})"), "units.length", "um");
  expect_error(with(R"("seed": -1)"), "seed", ">= 0");
  expect_error(R"({"spheroids": []})", "spheroids", "non-empty");
  expect_error(R"({"model": "solid"})", "spheroids", "missing");
  expect_error(R"([1, 2])", "scene", "object");
}

TEST(AppScene, RejectsOtherMeaninglessValues) {
  expect_error(with(R"("medium": {"damping": 1})"), "medium.damping", "[0, 1)");
  expect_error(with(R"("interactions": {"elastic_collisions": {"restitution": 1.5}})"),
               "interactions.elastic_collisions.restitution", "[0, 1]");
  expect_error(with(R"("interactions": {"lennard_jones": {"sigma": 0.5, "cutoff": 0.4}})"),
               "interactions.lennard_jones.cutoff", "sigma");
  expect_error(with(R"("material": {"density": 0})"), "material.density", "> 0");
  expect_error(with(R"("material": {"surface_tension": -0.5})"), "material.surface_tension", "-0.5");
  expect_error(with(R"("sampling": {"jitter": 0.9})"), "sampling.jitter", "[0, 0.5]");
  expect_error(with(R"("output": {"view": [0, 0, 0]})"), "output.view", "non-zero");
}

TEST(AppScene, SyntaxErrorsGiveLineAndColumn) {
  const std::string text = "{\n  \"model\": \"solid\",\n  \"spheroids\": [\n    {\"center\": [0, 0, 0] \"radius\": 1}\n  ]\n}\n";
  const std::string message = error_of(text);
  // The missing comma is noticed at the "radius" string on line 4, column 27.
  EXPECT_EQ(message.rfind("scene.json:4:", 0), 0u) << message;
  EXPECT_NE(message.find("JSON syntax error"), std::string::npos) << message;
  const std::string truncated = error_of("{\"spheroids\": [");
  EXPECT_EQ(truncated.rfind("scene.json:1:", 0), 0u) << truncated;
}

// Found by fuzz_scene (tests/fuzz/corpus/scene/crash_number_overflow.json): a number beyond
// the range of a double stopped the JSON parser with its own out_of_range exception, which
// left parse_scene as an internal error instead of an InputError naming the value.
TEST(AppScene, NumberBeyondTheRangeOfADoubleIsAnInputError) {
  expect_error(with_second(R"({"center": [0, -1e400, 0], "radius": 1, "particles": 50})"), "spheroids[1].center[1]",
               "number overflow parsing '-1e400': must be a finite number");
  expect_error(with(R"("time": {"dt": 1e999})"), "time.dt", "must be a finite number");
  expect_error(with(R"("gravity": [1e400, 0, 0])"), "gravity[0]", "'1e400'");
  expect_error("1E+400", "scene", "must be a finite number");
}

// Integers held as int (frames, steps, neighbours, Newton iterations) were cast from the
// 64-bit value the reader accepts: 2^32 frames became 0 frames and passed every check
// (fuzz_scene's check of a loaded scene reports it: tests/fuzz/corpus/scene/frames_2_pow_32.json).
TEST(AppScene, IntegersBeyondAnIntAreRefused) {
  expect_error(with(R"("time": {"frames": 4294967296})"), "time.frames", "must be an integer in [1, 2147483647]");
  expect_error(with(R"("time": {"steps_per_frame": 4294967297})"), "time.steps_per_frame", "[1, 2147483647]");
  expect_error(with(R"("neighbours": 4294967300)"), "neighbours", "must be an integer in [4, 2147483647]");
  expect_error(with(R"("engine": {"newton_iterations": 2147483648})"), "engine.newton_iterations", "[1, 2147483647]");
  // The largest int still reads as itself (and is then refused for the steps it makes).
  expect_error(with(R"("time": {"frames": 2147483647})"), "time", "10^8 steps");
}

// Arrays nested 100 000 deep (a 200 kB file) overflowed the stack: the message quoting the
// bad value dump()s it recursively (segmentation fault, exit status 139 in the release build;
// ASan's stack-overflow in fuzz_scene). Nesting now stops at 64 levels
// (tests/fuzz/corpus/scene/deep_nesting.json is a small input of the kind).
TEST(AppScene, DeepNestingIsRefusedBeforeItExhaustsTheStack) {
  const std::size_t depth = 100000;
  std::string objects;
  for (std::size_t k = 0; k < depth; ++k) objects += R"({"a": )";
  objects += "0" + std::string(depth, '}');
  for (const std::string& text : {std::string(depth, '[') + std::string(depth, ']'),
                                  R"({"spheroids": )" + std::string(depth, '[') + std::string(depth, ']') + "}",
                                  with(R"("material": )" + objects)}) {
    const std::string message = error_of(text);
    EXPECT_EQ(message.rfind("scene.json: the JSON nests arrays and objects deeper than 64 levels", 0), 0u) << message;
  }
  // 64 levels still parse (and are then refused for what they hold).
  expect_error(with(R"("gravity": )" + std::string(63, '[') + std::string(63, ']')), "gravity", "three numbers");
}

// The duplicate-key check compared each key with every earlier one: an object of 150 000
// keys (1.7 MB) took 13 s to refuse; now a set, and a duplicate is still found at the end.
TEST(AppScene, DuplicateKeyAfterManyKeysIsFound) {
  std::string members;
  for (int k = 0; k < 100000; ++k) members += "\"k" + std::to_string(k) + "\": 0, ";
  const std::string message = error_of(with(R"("material": {)" + members + R"("k0": 1})"));
  EXPECT_EQ(message, "scene.json: material.k0: duplicate key; give each key once");
}

TEST(AppScene, MissingFileIsAnInputError) {
  EXPECT_THROW(biofab::load_scene("/nonexistent/folder/scene.json"), fabcore::InputError);
}

TEST(AppScene, ParticlesFollowTheScene) {
  const biofab::Scene scene = biofab::parse_scene(
      with(R"("material": {"density": 3}, "seed": 5)"), "scene.json");
  const biofab::ParticleSystem particles = biofab::build_particles(scene);
  ASSERT_EQ(particles.size(), 100u);
  double mass = 0.0;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    mass += particles.masses[i];
    const auto& spec = scene.spheroids[particles.spheroid[i]];
    EXPECT_LE((particles.positions[i] - spec.center).norm(), spec.radius * (1 + 1e-12));
  }
  EXPECT_NEAR(mass, 2 * 3.0 * 4.0 / 3.0 * pi, 1e-10);
  const biofab::ParticleSystem again = biofab::build_particles(scene);
  EXPECT_EQ(again.positions, particles.positions);
}

TEST(AppScene, BuiltInSceneIsTheShippedFigure54) {
  const biofab::Scene builtin = biofab::parse_scene(biofab::builtin_scene_text(), biofab::builtin_scene_name);
  const std::string path = biofab::testing::source_dir() + "/examples/scenes/figure_5_4.json";
  const biofab::Scene shipped = biofab::load_scene(path);
  EXPECT_EQ(builtin.description, shipped.description);
  ASSERT_EQ(builtin.spheroids.size(), shipped.spheroids.size());
  for (std::size_t i = 0; i < builtin.spheroids.size(); ++i) {
    EXPECT_EQ(builtin.spheroids[i].center, shipped.spheroids[i].center);
    EXPECT_EQ(builtin.spheroids[i].particles, shipped.spheroids[i].particles);
    EXPECT_EQ(builtin.spheroids[i].material.young_modulus, 1.0);
    EXPECT_EQ(builtin.spheroids[i].material.poisson_ratio, 0.45);
    EXPECT_EQ(builtin.spheroids[i].material.volume_constant, 1.4);
    EXPECT_EQ(builtin.spheroids[i].material.plastic_limit, 0.1);
  }
  EXPECT_EQ(builtin.time.frames, 500);
  EXPECT_EQ(builtin.time.dt, 0.01);
}

}  // namespace
