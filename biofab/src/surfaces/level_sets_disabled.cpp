// The surface stage of a build without OpenVDB (BIOFAB_WITH_OPENVDB=OFF): it has no surfaces,
// and a scene that asks for them is refused before anything runs (surfaces.h).
#include "biofab/surfaces.h"

#include "fabcore/error.h"

namespace biofab {

bool surfaces_available() { return false; }

struct SurfaceTracker::Impl {};

SurfaceTracker::SurfaceTracker(const Scene& scene, const ParticleSystem&, int) {
  throw fabcore::InputError(scene.source + ": output.surface: " + surfaces_unavailable_hint);
}
SurfaceTracker::~SurfaceTracker() = default;
double SurfaceTracker::voxel_size() const { return 0.0; }
void SurfaceTracker::advance(const ParticleSystem&, double) {}
FrameSurface SurfaceTracker::extract(const ParticleSystem&) const { return {}; }
std::string SurfaceTracker::save_state() const { return {}; }
void SurfaceTracker::restore_state(const std::string&, const std::string& source) {
  throw fabcore::InputError(source + ": output.surface: " + surfaces_unavailable_hint);
}

fabcore::MeshData sphere_surface(double, const Eigen::Vector3d&, double, double, double) {
  throw fabcore::InputError(std::string("sphere_surface: ") + surfaces_unavailable_hint);
}

}  // namespace biofab
