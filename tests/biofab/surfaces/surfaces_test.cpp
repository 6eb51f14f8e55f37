// The surface stage (surfaces.h) against known answers: a sphere level set meshes to the
// sphere's area and volume; an advected level set follows a rigid translation of its particles;
// separated spheres are two closed surfaces and a fused pair one; the direct surface holds the
// particles' volume; the thread count changes nothing; a build without OpenVDB refuses.
#include "biofab/surfaces.h"

#include "biofab/scene.h"
#include "biofab_test_support.h"
#include "fabcore/error.h"
#include "fabcore/halfedge_mesh.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <string>

namespace {

using biofab::testing::sphere_volume;

// The faces of group `group` of `mesh`, with the vertices they use.
fabcore::MeshData group_mesh(const fabcore::MeshData& mesh, const std::string& group) {
  const auto found = std::find(mesh.group_names.begin(), mesh.group_names.end(), group);
  EXPECT_NE(found, mesh.group_names.end()) << group;
  const fabcore::Index wanted = static_cast<fabcore::Index>(found - mesh.group_names.begin());
  fabcore::MeshData part;
  std::vector<fabcore::Index> renumber(mesh.positions.size(), fabcore::invalid_index);
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    if (mesh.face_groups[f] != wanted) continue;
    std::vector<fabcore::Index> face;
    for (fabcore::Index c = mesh.face_offsets[f]; c < mesh.face_offsets[f + 1]; ++c) {
      const fabcore::Index v = mesh.face_vertices[c];
      if (renumber[v] == fabcore::invalid_index) {
        renumber[v] = static_cast<fabcore::Index>(part.positions.size());
        part.positions.push_back(mesh.positions[v]);
      }
      face.push_back(renumber[v]);
    }
    part.add_face(face);
  }
  return part;
}

// The centroid of the volume a closed triangle mesh encloses.
Eigen::Vector3d enclosed_centroid(const fabcore::MeshData& mesh) {
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  double volume = 0.0;
  for (std::size_t f = 0; f < mesh.num_faces(); ++f) {
    const Eigen::Vector3d& a = mesh.positions[mesh.face_vertices[mesh.face_offsets[f]]];
    const Eigen::Vector3d& b = mesh.positions[mesh.face_vertices[mesh.face_offsets[f] + 1]];
    const Eigen::Vector3d& c = mesh.positions[mesh.face_vertices[mesh.face_offsets[f] + 2]];
    const double v = a.dot(b.cross(c)) / 6.0;
    volume += v;
    moment += v * (a + b + c) / 4.0;
  }
  return moment / volume;
}

double enclosed_volume(const fabcore::MeshData& mesh) {
  return fabcore::signed_volume(fabcore::HalfedgeMesh::from_data(mesh));
}

// Spheroids of radius 1 at `centres`, `particles` each, with surfaces in `mode`.
biofab::Scene surface_scene(const std::vector<double>& centres_x, std::size_t particles, const std::string& mode,
                            int voxels_per_diameter = 40) {
  std::string spheroids;
  for (double x : centres_x) {
    if (!spheroids.empty()) spheroids += ", ";
    spheroids += R"({"center": [)" + std::to_string(x) + R"(, 0, 0], "radius": 1, "particles": )" +
                 std::to_string(particles) + "}";
  }
  return biofab::parse_scene(R"({"model": "solid", "spheroids": [)" + spheroids +
                                 R"(], "output": {"surface": {"mode": ")" + mode + R"(", "voxels_per_diameter": )" +
                                 std::to_string(voxels_per_diameter) + "}}}",
                             "surface_scene.json");
}

class Surfaces : public ::testing::Test {
protected:
  void SetUp() override {
    if (!biofab::surfaces_available()) GTEST_SKIP() << "built without OpenVDB (BIOFAB_WITH_OPENVDB=OFF)";
  }
};

// Meshing of a sphere's level set at 40 voxels per diameter: area and volume within 1 % of
// 4 pi r^2 and 4/3 pi r^3, one closed surface of genus 0, normals pointing out.
TEST_F(Surfaces, SphereLevelSetMeshesToTheSphere) {
  const double radius = 1.3;
  const fabcore::MeshData mesh = biofab::sphere_surface(radius, Eigen::Vector3d(0.2, -0.4, 1.0), 2.0 * radius / 40.0, 3.0, 0.0);
  const fabcore::HalfedgeMesh surface = fabcore::HalfedgeMesh::from_data(mesh);
  EXPECT_NEAR(fabcore::surface_area(surface) / (4.0 * M_PI * radius * radius), 1.0, 0.01);
  EXPECT_NEAR(fabcore::signed_volume(surface) / sphere_volume(radius), 1.0, 0.01);
  EXPECT_EQ(fabcore::connected_components(surface), 1u);
  EXPECT_EQ(fabcore::euler_characteristic(surface), 2);
  EXPECT_LT((enclosed_centroid(mesh) - Eigen::Vector3d(0.2, -0.4, 1.0)).norm(), 0.01 * radius);
}

// Particles translated rigidly by d over five frames: the advected surface moves by d within a
// voxel and keeps its volume within 1 %.
TEST_F(Surfaces, AdvectedSurfaceFollowsARigidTranslation) {
  const biofab::Scene scene = surface_scene({0.0}, 400, "advect");
  biofab::ParticleSystem particles = biofab::build_particles(scene);
  biofab::SurfaceTracker tracker(scene, particles, 0);
  const fabcore::MeshData start = group_mesh(tracker.extract(particles).mesh, "union");
  const Eigen::Vector3d d(0.4, -0.2, 0.1);  // 9.2 voxels
  for (int frame = 0; frame < 5; ++frame) {
    for (Eigen::Vector3d& x : particles.positions) x += d / 5.0;
    tracker.advance(particles, 0.2);
  }
  const biofab::FrameSurface moved = tracker.extract(particles);
  const fabcore::MeshData end = group_mesh(moved.mesh, "union");
  const double voxel = tracker.voxel_size();
  EXPECT_LT((enclosed_centroid(end) - enclosed_centroid(start) - d).norm(), voxel);
  EXPECT_NEAR(enclosed_volume(end) / enclosed_volume(start), 1.0, 0.01);
  EXPECT_DOUBLE_EQ(moved.measures.inside_share, 1.0);
}

// Two spheres a gap of one radius apart are two closed surfaces (Euler characteristic 2 each);
// overlapping ones are one.
TEST_F(Surfaces, SeparatedSpheresAreTwoSurfacesAndFusedOnesOne) {
  {
    const biofab::Scene scene = surface_scene({-1.5, 1.5}, 100, "advect");
    const biofab::ParticleSystem particles = biofab::build_particles(scene);
    const biofab::SurfaceTracker tracker(scene, particles, 0);
    const fabcore::MeshData mesh = tracker.extract(particles).mesh;
    const fabcore::HalfedgeMesh both = fabcore::HalfedgeMesh::from_data(group_mesh(mesh, "union"));
    std::vector<fabcore::Index> component;
    EXPECT_EQ(fabcore::connected_components(both, &component), 2u);
    EXPECT_EQ(fabcore::euler_characteristic(both), 4);
    for (const char* spheroid : {"spheroid_0", "spheroid_1"})
      EXPECT_EQ(fabcore::euler_characteristic(fabcore::HalfedgeMesh::from_data(group_mesh(mesh, spheroid))), 2) << spheroid;
  }
  {
    const biofab::Scene scene = surface_scene({-0.8, 0.8}, 100, "advect");
    const biofab::ParticleSystem particles = biofab::build_particles(scene);
    const biofab::SurfaceTracker tracker(scene, particles, 0);
    const biofab::FrameSurface frame = tracker.extract(particles);
    const fabcore::HalfedgeMesh fused = fabcore::HalfedgeMesh::from_data(group_mesh(frame.mesh, "union"));
    EXPECT_EQ(fabcore::connected_components(fused), 1u);
    EXPECT_EQ(fabcore::euler_characteristic(fused), 2);
    // The union of two unit spheres 1.6 apart: 2 (4/3 pi - pi h^2 (3 - h) / 3), h = 0.2 the cap height.
    const double h = 0.2;
    EXPECT_NEAR(frame.measures.volume / (2.0 * (sphere_volume(1.0) - M_PI * h * h * (3.0 - h) / 3.0)), 1.0, 0.01);
  }
}

// The direct surface of a spheroid's particles holds their volume (4/3 pi r^3 by the sampling)
// within 1 %, with every particle inside it; the advected sphere of frame 0 agrees with it.
TEST_F(Surfaces, ParticleSurfaceHoldsTheParticlesVolume) {
  for (std::size_t particles_per_spheroid : {100u, 800u}) {
    const biofab::Scene scene = surface_scene({0.0}, particles_per_spheroid, "particles");
    const biofab::ParticleSystem particles = biofab::build_particles(scene);
    const biofab::FrameSurface frame = biofab::SurfaceTracker(scene, particles, 0).extract(particles);
    EXPECT_NEAR(enclosed_volume(group_mesh(frame.mesh, "spheroid_0")) / sphere_volume(1.0), 1.0, 0.01)
        << particles_per_spheroid << " particles";
    EXPECT_DOUBLE_EQ(frame.measures.inside_share, 1.0);
    EXPECT_FALSE(frame.measures.has_drift);

    const biofab::Scene advected = surface_scene({0.0}, particles_per_spheroid, "advect");
    const biofab::FrameSurface start = biofab::SurfaceTracker(advected, particles, 0).extract(particles);
    ASSERT_TRUE(start.measures.has_drift);
    // Both hold 4/3 pi within 1 %, so they differ by at most about 2 %.
    EXPECT_LT(std::abs(start.measures.volume_difference), 0.02) << particles_per_spheroid << " particles";
  }
}

// A static pair of unit spheres with centres 2 half apart, `particles` each, at 40 voxels per
// diameter: the surface's silhouette measures within a voxel of the exact values, and the
// particle measures (morphology.h) within a voxel of the surface's.
void expect_static_pair_silhouette(double half, std::size_t particles_per_spheroid) {
  SCOPED_TRACE("centres " + std::to_string(2.0 * half) + " apart, " + std::to_string(particles_per_spheroid) + " particles");
  const biofab::Scene scene = surface_scene({-half, half}, particles_per_spheroid, "advect");
  const biofab::ParticleSystem particles = biofab::build_particles(scene);
  const biofab::SurfaceTracker tracker(scene, particles, 0);
  const biofab::SurfaceMeasures surface = tracker.extract(particles).measures;
  ASSERT_TRUE(surface.has_doublet);
  const double voxel = tracker.voxel_size();
  const double contact = half < 1.0 ? 2.0 * std::sqrt(1.0 - half * half) : 0.0;
  EXPECT_NEAR(surface.doublet.length, 2.0 + 2.0 * half, voxel);
  EXPECT_NEAR(surface.doublet.width, 2.0, voxel);
  EXPECT_NEAR(surface.doublet.contact_length, contact, voxel);
  const biofab::DoubletMorphology measured =
      biofab::measure_pairs(particles.positions, particles.spheroid, particles.sampled_volumes(), {{0u, 1u}}, {}).front();
  EXPECT_NEAR(measured.length, surface.doublet.length, voxel);
  EXPECT_NEAR(measured.width, surface.doublet.width, voxel);
  EXPECT_NEAR(measured.contact_length, surface.doublet.contact_length, voxel);
}

TEST_F(Surfaces, SilhouetteOfAStaticPairMatchesTheSpheresAndTheParticles) {
  for (double half : {0.8, 1.05}) expect_static_pair_silhouette(half, 2000);
}

// The same at the particle count of the thesis and of the shipped scenes (about 100 per
// spheroid), an open target: the particle measures miss the surface's by several voxels.
TEST_F(Surfaces, SilhouetteAtTheScenesResolutionMatchesTheParticles) {
  for (double half : {0.8, 1.05}) expect_static_pair_silhouette(half, 100);
}

// The same surfaces with one thread and with two.
TEST_F(Surfaces, ThreadCountChangesNothing) {
  const biofab::Scene scene = surface_scene({-1.05, 1.05}, 100, "advect", 24);
  std::vector<fabcore::MeshData> meshes;
  for (int threads : {1, 2}) {
    biofab::ParticleSystem particles = biofab::build_particles(scene);
    biofab::SurfaceTracker tracker(scene, particles, threads);
    for (int frame = 0; frame < 3; ++frame) {
      for (Eigen::Vector3d& x : particles.positions) x += 0.05 * Eigen::Vector3d(-x.y(), x.x(), 0.3 * x.x());
      tracker.advance(particles, 0.1);
    }
    meshes.push_back(tracker.extract(particles).mesh);
  }
  ASSERT_EQ(meshes[0].positions.size(), meshes[1].positions.size());
  EXPECT_EQ(meshes[0].positions, meshes[1].positions);
  EXPECT_EQ(meshes[0].face_vertices, meshes[1].face_vertices);
}

// A voxel so fine that the grids would not fit is refused, naming the field.
TEST_F(Surfaces, RefusesAVoxelTooFineForMemory) {
  const biofab::Scene scene = biofab::parse_scene(
      R"({"spheroids": [{"center": [0, 0, 0], "radius": 1, "particles": 100}], "output": {"surface": {"voxel_size": 0.0009}}})",
      "fine.json");
  try {
    biofab::validate_surfaces(scene);
    FAIL() << "accepted";
  } catch (const fabcore::InputError& error) {
    EXPECT_NE(std::string(error.what()).find("fine.json: output.surface.voxel_size"), std::string::npos) << error.what();
  }
}

// A build without OpenVDB refuses a scene asking for surfaces, saying how to enable them.
TEST(SurfacesUnavailable, SceneAskingForSurfacesIsRefused) {
  if (biofab::surfaces_available()) GTEST_SKIP() << "built with OpenVDB";
  const biofab::Scene scene = biofab::parse_scene(
      R"({"spheroids": [{"center": [0, 0, 0], "radius": 1, "particles": 100}], "output": {"surface": true}})", "s.json");
  try {
    biofab::validate_surfaces(scene);
    FAIL() << "accepted";
  } catch (const fabcore::InputError& error) {
    EXPECT_NE(std::string(error.what()).find("BIOFAB_WITH_OPENVDB=ON"), std::string::npos) << error.what();
  }
}

}  // namespace
