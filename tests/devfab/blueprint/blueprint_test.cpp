// The blueprint: page sizes, the scale, packing without overlap by rigid motions, seam labels,
// glue tabs, standalone pieces, determinism, and that rsvg-convert renders the SVG.
#include "devfab/blueprint.h"

#include "fabcore/constants.h"
#include "fabcore/error.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <regex>

namespace {

using devfab::BlueprintPiece;
using devfab::BlueprintSeam;
using Vec2 = Eigen::Vector2d;
using Polygon = std::vector<Vec2>;

// --- reading the SVG back -------------------------------------------------------------

struct Element {
  std::string id, kind;
  Polygon points;  // y up (the SVG's y negated), so orientation reads as in the input
};

Polygon parse_points(const std::string& d) {
  Polygon points;
  std::regex number_pair(R"((-?[0-9.]+),(-?[0-9.]+))");
  for (std::sregex_iterator it(d.begin(), d.end(), number_pair), end; it != end; ++it)
    points.emplace_back(std::stod((*it)[1]), -std::stod((*it)[2]));
  return points;
}

std::vector<Element> paths_of(const std::string& svg, const std::string& kind) {
  std::vector<Element> elements;
  std::regex path("<path id=\"([^\"]+)\" class=\"" + kind + "\" d=\"([^\"]+)\"");
  for (std::sregex_iterator it(svg.begin(), svg.end(), path), end; it != end; ++it)
    elements.push_back({(*it)[1], kind, parse_points((*it)[2])});
  return elements;
}

struct Text {
  std::string id, kind;
  Vec2 at;  // y up
  std::string body;
};

std::vector<Text> texts_of(const std::string& svg) {
  std::vector<Text> texts;
  std::regex text("<text id=\"([^\"]+)\" class=\"([^\"]+)\" x=\"([^\"]+)\" y=\"([^\"]+)\"[^>]*>([^<]*)</text>");
  for (std::sregex_iterator it(svg.begin(), svg.end(), text), end; it != end; ++it)
    texts.push_back({(*it)[1], (*it)[2], Vec2(std::stod((*it)[3]), -std::stod((*it)[4])), (*it)[5]});
  return texts;
}

struct Box {
  double x0, y0, x1, y1;  // y up
};

std::vector<Box> pages_of(const std::string& svg) {
  std::vector<Box> pages;
  std::regex rect(R"re(<rect id="page_[0-9]+" x="([^"]+)" y="([^"]+)" width="([^"]+)" height="([^"]+)")re");
  for (std::sregex_iterator it(svg.begin(), svg.end(), rect), end; it != end; ++it) {
    const double x = std::stod((*it)[1]), y = std::stod((*it)[2]);
    pages.push_back({x, -(y + std::stod((*it)[4])), x + std::stod((*it)[3]), -y});
  }
  return pages;
}

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (std::size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++n;
  return n;
}

// --- plane geometry ---------------------------------------------------------------------

double signed_area(const Polygon& p) {
  double a = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec2& u = p[i];
    const Vec2& v = p[(i + 1) % p.size()];
    a += u.x() * v.y() - u.y() * v.x();
  }
  return 0.5 * a;
}

double cross(const Vec2& a, const Vec2& b, const Vec2& c) {
  return (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
}

// Closed segments: touching counts as meeting.
bool segments_meet(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const double d1 = cross(c, d, a), d2 = cross(c, d, b), d3 = cross(a, b, c), d4 = cross(a, b, d);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0))) return true;
  auto on = [](const Vec2& p, const Vec2& q, const Vec2& r) {
    return std::abs(cross(p, q, r)) < 1e-12 && r.x() >= std::min(p.x(), q.x()) && r.x() <= std::max(p.x(), q.x()) &&
           r.y() >= std::min(p.y(), q.y()) && r.y() <= std::max(p.y(), q.y());
  };
  return on(c, d, a) || on(c, d, b) || on(a, b, c) || on(a, b, d);
}

bool contains(const Polygon& polygon, const Vec2& p) {
  bool in = false;
  for (std::size_t i = 0, j = polygon.size() - 1; i < polygon.size(); j = i++) {
    const Vec2& a = polygon[i];
    const Vec2& b = polygon[j];
    if ((a.y() > p.y()) != (b.y() > p.y()) && p.x() < a.x() + (p.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y()))
      in = !in;
  }
  return in;
}

bool polygons_overlap(const Polygon& a, const Polygon& b) {
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j)
      if (segments_meet(a[i], a[(i + 1) % a.size()], b[j], b[(j + 1) % b.size()])) return true;
  return contains(a, b[0]) || contains(b, a[0]);
}

double point_segment_distance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const double t = std::clamp((p - a).dot(b - a) / (b - a).squaredNorm(), 0.0, 1.0);
  return (p - (a + t * (b - a))).norm();
}

// Between the boundaries of two polygons that do not meet: attained at a vertex of one.
double boundary_distance(const Polygon& a, const Polygon& b) {
  double best = 1e300;
  for (int pass = 0; pass < 2; ++pass) {
    const Polygon& p = pass == 0 ? a : b;
    const Polygon& q = pass == 0 ? b : a;
    for (const Vec2& v : p)
      for (std::size_t j = 0; j < q.size(); ++j)
        best = std::min(best, point_segment_distance(v, q[j], q[(j + 1) % q.size()]));
  }
  return best;
}

// Same distances between every two vertices (an isometry) and the same orientation (no mirror).
void expect_rigid_copy(const Polygon& input, double scale, const Polygon& output, const std::string& what) {
  ASSERT_EQ(input.size(), output.size()) << what;
  for (std::size_t i = 0; i < input.size(); ++i)
    for (std::size_t j = i + 1; j < input.size(); ++j) {
      const double expected = scale * (input[i] - input[j]).norm();
      EXPECT_NEAR((output[i] - output[j]).norm(), expected, 1e-6 * expected) << what << " vertices " << i << ", " << j;
    }
  const double area = scale * scale * signed_area(input);
  EXPECT_GT(signed_area(output), 0.0) << what;
  EXPECT_NEAR(signed_area(output), area, 1e-6 * area) << what;
}

// --- test pieces ------------------------------------------------------------------------

double uniform(std::mt19937& random, double lo, double hi) { return lo + (hi - lo) * (random() / 4294967296.0); }

Polygon moved(Polygon polygon, double angle, const Vec2& shift) {
  const Eigen::Rotation2Dd turn(angle);
  for (Vec2& p : polygon) p = turn * p + shift;
  return polygon;
}

Polygon rectangle(double w, double h) { return {{0, 0}, {w, 0}, {w, h}, {0, h}}; }

Polygon l_shape(double w, double h, double t) { return {{0, 0}, {w, 0}, {w, t}, {t, t}, {t, h}, {0, h}}; }

Polygon star(double outer, double inner, int spikes) {
  Polygon p;
  for (int k = 0; k < 2 * spikes; ++k) {
    const double a = fabcore::pi * k / spikes, r = k % 2 == 0 ? outer : inner;
    p.emplace_back(r * std::cos(a), r * std::sin(a));
  }
  return p;
}

// A quarter ring: a bent strip, not convex.
Polygon bent_strip(double radius, double width, int segments) {
  Polygon p;
  for (int k = 0; k <= segments; ++k) {
    const double a = 0.5 * fabcore::pi * k / segments;
    p.emplace_back((radius + width) * std::cos(a), (radius + width) * std::sin(a));
  }
  for (int k = segments; k >= 0; --k) {
    const double a = 0.5 * fabcore::pi * k / segments;
    p.emplace_back(radius * std::cos(a), radius * std::sin(a));
  }
  return p;
}

std::vector<BlueprintPiece> mixed_pieces() {
  std::mt19937 random(20240611);
  const std::vector<Polygon> shapes = {rectangle(3.0, 2.0),
                                       l_shape(4.0, 3.0, 0.8),
                                       rectangle(8.0, 0.4),  // long and thin
                                       star(1.6, 0.7, 5),
                                       {{0, 0}, {3, 0}, {1, 2.5}},
                                       bent_strip(3.0, 0.5, 10),
                                       l_shape(2.5, 5.0, 1.0),
                                       rectangle(6.0, 0.6),
                                       rectangle(2.0, 2.0),
                                       {{0, 0}, {4, 0.5}, {5, 2}, {2, 3}, {-0.5, 1.5}},
                                       bent_strip(2.0, 0.8, 8),
                                       star(1.0, 0.5, 4)};
  std::vector<BlueprintPiece> pieces;
  for (std::size_t i = 0; i < shapes.size(); ++i) {
    BlueprintPiece piece;
    piece.id = 10 + i;
    piece.outline = moved(shapes[i], uniform(random, 0.0, 2.0 * fabcore::pi),
                          Vec2(uniform(random, -50.0, 50.0), uniform(random, -50.0, 50.0)));
    // A ruling along the first edge, a little inside (to its left: the outline is counter-clockwise).
    const Vec2 edge = piece.outline[1] - piece.outline[0];
    const Vec2 a = piece.outline[0] + 0.25 * edge, b = piece.outline[0] + 0.75 * edge;
    const Vec2 inward = 0.1 * Vec2(-edge.y(), edge.x()).normalized();
    if (i % 3 != 2) piece.scores.push_back({a + inward, b + inward});
    pieces.push_back(piece);
  }
  return pieces;
}

// --- tests ------------------------------------------------------------------------------

TEST(DevfabBlueprint, ParsesPageSizes) {
  EXPECT_DOUBLE_EQ(devfab::parse_page_size("A4").width_mm, 210.0);
  EXPECT_DOUBLE_EQ(devfab::parse_page_size("A4").height_mm, 297.0);
  EXPECT_DOUBLE_EQ(devfab::parse_page_size("a3").width_mm, 297.0);
  EXPECT_DOUBLE_EQ(devfab::parse_page_size("a3").height_mm, 420.0);
  EXPECT_DOUBLE_EQ(devfab::parse_page_size("Letter").width_mm, 215.9);
  EXPECT_DOUBLE_EQ(devfab::parse_page_size("LETTER").height_mm, 279.4);
  EXPECT_DOUBLE_EQ(devfab::parse_page_size("600x400mm").width_mm, 600.0);
  EXPECT_DOUBLE_EQ(devfab::parse_page_size("600x400mm").height_mm, 400.0);
  EXPECT_DOUBLE_EQ(devfab::parse_page_size("210.5X99MM").width_mm, 210.5);
  for (const char* bad : {"foo", "A5", "600x400", "600mm", "-5x4mm", "0x400mm", "1e3x4mm", "x4mm", "4x4x4mm"})
    EXPECT_THROW(devfab::parse_page_size(bad), fabcore::InputError) << bad;
  try {
    devfab::parse_page_size("foo", "--sheet");
    FAIL() << "no exception";
  } catch (const fabcore::InputError& error) {
    EXPECT_EQ(std::string(error.what()),
              "--sheet: \"foo\" is not a page size; use A4, A3, letter or WxHmm such as 600x400mm");
  }
}

TEST(DevfabBlueprint, PacksPiecesWithoutOverlapByRigidMotions) {
  const auto pieces = mixed_pieces();
  devfab::BlueprintOptions options;
  options.scale = 30.0;  // the 8-unit strip, 240 mm, fits A4 only turned upright
  const devfab::Blueprint bp = devfab::make_blueprint(pieces, options);
  EXPECT_DOUBLE_EQ(bp.scale, 30.0);
  EXPECT_GE(bp.pages, 2u);
  const auto pages = pages_of(bp.svg);
  ASSERT_EQ(pages.size(), bp.pages);
  const double width = bp.pages * 210.0 + (bp.pages - 1) * 10.0;
  EXPECT_NE(bp.svg.find("width=\"" + std::to_string(static_cast<int>(width)) + "mm\" height=\"297mm\""),
            std::string::npos);
  EXPECT_NE(bp.svg.find("scale 30 mm per unit"), std::string::npos);

  const auto outlines = paths_of(bp.svg, "outline");
  ASSERT_EQ(outlines.size(), pieces.size());
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    ASSERT_EQ(outlines[i].id, "piece_" + std::to_string(pieces[i].id));
    expect_rigid_copy(pieces[i].outline, 30.0, outlines[i].points, outlines[i].id);
    // Inside the printable area of one page.
    std::size_t homes = 0;
    for (const Box& page : pages) {
      const double m = options.margin_mm - 1e-6;
      bool inside = true;
      for (const Vec2& p : outlines[i].points)
        inside = inside && p.x() >= page.x0 + m && p.x() <= page.x1 - m && p.y() >= page.y0 + m && p.y() <= page.y1 - m;
      homes += inside;
    }
    EXPECT_EQ(homes, 1u) << outlines[i].id;
  }
  double low = 1e300, high = -1e300;
  for (const Vec2& p : outlines[2].points) low = std::min(low, p.y()), high = std::max(high, p.y());
  EXPECT_NEAR(high - low, 240.0, 1e-6) << "the long strip stands upright";
  for (std::size_t i = 0; i < outlines.size(); ++i)
    for (std::size_t j = i + 1; j < outlines.size(); ++j) {
      ASSERT_FALSE(polygons_overlap(outlines[i].points, outlines[j].points)) << outlines[i].id << " " << outlines[j].id;
      EXPECT_GE(boundary_distance(outlines[i].points, outlines[j].points), options.spacing_mm - 1e-6)
          << outlines[i].id << " " << outlines[j].id;
    }

  // Score lines: one dashed path per ruling, at the scale, inside its piece.
  const auto scores = paths_of(bp.svg, "score");
  std::size_t rulings = 0;
  for (const auto& piece : pieces) rulings += piece.scores.size();
  ASSERT_EQ(scores.size(), rulings);
  EXPECT_EQ(count(bp.svg, "stroke-dasharray"), rulings);
  std::size_t s = 0;
  for (std::size_t i = 0; i < pieces.size(); ++i)
    for (const auto& ruling : pieces[i].scores) {
      const Element& score = scores[s++];
      EXPECT_EQ(score.id.rfind(outlines[i].id + "_score_", 0), 0u) << score.id;
      ASSERT_EQ(score.points.size(), 2u);
      EXPECT_NEAR((score.points[0] - score.points[1]).norm(), 30.0 * (ruling[0] - ruling[1]).norm(), 1e-5);
      EXPECT_NEAR((score.points[0] - outlines[i].points[0]).norm(), 30.0 * (ruling[0] - pieces[i].outline[0]).norm(),
                  1e-5);
      EXPECT_TRUE(contains(outlines[i].points, score.points[0]) && contains(outlines[i].points, score.points[1]));
    }

  // Patch numbers inside their pieces, the non-convex ones too.
  std::size_t numbers = 0;
  for (const Text& text : texts_of(bp.svg)) {
    if (text.kind != "patch") continue;
    const std::size_t i = std::stoul(text.body) - 10;
    ASSERT_LT(i, pieces.size());
    EXPECT_TRUE(contains(outlines[i].points, text.at)) << text.id;
    ++numbers;
  }
  EXPECT_EQ(numbers, pieces.size());
}

TEST(DevfabBlueprint, LabelsEverySeamOnBothPieces) {
  BlueprintPiece left, right;
  left.id = 1;
  left.outline = rectangle(2.0, 2.0);
  left.seams = {BlueprintSeam{1, 2, "A7", false}};
  right.id = 2;
  right.outline = moved(rectangle(2.0, 3.0), 0.3, Vec2(5.0, 1.0));
  right.seams = {BlueprintSeam{3, 0, "A7", true}, BlueprintSeam{0, 1, "B2", false}};
  devfab::BlueprintOptions options;
  options.scale = 30.0;
  const auto bp = devfab::make_blueprint({left, right}, options);
  EXPECT_EQ(count(bp.svg, ">A7</text>"), 2u);
  EXPECT_EQ(count(bp.svg, ">B2</text>"), 1u);
  const auto outlines = paths_of(bp.svg, "outline");
  ASSERT_EQ(outlines.size(), 2u);
  const std::vector<BlueprintPiece> pieces = {left, right};
  std::size_t seen = 0;
  for (const Text& text : texts_of(bp.svg)) {
    if (text.kind != "seam") continue;
    const std::size_t p = text.id.rfind("piece_1_", 0) == 0 ? 0 : 1;
    const std::size_t j = std::stoul(text.id.substr(text.id.rfind('_') + 1));
    ASSERT_LT(j, pieces[p].seams.size());
    EXPECT_EQ(text.body, pieces[p].seams[j].label);
    // A little inside, beside the middle of the (straight) seam.
    const Polygon& outline = outlines[p].points;
    const Vec2 middle = 0.5 * (outline[pieces[p].seams[j].first] + outline[pieces[p].seams[j].last]);
    EXPECT_TRUE(contains(outline, text.at)) << text.id;
    EXPECT_NEAR((text.at - middle).norm(), 0.8 * options.label_mm, 1e-5) << text.id;
    ++seen;
  }
  EXPECT_EQ(seen, 3u);
}

TEST(DevfabBlueprint, ScaleFromObjectSizeAndPiecesTooLarge) {
  BlueprintPiece square;
  square.id = 5;
  square.outline = rectangle(1.0, 1.0);
  devfab::BlueprintOptions options;
  options.size_mm = 200.0;
  options.object_extent = 2.0;
  const auto bp = devfab::make_blueprint({square}, options);
  EXPECT_DOUBLE_EQ(bp.scale, 100.0);
  EXPECT_NE(bp.svg.find("scale 100 mm per unit; object 200 mm across"), std::string::npos);
  expect_rigid_copy(square.outline, 100.0, paths_of(bp.svg, "outline").at(0).points, "square");

  BlueprintPiece long_one;
  long_one.id = 42;
  long_one.outline = rectangle(3.0, 0.5);  // 300 mm: longer than A4's 277 mm printable height
  try {
    devfab::make_blueprint({square, long_one}, options);
    FAIL() << "no exception";
  } catch (const fabcore::InputError& error) {
    const std::string message = error.what();
    EXPECT_NE(message.find("piece 42 is 300 x 50 mm"), std::string::npos) << message;
    EXPECT_NE(message.find("210 x 297 mm page"), std::string::npos) << message;
    EXPECT_NE(message.find("choose a larger --page, a smaller --size, or a smaller --scale"), std::string::npos);
  }
}

TEST(DevfabBlueprint, LargestScaleTurnsThePieceToFit) {
  BlueprintPiece piece;
  piece.id = 3;
  piece.outline = moved(rectangle(2.0, 1.0), 0.5, Vec2(1.0, -2.0));
  const auto bp = devfab::make_blueprint({piece}, {});
  // Upright 2 x 1 fits 190 x 277 mm up to 95 mm per unit; turned, up to 138.5: 3 digits, 138.
  EXPECT_DOUBLE_EQ(bp.scale, 138.0);
  EXPECT_NE(bp.svg.find("scale 138 mm per unit"), std::string::npos);
  const Polygon outline = paths_of(bp.svg, "outline").at(0).points;
  expect_rigid_copy(piece.outline, 138.0, outline, "turned");
  double low = 1e300, high = -1e300;
  for (const Vec2& p : outline) low = std::min(low, p.y()), high = std::max(high, p.y());
  EXPECT_NEAR(high - low, 276.0, 1e-6);
}

TEST(DevfabBlueprint, GlueTabsOnTheSeamsThatCarryThem) {
  BlueprintPiece a, b, c;
  a.id = 0;
  a.outline = rectangle(4.0, 1.0);
  a.seams = {BlueprintSeam{0, 1, "T1", true}, BlueprintSeam{2, 3, "T2", false}};
  b.id = 1;
  b.outline = moved(rectangle(4.0, 1.0), 1.0, Vec2(3.0, 3.0));
  b.seams = {BlueprintSeam{2, 3, "T1", false}, BlueprintSeam{0, 1, "T2", true}};
  c.id = 2;
  c.outline = l_shape(3.0, 3.0, 1.0);
  c.seams = {BlueprintSeam{4, 0, "T3", true}};  // across the wrap of the outline: edges 4-5 and 5-0
  devfab::BlueprintOptions options;
  options.scale = 20.0;
  EXPECT_EQ(count(devfab::make_blueprint({a, b, c}, options).svg, "class=\"tab\""), 0u);

  options.tabs = true;
  const auto bp = devfab::make_blueprint({a, b, c}, options);
  const auto tabs = paths_of(bp.svg, "tab");
  ASSERT_EQ(tabs.size(), 3u);
  EXPECT_EQ(tabs[0].id, "piece_0_tab_0");
  EXPECT_EQ(tabs[1].id, "piece_1_tab_1");
  EXPECT_EQ(tabs[2].id, "piece_2_tab_0");
  // A straight 80 mm seam: a trapezoid 6 mm deep with 45 degree ends has area 6 * (80 - 6).
  EXPECT_NEAR(signed_area(tabs[0].points), 6.0 * 74.0, 1e-4);
  EXPECT_NEAR(signed_area(tabs[1].points), 6.0 * 74.0, 1e-4);
  EXPECT_GT(signed_area(tabs[2].points), 0.0);

  const auto outlines = paths_of(bp.svg, "outline");
  ASSERT_EQ(outlines.size(), 3u);
  std::vector<Polygon> footprints;  // every outline and tab
  std::vector<std::size_t> owner;
  for (std::size_t i = 0; i < 3; ++i) footprints.push_back(outlines[i].points), owner.push_back(i);
  for (std::size_t t = 0; t < 3; ++t) footprints.push_back(tabs[t].points), owner.push_back(t);
  for (std::size_t i = 0; i < footprints.size(); ++i) {
    for (const Vec2& p : footprints[i])
      EXPECT_TRUE(p.x() >= 10 - 1e-6 && p.y() >= -297 + 10 - 1e-6 && p.y() <= -10 + 1e-6) << i;
    for (std::size_t j = i + 1; j < footprints.size(); ++j)
      if (owner[i] != owner[j]) {
        EXPECT_FALSE(polygons_overlap(footprints[i], footprints[j])) << i << " " << j;
      }
  }
  // Outside its own piece: the tab's points off the seam (which are outline vertices) are not in the outline.
  for (std::size_t t = 0; t < 3; ++t) {
    const Polygon& outline = outlines[owner[t + 3]].points;
    for (const Vec2& p : tabs[t].points) {
      const bool on_seam =
          std::any_of(outline.begin(), outline.end(), [&](const Vec2& v) { return (v - p).norm() < 1e-6; });
      if (!on_seam) {
        EXPECT_FALSE(contains(outline, p)) << t;
      }
    }
  }
}

TEST(DevfabBlueprint, OneStandaloneSvgPerPiece) {
  const auto pieces = mixed_pieces();
  devfab::BlueprintOptions options;
  options.scale = 20.0;
  const auto bp = devfab::make_blueprint(pieces, options);
  ASSERT_EQ(bp.pieces.size(), pieces.size());
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    const std::string& svg = bp.pieces[i];
    for (const char* layer : {"id=\"cut\"", "id=\"score\"", "id=\"labels\""}) EXPECT_EQ(count(svg, layer), 1u);
    const auto outlines = paths_of(svg, "outline");
    ASSERT_EQ(outlines.size(), 1u);
    EXPECT_EQ(outlines[0].id, "piece_" + std::to_string(pieces[i].id));
    expect_rigid_copy(pieces[i].outline, 20.0, outlines[0].points, outlines[0].id);
    std::smatch size;
    ASSERT_TRUE(std::regex_search(svg, size, std::regex(R"re(viewBox="0 0 ([0-9.]+) ([0-9.]+)")re")));
    const double w = std::stod(size[1]), h = std::stod(size[2]);
    EXPECT_GE(w, h);  // long side horizontal
    double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
    for (const Vec2& p : outlines[0].points)
      x0 = std::min(x0, p.x()), x1 = std::max(x1, p.x()), y0 = std::min(y0, -p.y()), y1 = std::max(y1, -p.y());
    EXPECT_NEAR(x0, 3.0, 1e-6);
    EXPECT_NEAR(w - x1, 3.0, 1e-6);
    EXPECT_NEAR(y0, 3.0, 1e-6);
    EXPECT_NEAR(h - y1, 3.0, 1e-6);
  }
}

TEST(DevfabBlueprint, SameInputSameBytes) {
  const auto pieces = mixed_pieces();
  devfab::BlueprintOptions options;
  options.tabs = true;
  const auto first = devfab::make_blueprint(pieces, options);
  const auto second = devfab::make_blueprint(pieces, options);
  EXPECT_EQ(first.svg, second.svg);
  EXPECT_EQ(first.pieces, second.pieces);
  EXPECT_GT(first.scale, 0.0);
}

TEST(DevfabBlueprint, RsvgConvertRendersIt) {
  if (std::system("command -v rsvg-convert >/dev/null 2>&1") != 0) GTEST_SKIP() << "rsvg-convert is not on PATH";
  auto pieces = mixed_pieces();
  pieces[0].seams = {BlueprintSeam{0, 1, "a&b <1>", true}};
  devfab::BlueprintOptions options;
  options.tabs = true;
  options.scale = 20.0;
  const auto bp = devfab::make_blueprint(pieces, options);
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("devfab_blueprint_" + std::to_string(std::random_device{}()));
  std::filesystem::create_directories(dir);
  const std::vector<std::pair<std::string, std::string>> files = {{"pages", bp.svg}, {"piece", bp.pieces[0]}};
  for (const auto& [name, svg] : files) {
    const std::filesystem::path in = dir / (name + ".svg"), out = dir / (name + ".png");
    std::ofstream(in) << svg;
    const std::string command = "rsvg-convert -o '" + out.string() + "' '" + in.string() + "' 2>/dev/null";
    EXPECT_EQ(std::system(command.c_str()), 0) << name;
    ASSERT_TRUE(std::filesystem::exists(out)) << name;
    EXPECT_GT(std::filesystem::file_size(out), 0u) << name;
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
