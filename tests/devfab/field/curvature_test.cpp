// Jet-fitted curvature against the analytic principal curvatures of a cylinder, a
// sphere and a torus.
#include "devfab/field.h"
#include "devfab/procedural.h"
#include "devfab_test_support.h"

#include <gtest/gtest.h>

namespace {

devfab::TriangleSurface prepared(const fabcore::MeshData& mesh) {
  devfab::PrepareOptions options;
  options.allow_remesh = false;
  return devfab::prepare_surface(mesh, "test", options);
}

TEST(DevfabCurvature, CylinderHasOneCurvatureAroundTheAxis) {
  const double radius = 2.0;
  const devfab::TriangleSurface s = prepared(devfab::make_cylinder(radius, 6.0, 48, 30));
  const devfab::Curvature c = devfab::compute_curvature(s);
  for (devfab::Index f = 0; f < s.num_faces(); ++f) {
    EXPECT_NEAR(c.face_major_curvature[f], 1.0 / radius, 0.02 / radius) << "face " << f;
    EXPECT_NEAR(c.face_minor_curvature[f], 0.0, 0.02 / radius) << "face " << f;
    EXPECT_LT(std::abs(c.face_major_direction[f].z()), std::sin(2.0 * fabcore::pi / 180.0)) << "face " << f;
    EXPECT_GT(c.face_anisotropy[f], 0.97);
  }
}

TEST(DevfabCurvature, SphereIsUmbilic) {
  const devfab::TriangleSurface s = prepared(devfab::make_ellipsoid(1.0, 1.0, 1.0, 3));
  const devfab::Curvature c = devfab::compute_curvature(s);
  for (devfab::Index f = 0; f < s.num_faces(); ++f) {
    EXPECT_NEAR(c.face_major_curvature[f], 1.0, 0.03);
    EXPECT_NEAR(c.face_minor_curvature[f], 1.0, 0.03);
    EXPECT_LT(c.face_anisotropy[f], 0.05);
  }
}

TEST(DevfabCurvature, TorusMatchesTheAnalyticCurvatures) {
  const double major = 3.0, minor = 1.0;
  const devfab::TriangleSurface s = prepared(devfab::make_torus(major, minor, 96, 32));
  const devfab::Curvature c = devfab::compute_curvature(s);
  double worst = 0.0;
  for (devfab::Index v = 0; v < s.num_vertices(); ++v) {
    const Eigen::Vector3d& p = s.positions[v];
    const double rho = std::hypot(p.x(), p.y());
    const double cos_psi = (rho - major) / minor;
    // Tube curvature 1 / r; around the axis cos(psi) / (R + r cos(psi)).
    const double tube = 1.0 / minor;
    const double around = cos_psi / rho;
    worst = std::max(worst, std::abs(c.vertex_major_curvature[v] - tube));
    EXPECT_NEAR(c.vertex_major_curvature[v], tube, 0.03) << "vertex " << v;
    EXPECT_NEAR(c.vertex_minor_curvature[v], around, 0.03) << "vertex " << v;
  }
  std::printf("torus: largest error of the tube curvature %.4f\n", worst);
}

}  // namespace
