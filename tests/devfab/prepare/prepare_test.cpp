// Input preparation: clean meshes pass unchanged, repairable defects are repaired and
// reported, the rest is refused with an InputError that names the defect.
#include "devfab/prepare.h"
#include "devfab/procedural.h"
#include "devfab_test_support.h"

#include "fabcore/error.h"

#include <gtest/gtest.h>
#include <limits>

namespace {

std::string input_error_message(const fabcore::MeshData& mesh, const devfab::PrepareOptions& options = {}) {
  try {
    devfab::prepare_surface(mesh, "bad.obj", options);
  } catch (const fabcore::InputError& error) {
    return error.what();
  }
  return "no error";
}

TEST(DevfabPrepare, CleanCylinderKeepsItsConnectivity) {
  const fabcore::MeshData mesh = devfab::make_cylinder(1.0, 2.0, 24, 12);
  devfab::PrepareReport report;
  const devfab::TriangleSurface s = devfab::prepare_surface(mesh, "cylinder", {}, &report);
  EXPECT_FALSE(report.remeshed);
  EXPECT_EQ(report.components, 1u);
  EXPECT_EQ(s.num_vertices(), mesh.num_vertices());
  EXPECT_EQ(s.num_faces(), mesh.num_faces());
  EXPECT_EQ(s.euler_characteristic(), 0);  // annulus
  std::size_t boundary = 0;
  for (auto b : s.vertex_on_boundary) boundary += b;
  EXPECT_EQ(boundary, 48u);
  // Every fan is consistent: face k holds v, neighbour k and neighbour k + 1.
  for (devfab::Index v = 0; v < s.num_vertices(); ++v) {
    const devfab::Index begin = s.ring_offsets[v], end = s.ring_offsets[v + 1];
    for (devfab::Index k = begin; k < end; ++k) {
      const devfab::Index f = s.ring_faces[k];
      if (f == devfab::invalid_index) {
        EXPECT_EQ(k + 1, end);
        EXPECT_TRUE(s.vertex_on_boundary[v]);
        continue;
      }
      const devfab::Index w = s.ring_vertices[k], x = s.ring_vertices[k + 1 < end ? k + 1 : begin];
      const auto& t = s.triangles[f];
      int found = 0;
      for (int i = 0; i < 3; ++i)
        if (t[i] == v && t[(i + 1) % 3] == w && t[(i + 2) % 3] == x) ++found;
      EXPECT_EQ(found, 1) << "vertex " << v;
    }
  }
  // Outward orientation: the normal of each face points away from the axis.
  for (devfab::Index f = 0; f < s.num_faces(); ++f) {
    Eigen::Vector3d c = s.face_centroid(f);
    c.z() = 0.0;
    EXPECT_GT(s.face_normal(f).dot(c.normalized()), 0.9);
  }
}

TEST(DevfabPrepare, RefusesEmptyInput) {
  EXPECT_NE(input_error_message(fabcore::MeshData{}).find("empty"), std::string::npos);
}

TEST(DevfabPrepare, RefusesNonFiniteCoordinates) {
  fabcore::MeshData mesh = devfab::make_disk(1.0, 3);
  mesh.positions[5].y() = std::numeric_limits<double>::quiet_NaN();
  const std::string message = input_error_message(mesh);
  EXPECT_NE(message.find("bad.obj"), std::string::npos) << message;
  EXPECT_NE(message.find("vertex 5"), std::string::npos) << message;
  EXPECT_NE(message.find("non-finite"), std::string::npos) << message;
}

TEST(DevfabPrepare, RefusesNonManifoldEdges) {
  fabcore::MeshData mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, -1, 0}, {0.5, 0, 1}};
  mesh.add_face({0, 1, 2});
  mesh.add_face({1, 0, 3});
  mesh.add_face({0, 1, 4});
  const std::string message = input_error_message(mesh);
  EXPECT_NE(message.find("non-manifold edge"), std::string::npos) << message;
  EXPECT_NE(message.find("(counted from 0) 0 and 1"), std::string::npos) << message;
}

TEST(DevfabPrepare, RefusesMissingVertices) {
  fabcore::MeshData mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  mesh.add_face({0, 1, 7});
  EXPECT_NE(input_error_message(mesh).find("face 0 uses vertex 7"), std::string::npos);
}

TEST(DevfabPrepare, RepairsNonManifoldVertexAndDuplicates) {
  // Two triangles touching at vertex 0 only (a bow tie), one of them given twice, plus a
  // face with a repeated vertex.
  fabcore::MeshData mesh;
  mesh.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, -1, 0}};
  mesh.add_face({0, 1, 2});
  mesh.add_face({0, 3, 4});
  mesh.add_face({0, 1, 2});
  mesh.add_face({0, 0, 3});
  devfab::PrepareReport report;
  devfab::PrepareOptions options;
  options.allow_remesh = false;
  const devfab::TriangleSurface s = devfab::prepare_surface(mesh, "bowtie", options, &report);
  EXPECT_EQ(s.num_faces(), 2u);
  EXPECT_EQ(s.num_vertices(), 6u);  // vertex 0 split in two
  EXPECT_EQ(report.components, 2u);
  const std::string summary = report.summary();
  EXPECT_NE(summary.find("non-manifold vertices"), std::string::npos) << summary;
  EXPECT_NE(summary.find("1 duplicate faces"), std::string::npos) << summary;
  EXPECT_NE(summary.find("1 faces with a repeated vertex"), std::string::npos) << summary;
}

TEST(DevfabPrepare, RefusesComponentsWhenAskedWithTheirCount) {
  fabcore::MeshData mesh = devfab::make_disk(1.0, 2);
  const fabcore::MeshData other = devfab::make_disk(1.0, 2);
  const auto offset = static_cast<fabcore::Index>(mesh.positions.size());
  for (const auto& p : other.positions) mesh.positions.push_back(p + Eigen::Vector3d(5, 0, 0));
  for (std::size_t f = 0; f < other.num_faces(); ++f)
    mesh.add_face({other.face_vertices[3 * f] + offset, other.face_vertices[3 * f + 1] + offset,
                   other.face_vertices[3 * f + 2] + offset});
  devfab::PrepareReport report;
  devfab::prepare_surface(mesh, "two", {}, &report);
  EXPECT_EQ(report.components, 2u);
  devfab::PrepareOptions strict;
  strict.allow_components = false;
  EXPECT_NE(input_error_message(mesh, strict).find("2 connected components"), std::string::npos);
}

TEST(DevfabPrepare, RemeshesNeedlesKeepingTheBoundary) {
  // A unit square cut into 30 x 1 strips of two needle triangles each.
  fabcore::MeshData mesh;
  const int strips = 30;
  for (int i = 0; i <= strips; ++i) {
    mesh.positions.emplace_back(static_cast<double>(i) / strips, 0.0, 0.0);
    mesh.positions.emplace_back(static_cast<double>(i) / strips, 1.0, 0.0);
  }
  for (int i = 0; i < strips; ++i) {
    const auto a = static_cast<fabcore::Index>(2 * i);
    mesh.add_face({a, a + 2, a + 3});
    mesh.add_face({a, a + 3, a + 1});
  }
  devfab::PrepareOptions refuse;
  refuse.allow_remesh = false;
  EXPECT_NE(input_error_message(mesh, refuse).find("needle"), std::string::npos);

  devfab::PrepareOptions options;
  options.target_edge_fraction = 0.05;
  devfab::PrepareReport report;
  const devfab::TriangleSurface s = devfab::prepare_surface(mesh, "needles", options, &report);
  ASSERT_TRUE(report.remeshed);
  EXPECT_NEAR(report.target_edge_length, 0.05 * std::sqrt(2.0), 1e-12);
  EXPECT_EQ(report.poor_triangles, 60u);
  double area = 0.0;
  std::size_t poor = 0;
  for (devfab::Index f = 0; f < s.num_faces(); ++f) {
    area += s.face_area(f);
    const auto& t = s.triangles[f];
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d u = s.positions[t[(i + 1) % 3]] - s.positions[t[i]];
      const Eigen::Vector3d v = s.positions[t[(i + 2) % 3]] - s.positions[t[i]];
      if (std::atan2(u.cross(v).norm(), u.dot(v)) < 20.0 * fabcore::pi / 180.0) {
        ++poor;
        break;
      }
    }
  }
  EXPECT_NEAR(area, 1.0, 1e-9);
  EXPECT_LT(static_cast<double>(poor), 0.05 * s.num_faces());
  EXPECT_GT(s.mean_edge_length(), 0.5 * report.target_edge_length);
  EXPECT_LT(s.mean_edge_length(), 1.5 * report.target_edge_length);
  for (devfab::Index v = 0; v < s.num_vertices(); ++v) {
    if (!s.vertex_on_boundary[v]) continue;
    const Eigen::Vector3d& p = s.positions[v];
    const double to_side = std::min({p.x(), 1.0 - p.x(), p.y(), 1.0 - p.y()});
    EXPECT_NEAR(to_side, 0.0, 1e-12);
  }
}

}  // namespace
