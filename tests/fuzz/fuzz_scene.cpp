// libFuzzer target of biofab's scene loader: every input is the text of a scene file, parsed
// and validated by biofab::parse_scene. A bad scene must end in a fabcore::InputError naming
// the file; a scene that loads must hold the ranges scene.h documents for every field.
#include "fuzz_support.h"

#include "biofab/scene.h"

#include "fabcore/error.h"

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <string>

namespace {

using fab_fuzz::require;

bool finite_vector(const Eigen::Vector3d& v) { return v.allFinite(); }

void check_scene(const biofab::Scene& scene) {
  require(!scene.spheroids.empty(), "a scene without spheroids loaded");
  require(scene.engine.neighbours >= 4, "neighbours < 4");
  for (const biofab::SpheroidSpec& s : scene.spheroids) {
    require(finite_vector(s.center) && finite_vector(s.velocity), "a spheroid centre or velocity is not finite");
    require(std::isfinite(s.radius) && s.radius > 0.0, "a spheroid radius is not a finite number > 0");
    require(s.particles >= 1, "a spheroid without particles");
    require(s.particles >= static_cast<std::size_t>(scene.engine.neighbours), "a spheroid has fewer particles than neighbours");
    require(s.material.young_modulus > 0.0, "young_modulus <= 0");
    require(s.material.poisson_ratio > -1.0 && s.material.poisson_ratio < 0.5, "poisson_ratio outside (-1, 0.5)");
    require(s.material.density > 0.0 && s.material.rest_density > 0.0, "a density <= 0");
  }
  require(scene.jitter >= 0.0 && scene.jitter <= 0.5, "sampling.jitter outside [0, 0.5]");
  require(scene.engine.newton_iterations >= 1, "engine.newton_iterations < 1");
  require(scene.engine.mls_order == 1 || scene.engine.mls_order == 2, "engine.mls_order not 1 or 2");
  require(std::isfinite(scene.engine.hourglass_control) && scene.engine.hourglass_control >= 0.0,
          "engine.hourglass_control not a finite number >= 0");
  require(finite_vector(scene.engine.gravity), "gravity not finite");
  require(scene.engine.medium.damping >= 0.0 && scene.engine.medium.damping < 1.0, "medium.damping outside [0, 1)");
  const biofab::TimeSettings& time = scene.time;
  require(time.frames >= 1, "time.frames < 1");
  require(time.steps_per_frame >= 1, "time.steps_per_frame < 1");
  require(static_cast<long long>(time.frames) * time.steps_per_frame <= 100000000ll, "more than 10^8 steps");
  require(std::isfinite(time.dt) && time.dt > 0.0, "time.dt not a finite number > 0");
  require(std::isfinite(time.frame_time) && time.frame_time >= 0.0, "time.frame_time not finite or negative");
  const biofab::SurfaceSettings& surface = scene.output.surface;
  require(surface.every >= 1 && surface.every <= 1000000, "output.surface.every outside [1, 10^6]");
  require(surface.voxel_size >= 0.0 && std::isfinite(surface.voxel_size), "output.surface.voxel_size not finite");
  require(surface.voxels_per_diameter >= 4.0 && surface.voxels_per_diameter <= 1000.0,
          "output.surface.voxels_per_diameter outside [4, 1000]");
  require(surface.half_width >= 2.0 && surface.half_width <= 100.0, "output.surface.half_width outside [2, 100]");
  require(surface.adaptivity >= 0.0 && surface.adaptivity <= 1.0, "output.surface.adaptivity outside [0, 1]");
  require(finite_vector(scene.output.view) && scene.output.view.norm() > 0.0, "output.view not a finite direction");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string source = "fuzz.json";
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    check_scene(biofab::parse_scene(text, source));
  } catch (const fabcore::InputError& error) {
    fab_fuzz::check_message(error, source);
  }
  return 0;
}
