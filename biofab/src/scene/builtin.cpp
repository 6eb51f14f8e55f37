// The built-in scene of `biofab run` without a scene file: thesis figure 5.4. The same
// scene ships as examples/scenes/figure_5_4.json.
#include "biofab/scene.h"

namespace biofab {

std::string builtin_scene_text() {
  return R"json({
  "description": "Thesis figure 5.4: fusion of two spheroids in 500 frames, solid-based SPH model (YM=1, PR=0.45, VolC=1.4, PL=0.1), dt 0.01, damping 0.01, about 100 particles per spheroid (thesis 4.1)",
  "model": "solid",
  "material": {"young_modulus": 1, "poisson_ratio": 0.45, "volume_constant": 1.4, "plastic_limit": 0.1},
  "spheroids": [
    {"center": [-1.05, 0, 0], "radius": 1, "particles": 100},
    {"center": [1.05, 0, 0], "radius": 1, "particles": 100}
  ],
  "interactions": {"lennard_jones": true, "attraction": true, "adhesion": true},
  "medium": {"damping": 0.01},
  "time": {"dt": 0.01, "frames": 500, "steps_per_frame": 1},
  "output": {"particles": true, "metrics": true},
  "seed": 1
}
)json";
}

}  // namespace biofab
