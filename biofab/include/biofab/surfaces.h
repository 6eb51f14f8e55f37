// Surfaces of the spheroids (thesis 4.1.1): one OpenVDB narrow-band level set per spheroid,
// meshed frame by frame. Mode `advect` (the thesis): a sphere level set per spheroid at
// frame 0, then each frame the particles' motion rasterised into a velocity grid with a
// smoothing kernel and every level set advected through it (OpenVDB's LevelSetAdvection,
// renormalised as it goes). Mode `particles`: each frame a level set made directly from each
// spheroid's particles (OpenVDB's ParticlesToLevelSet: a ball of one particle spacing each,
// eroded until the surface holds the particles' own volume), the cross-check of the advected
// surface and the cheap choice. OpenVDB stays inside the library (no public header includes
// it); a build without it (BIOFAB_WITH_OPENVDB=OFF) has surfaces_available() false and a
// SurfaceTracker that refuses to be made.
#pragma once

#include "biofab/morphology.h"
#include "biofab/particles.h"
#include "biofab/scene.h"
#include "fabcore/mesh_data.h"

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

namespace biofab {

// Whether this build meshes surfaces (it was built with OpenVDB).
bool surfaces_available();
// The line that says how to get a build that does, for the refusal of a scene asking for surfaces.
inline constexpr const char* surfaces_unavailable_hint =
    "this biofab was built without OpenVDB; install libopenvdb-dev (cmake/install-deps.sh biofab) and "
    "configure with -DBIOFAB_WITH_OPENVDB=ON, or remove output.surface from the scene";

// The voxel size the settings give for the scene: voxel_size, else the smallest spheroid
// diameter over voxels_per_diameter.
double surface_voxel_size(const SurfaceSettings& settings, const Scene& scene);

// What a frame's surfaces measure. Lengths in scene units.
struct SurfaceMeasures {
  double area = 0.0;     // of the union of the spheroids' surfaces
  double volume = 0.0;   // of the union
  // Advect mode only (has_drift): the advected union against the one made directly from the
  // particles: volume / direct volume - 1, and the symmetric distance of the two surfaces in
  // voxels (the largest distance of a vertex of either from the other surface; measured by the
  // other's level set in its narrow band, and by the nearest vertex beyond it).
  bool has_drift = false;
  double volume_difference = 0.0;
  double distance_voxels = 0.0;
  // Share of the particles inside their own spheroid's surface (both modes).
  double inside_share = 1.0;
  // Scenes of two or more spheroids: the first adjacent pair's morphology measured on the
  // union's silhouette (surface_doublet), beside the particles' own (morphology.h).
  bool has_doublet = false;
  DoubletMorphology doublet;
  // The union's silhouette behind it: per column along the axis (from the midpoint of the two
  // centroids), the column's centre and the lowest and highest point across the axis; first
  // and last the two tips.
  std::vector<Eigen::Vector3d> silhouette;
};

struct FrameSurface {
  // Group `spheroid_<k>` per spheroid, then group `union` (the spheroids' union).
  fabcore::MeshData mesh;
  SurfaceMeasures measures;
};

// Doublet length, width and contact length of the silhouette of group `union` of a frame's
// mesh, seen as morphology.h sees the particles: the axis through the volume centroids of the
// groups `spheroid_<first>` and `spheroid_<second>`, the viewing direction the part of `view`
// perpendicular to it. The union's vertices are projected on the image plane and binned in
// columns of width `column` along the axis: the length is their extent along the axis, the
// width the widest column; the contact length is the narrowest cross-section between the two
// centroids, the mesh cut by planes across the axis (0 where a plane cuts nothing: the
// silhouette is split); sin^2 theta with the lobe radius
// of the union's volume (truncated_sphere_radius). InputError when a group is missing.
// `silhouette`, when given, receives the columns (SurfaceMeasures::silhouette).
DoubletMorphology surface_doublet(const fabcore::MeshData& mesh, std::uint32_t first, std::uint32_t second,
                                  const Eigen::Vector3d& view, double column,
                                  std::vector<Eigen::Vector3d>* silhouette = nullptr);

// Refuses (fabcore::InputError naming the scene and the field) surfaces this build or this
// machine cannot make: a build without OpenVDB, or a voxel finer than 2 000 across a spheroid.
void validate_surfaces(const Scene& scene);

class SurfaceTracker {
public:
  // Frame 0: the spheroids of `scene` as spheres (advect), or the particles' level sets
  // (particles). `particles` is the state of frame 0. Throws fabcore::InputError in a build
  // without OpenVDB (surfaces_unavailable_hint).
  SurfaceTracker(const Scene& scene, const ParticleSystem& particles, int threads);
  ~SurfaceTracker();
  SurfaceTracker(const SurfaceTracker&) = delete;
  SurfaceTracker& operator=(const SurfaceTracker&) = delete;

  // Advect mode: moves every level set over the `dt` since the last call with the particles'
  // motion in it (their displacement over dt, interpolated at the mid-point of their paths);
  // particles mode: only records the state. Throws fabcore::NumericalError when a level set
  // loses its spheroid (no interior voxel left).
  void advance(const ParticleSystem& particles, double dt);
  // The surfaces of the current state.
  FrameSurface extract(const ParticleSystem& particles) const;

  double voxel_size() const;

  // The level sets and the positions they stand at, for a checkpoint (biofab run --resume):
  // a tracker of the same scene that restores these bytes advances as the one that saved
  // them. restore_state throws fabcore::InputError naming `source` for other bytes.
  std::string save_state() const;
  void restore_state(const std::string& bytes, const std::string& source);

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Builds the level set of a sphere (radius, centre) at `voxel_size` and meshes it (OpenVDB
// createLevelSetSphere, volumeToMesh): the meshing's own accuracy, for the tests. Throws
// fabcore::InputError in a build without OpenVDB.
fabcore::MeshData sphere_surface(double radius, const Eigen::Vector3d& centre, double voxel_size,
                                 double half_width, double adaptivity);

}  // namespace biofab
