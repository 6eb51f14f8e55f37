// The text outputs of `devfab field`: CSV columns and values, OBJ polylines, SVG content.
#include "devfab/output.h"
#include "devfab_test_support.h"

#include <gtest/gtest.h>
#include <sstream>

namespace {

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  return lines;
}

std::vector<double> numbers_of(const std::string& line) {
  std::vector<double> values;
  std::istringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) values.push_back(std::stod(cell));
  return values;
}

TEST(DevfabFieldReport, CrossFieldCsvHoldsUnitTangentDirections) {
  const auto p = devfab_test::run_pipeline(devfab::make_ellipsoid(1.5, 1.0, 0.7, 2));
  const auto lines = lines_of(devfab::cross_field_csv(p.surface, p.curvature, p.field));
  ASSERT_EQ(lines.size(), p.surface.num_faces() + 1);
  EXPECT_EQ(lines[0], "face,cx,cy,cz,dx,dy,dz,anisotropy");
  for (devfab::Index f = 0; f < p.surface.num_faces(); ++f) {
    const auto v = numbers_of(lines[f + 1]);
    ASSERT_EQ(v.size(), 8u);
    EXPECT_EQ(v[0], f);
    EXPECT_NEAR((Eigen::Vector3d(v[1], v[2], v[3]) - p.surface.face_centroid(f)).norm(), 0.0, 1e-8);
    const Eigen::Vector3d d(v[4], v[5], v[6]);
    EXPECT_NEAR(d.norm(), 1.0, 1e-8);
    EXPECT_NEAR(d.dot(p.surface.face_normal(f)), 0.0, 1e-8);
    EXPECT_GE(v[7], 0.0);
    EXPECT_LE(v[7], 1.0);
  }
}

TEST(DevfabFieldReport, SingularitiesCsvListsEveryOne) {
  const auto p = devfab_test::run_pipeline(devfab::make_ellipsoid(1.5, 1.0, 0.7, 3));
  const auto lines = lines_of(devfab::singularities_csv(p.surface, p.field));
  ASSERT_EQ(lines.size(), p.field.singularities.size() + 1);
  EXPECT_EQ(lines[0], "vertex,x,y,z,index");
  int sum = 0;
  for (std::size_t i = 1; i < lines.size(); ++i) {
    const auto v = numbers_of(lines[i]);
    ASSERT_EQ(v.size(), 5u);
    const auto vertex = static_cast<devfab::Index>(v[0]);
    EXPECT_NEAR((Eigen::Vector3d(v[1], v[2], v[3]) - p.surface.positions[vertex]).norm(), 0.0, 1e-8);
    sum += static_cast<int>(v[4]);
  }
  EXPECT_EQ(sum, 8);
}

TEST(DevfabFieldReport, PolylinesAndPicture) {
  const std::vector<devfab::Polyline> lines = {{{0, 0, 0}, {1, 0, 0}, {1, 1, 0}}, {{2, 0, 0}, {3, 0, 0}}};
  const std::string obj = devfab::polylines_obj(lines);
  EXPECT_NE(obj.find("l 1 2 3\n"), std::string::npos) << obj;
  EXPECT_NE(obj.find("l 4 5\n"), std::string::npos) << obj;

  const auto p = devfab_test::run_pipeline(devfab::make_disk(1.0, 6));
  const std::string svg = devfab::field_svg(p.surface, p.field, lines);
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  std::size_t polylines = 0, circles = 0;
  for (std::size_t at = svg.find("<polyline"); at != std::string::npos; at = svg.find("<polyline", at + 1)) ++polylines;
  for (std::size_t at = svg.find("<circle"); at != std::string::npos; at = svg.find("<circle", at + 1)) ++circles;
  EXPECT_EQ(polylines, 2u);
  // The disk faces the default view from above, so every singularity is drawn.
  EXPECT_EQ(circles, p.field.singularities.size());
  EXPECT_GT(circles, 0u);
}

}  // namespace
