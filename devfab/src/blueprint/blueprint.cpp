// The blueprint (see blueprint.h): every piece scaled to millimetres, given its glue tabs,
// turned to its smallest enclosing rectangle, and the rectangles shelf-packed on pages; the
// pages, and each piece alone, written as SVG with the layers cut, score and labels.
#include "devfab/blueprint.h"

#include "fabcore/constants.h"
#include "fabcore/error.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/convex_hull_2.h>
#include <CGAL/min_quadrilateral_2.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iterator>
#include <numeric>

namespace devfab {
namespace {

// One kernel only, to keep the instantiations of the hull and the rectangle few.
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Vec2 = Eigen::Vector2d;
using Polygon = std::vector<Vec2>;

constexpr double kPageGap = 10.0;     // mm between the pages laid side by side
constexpr double kPieceMargin = 3.0;  // mm around a piece in its own SVG
constexpr double kEps = 1e-9;         // mm of slack in the fit tests

// Coordinates to the micrometre, trailing zeros dropped: compact, and fine enough that the
// outlines keep their edge lengths to about 1e-7 relative.
std::string num(double value) {
  char text[48];
  std::snprintf(text, sizeof text, "%.6f", value);
  std::string s = text;
  s.erase(s.find_last_not_of('0') + 1);
  if (s.back() == '.') s.pop_back();
  return s == "-0" ? "0" : s;
}

std::string format(const char* pattern, double value) {
  char text[48];
  std::snprintf(text, sizeof text, pattern, value);
  return text;
}

std::string mm(double value) { return format("%.5g", value); }

std::string xml_escape(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// A rotation followed by a translation; never a reflection, so a printed piece is the piece
// and not its mirror image (whose labels would sit on the back of the paper).
struct Rigid {
  Eigen::Matrix2d rotation = Eigen::Matrix2d::Identity();
  Vec2 shift = Vec2::Zero();
  Vec2 operator()(const Vec2& p) const { return rotation * p + shift; }
};

Rigid followed_by(const Rigid& first, const Rigid& second) {
  return {second.rotation * first.rotation, second.rotation * first.shift + second.shift};
}

double signed_area(const Polygon& polygon) {
  double twice = 0.0;
  for (std::size_t i = 0, n = polygon.size(); i < n; ++i) {
    const Vec2& a = polygon[i];
    const Vec2& b = polygon[(i + 1) % n];
    twice += a.x() * b.y() - a.y() * b.x();
  }
  return 0.5 * twice;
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

// The centroid when it lies inside; else (an L or a bent strip) the middle of the widest span
// of the horizontal line through it, which does.
Vec2 interior_point(const Polygon& polygon) {
  Vec2 centroid = Vec2::Zero();
  for (std::size_t i = 0, n = polygon.size(); i < n; ++i) {
    const Vec2& a = polygon[i];
    const Vec2& b = polygon[(i + 1) % n];
    centroid += (a + b) * (a.x() * b.y() - a.y() * b.x());
  }
  centroid /= 6.0 * signed_area(polygon);
  if (contains(polygon, centroid)) return centroid;
  std::vector<double> xs;
  for (std::size_t i = 0, n = polygon.size(); i < n; ++i) {
    const Vec2& a = polygon[i];
    const Vec2& b = polygon[(i + 1) % n];
    if ((a.y() > centroid.y()) != (b.y() > centroid.y()))
      xs.push_back(a.x() + (centroid.y() - a.y()) * (b.x() - a.x()) / (b.y() - a.y()));
  }
  std::sort(xs.begin(), xs.end());
  Vec2 best = centroid;
  double widest = -1.0;
  for (std::size_t k = 0; k + 1 < xs.size(); k += 2) {
    if (xs[k + 1] - xs[k] > widest) {
      widest = xs[k + 1] - xs[k];
      best = Vec2(0.5 * (xs[k] + xs[k + 1]), centroid.y());
    }
  }
  return best;
}

// The outline vertices of a seam, from `first` forwards to `last`.
Polygon seam_points(const Polygon& outline, const BlueprintSeam& seam) {
  Polygon points;
  for (std::size_t i = seam.first;; i = (i + 1) % outline.size()) {
    points.push_back(outline[i]);
    if (i == seam.last) break;
  }
  return points;
}

// A glue tab: the seam offset outwards by `depth` (mitred at its inner vertices), its ends
// pulled back along the seam by the depth so the tab's ends are chamfered at about 45 degrees
// and neighbouring tabs do not meet at a corner. Counter-clockwise, like the outline; the
// outside of a counter-clockwise outline is to the right of the seam.
Polygon make_tab(const Polygon& seam, double depth) {
  const std::size_t n = seam.size();
  std::vector<double> arc(n, 0.0);
  for (std::size_t k = 1; k < n; ++k) arc[k] = arc[k - 1] + (seam[k] - seam[k - 1]).norm();
  const double length = arc.back();
  auto outward = [&](std::size_t k) {
    const Vec2 d = (seam[k + 1] - seam[k]).normalized();
    return Vec2(d.y(), -d.x());
  };
  Polygon offset(n);
  for (std::size_t k = 0; k < n; ++k) {
    Vec2 m = outward(k == 0 ? 0 : k - 1);
    if (k > 0 && k + 1 < n) {
      const Vec2 a = outward(k - 1), b = outward(k);
      if ((a + b).norm() > 1e-6) m = (a + b).normalized() / std::max((a + b).normalized().dot(a), 0.25);
    }
    offset[k] = seam[k] + depth * m;
  }
  auto at = [&](double s) {
    std::size_t k = 0;
    while (k + 2 < n && arc[k + 1] < s) ++k;
    const double t = (s - arc[k]) / (arc[k + 1] - arc[k]);
    return Vec2(offset[k] + t * (offset[k + 1] - offset[k]));
  };
  const double chamfer = std::min(depth, 0.4 * length);
  Polygon tab{seam.front(), at(chamfer)};
  for (std::size_t k = 1; k + 1 < n; ++k)
    if (arc[k] > chamfer && arc[k] < length - chamfer) tab.push_back(offset[k]);
  tab.push_back(at(length - chamfer));
  for (std::size_t k = n; k-- > 1;) tab.push_back(seam[k]);
  return tab;
}

// A piece in millimetres, in the plane of its flattening, with the motion that turns it long
// side horizontal and puts its footprint's (outline and tabs) bounding box at the origin.
struct Shape {
  Polygon outline;
  std::vector<std::array<Vec2, 2>> scores;
  std::vector<Polygon> tabs;
  std::vector<std::size_t> tab_seams;  // the seam each tab belongs to
  Rigid upright;
  double width = 0.0, height = 0.0;  // of the footprint, once upright
};

Shape make_shape(const BlueprintPiece& piece, double scale, const BlueprintOptions& options) {
  Shape shape;
  for (const Vec2& p : piece.outline) shape.outline.push_back(scale * p);
  for (const auto& s : piece.scores) shape.scores.push_back({scale * s[0], scale * s[1]});
  if (options.tabs) {
    for (std::size_t j = 0; j < piece.seams.size(); ++j) {
      if (!piece.seams[j].tab) continue;
      shape.tabs.push_back(make_tab(seam_points(shape.outline, piece.seams[j]), options.tab_mm));
      shape.tab_seams.push_back(j);
    }
  }
  Polygon footprint = shape.outline;
  for (const Polygon& tab : shape.tabs) footprint.insert(footprint.end(), tab.begin(), tab.end());
  std::vector<Kernel::Point_2> points, hull, rectangle;
  for (const Vec2& p : footprint) points.emplace_back(p.x(), p.y());
  CGAL::convex_hull_2(points.begin(), points.end(), std::back_inserter(hull));
  Vec2 axis(1.0, 0.0);
  if (hull.size() >= 3) {
    CGAL::min_rectangle_2(hull.begin(), hull.end(), std::back_inserter(rectangle));
    const Vec2 side(rectangle[1].x() - rectangle[0].x(), rectangle[1].y() - rectangle[0].y());
    if (side.norm() > 0.0) axis = side.normalized();
  }
  // Rotate the rectangle's side onto the x axis, and a quarter turn more if that side is short.
  Eigen::Matrix2d rotation;
  rotation << axis.x(), axis.y(), -axis.y(), axis.x();
  for (int turn = 0; turn < 2; ++turn) {
    Vec2 low(1e300, 1e300), high(-1e300, -1e300);
    for (const Vec2& p : footprint) {
      low = low.cwiseMin(rotation * p);
      high = high.cwiseMax(rotation * p);
    }
    shape.upright = {rotation, -low};
    shape.width = high.x() - low.x();
    shape.height = high.y() - low.y();
    if (shape.width >= shape.height) break;
    Eigen::Matrix2d quarter;
    quarter << 0.0, -1.0, 1.0, 0.0;
    rotation = quarter * rotation;
  }
  return shape;
}

struct Area {
  double width, height;
};

bool fits(double width, double height, const Area& area) {
  return width <= area.width + kEps && height <= area.height + kEps;
}

bool fits_some_way(const Shape& shape, const Area& area) {
  return fits(shape.width, shape.height, area) || fits(shape.height, shape.width, area);
}

[[noreturn]] void throw_too_large(const BlueprintPiece& piece, const Shape& shape, double scale,
                                  const BlueprintOptions& options, const Area& area) {
  throw fabcore::InputError("blueprint: piece " + std::to_string(piece.id) + " is " + mm(shape.width) + " x " +
                            mm(shape.height) + " mm (tabs included) at " + format("%.6g", scale) +
                            " mm per unit, larger than the " + mm(area.width) + " x " + mm(area.height) +
                            " mm printable area of a " + mm(options.page.width_mm) + " x " +
                            mm(options.page.height_mm) + " mm page with " + mm(options.margin_mm) +
                            " mm margins; choose a larger --page, a smaller --size, or a smaller --scale");
}

// The largest scale at which the piece fits on the printable area, by bisection: the tabs keep
// their depth in millimetres, so the footprint is not simply proportional to the scale.
double largest_scale(const BlueprintPiece& piece, const BlueprintOptions& options, const Area& area) {
  Vec2 low = piece.outline[0], high = piece.outline[0];
  for (const Vec2& p : piece.outline) {
    low = low.cwiseMin(p);
    high = high.cwiseMax(p);
  }
  // Beyond this the outline's diameter alone is longer than the printable area's diagonal.
  double hi = std::hypot(area.width, area.height) / (high - low).maxCoeff();
  double lo = hi * 1e-9;
  const Shape smallest = make_shape(piece, lo, options);
  if (!fits_some_way(smallest, area)) throw_too_large(piece, smallest, lo, options, area);
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (fits_some_way(make_shape(piece, mid, options), area) ? lo : hi) = mid;
  }
  return lo;
}

double round_down_3_digits(double value) {
  const int exponent = static_cast<int>(std::floor(std::log10(value))) - 2;
  const double unit = std::pow(10.0, std::abs(exponent));
  // Dividing by an exact power of ten, not multiplying by its inexact inverse, prints cleanly.
  return exponent < 0 ? std::floor(value * unit) / unit : std::floor(value / unit) * unit;
}

void validate(const BlueprintOptions& options) {
  auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  auto non_negative = [](double v) { return std::isfinite(v) && v >= 0.0; };
  if (!positive(options.page.width_mm) || !positive(options.page.height_mm))
    throw fabcore::InputError("blueprint: the page size must be positive");
  if (!non_negative(options.margin_mm) || !non_negative(options.spacing_mm) || !non_negative(options.scale) ||
      !non_negative(options.size_mm) || !non_negative(options.object_extent))
    throw fabcore::InputError("blueprint: margin, spacing, scale and sizes must be finite and not negative");
  if (2.0 * options.margin_mm >= std::min(options.page.width_mm, options.page.height_mm))
    throw fabcore::InputError("blueprint: margins of " + mm(options.margin_mm) + " mm leave nothing of a " +
                              mm(options.page.width_mm) + " x " + mm(options.page.height_mm) + " mm page");
  if ((options.tabs && !positive(options.tab_mm)) || !positive(options.label_mm))
    throw fabcore::InputError("blueprint: the tab depth and the label height must be positive");
}

void validate(const BlueprintPiece& piece) {
  const std::string name = "blueprint: piece " + std::to_string(piece.id);
  const std::size_t n = piece.outline.size();
  if (n < 3) throw fabcore::InputError(name + " has an outline of fewer than 3 points");
  for (std::size_t i = 0; i < n; ++i) {
    if (!piece.outline[i].allFinite()) throw fabcore::InputError(name + " has a point that is not a number");
    if (piece.outline[i] == piece.outline[(i + 1) % n])
      throw fabcore::InputError(name + " repeats outline point " + std::to_string(i));
  }
  if (!(signed_area(piece.outline) > 0.0))
    throw fabcore::InputError(name + " is not counter-clockwise (its signed area is not positive)");
  for (const auto& s : piece.scores)
    if (!s[0].allFinite() || !s[1].allFinite())
      throw fabcore::InputError(name + " has a score line that is not a number");
  for (const BlueprintSeam& seam : piece.seams)
    if (seam.first >= n || seam.last >= n || seam.first == seam.last)
      throw fabcore::InputError(name + " has seam \"" + seam.label + "\" from " + std::to_string(seam.first) + " to " +
                                std::to_string(seam.last) + ", not two different points of its " + std::to_string(n) +
                                "-point outline");
}

// Where each piece's footprint box goes: page and lower-left corner, y up from the page bottom.
struct Placement {
  std::size_t page = 0;
  Vec2 corner = Vec2::Zero();
};

// Shelf packing: tallest first, each into the first shelf of the first page with room, else a
// new shelf below the last, else a new page. Shelves run down from the top of the page.
std::vector<Placement> pack(const std::vector<Vec2>& sizes, const BlueprintOptions& options, std::size_t& pages) {
  struct Shelf {
    double top, height, used;
  };
  struct Page {
    std::vector<Shelf> shelves;
    double free_top;
  };
  const double m = options.margin_mm, gap = options.spacing_mm;
  const double printable_width = options.page.width_mm - 2.0 * m;
  std::vector<std::size_t> order(sizes.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return sizes[a].y() != sizes[b].y() ? sizes[a].y() > sizes[b].y() : sizes[a].x() > sizes[b].x();
  });
  std::vector<Page> open;
  std::vector<Placement> placements(sizes.size());
  for (std::size_t i : order) {
    const double w = sizes[i].x(), h = sizes[i].y();
    bool placed = false;
    for (std::size_t p = 0; p <= open.size() && !placed; ++p) {
      if (p == open.size()) open.push_back({{}, options.page.height_mm - m});
      Page& page = open[p];
      for (Shelf& shelf : page.shelves) {
        if (h <= shelf.height + kEps && shelf.used + w <= printable_width + kEps) {
          placements[i] = {p, Vec2(m + shelf.used, shelf.top - h)};
          shelf.used += w + gap;
          placed = true;
          break;
        }
      }
      if (!placed && page.free_top - h >= m - kEps) {
        page.shelves.push_back({page.free_top, h, w + gap});
        placements[i] = {p, Vec2(m, page.free_top - h)};
        page.free_top -= h + gap;
        placed = true;
      }
    }
  }
  pages = std::max<std::size_t>(open.size(), 1);
  return placements;
}

struct Layers {
  std::string cut, score, labels;
};

// Draws a piece whose shape-frame points go to `place` (millimetres, y up) on a drawing
// `height` tall: SVG's y axis points down, so y is flipped on the way out.
void draw_piece(const BlueprintPiece& piece, const Shape& shape, const Rigid& place, double height,
                const BlueprintOptions& options, Layers& layers) {
  auto xy = [&](const Vec2& p) {
    const Vec2 q = place(p);
    return num(q.x()) + "," + num(height - q.y());
  };
  auto path = [&](const Polygon& polygon, bool closed) {
    std::string d;
    for (std::size_t k = 0; k < polygon.size(); ++k) d += (k == 0 ? "M " : " L ") + xy(polygon[k]);
    return closed ? d + " Z" : d;
  };
  const std::string id = "piece_" + std::to_string(piece.id);
  const std::string red = "\" fill=\"none\" stroke=\"#ff0000\" stroke-width=\"0.1\"/>\n";
  layers.cut += "<path id=\"" + id + "\" class=\"outline\" d=\"" + path(shape.outline, true) + red;
  for (std::size_t t = 0; t < shape.tabs.size(); ++t)
    layers.cut += "<path id=\"" + id + "_tab_" + std::to_string(shape.tab_seams[t]) + "\" class=\"tab\" d=\"" +
                  path(shape.tabs[t], true) + red;
  for (std::size_t s = 0; s < shape.scores.size(); ++s)
    layers.score += "<path id=\"" + id + "_score_" + std::to_string(s) + "\" class=\"score\" d=\"" +
                    path({shape.scores[s][0], shape.scores[s][1]}, false) +
                    "\" fill=\"none\" stroke=\"#0000ff\" stroke-width=\"0.1\" stroke-dasharray=\"1,1\"/>\n";
  auto text = [&](const std::string& name, const std::string& kind, const Vec2& at, double size, double degrees,
                  const std::string& body) {
    const Vec2 q = place(at);
    const std::string x = num(q.x()), y = num(height - q.y());
    const std::string angle = num(degrees);
    const std::string turn = angle != "0" ? " transform=\"rotate(" + angle + " " + x + " " + y + ")\"" : "";
    layers.labels += "<text id=\"" + name + "\" class=\"" + kind + "\" x=\"" + x + "\" y=\"" + y + "\" font-size=\"" +
                     num(size) + "\"" + turn + ">" + xml_escape(body) + "</text>\n";
  };
  text(id + "_number", "patch", interior_point(shape.outline), 2.0 * options.label_mm, 0.0, std::to_string(piece.id));
  for (std::size_t j = 0; j < piece.seams.size(); ++j) {
    if (piece.seams[j].label.empty()) continue;
    // The seam's middle by arc length, and its direction there.
    const Polygon points = seam_points(shape.outline, piece.seams[j]);
    double length = 0.0;
    for (std::size_t k = 1; k < points.size(); ++k) length += (points[k] - points[k - 1]).norm();
    double walked = 0.0;
    Vec2 middle = points[0], along(1.0, 0.0);
    for (std::size_t k = 1; k < points.size(); ++k) {
      const double edge = (points[k] - points[k - 1]).norm();
      if (walked + edge >= 0.5 * length) {
        along = (points[k] - points[k - 1]) / edge;
        middle = points[k - 1] + (0.5 * length - walked) * along;
        break;
      }
      walked += edge;
    }
    // A little inside (to the left of a counter-clockwise outline), turned to read along the seam.
    const Vec2 at = middle + 0.8 * options.label_mm * Vec2(-along.y(), along.x());
    const Vec2 on_page = place.rotation * along;
    double degrees = std::atan2(-on_page.y(), on_page.x()) * 180.0 / fabcore::pi;
    if (degrees > 90.0) degrees -= 180.0;
    if (degrees <= -90.0) degrees += 180.0;
    text(id + "_seam_" + std::to_string(j), "seam", at, options.label_mm, degrees, piece.seams[j].label);
  }
}

std::string layer(const std::string& name, const std::string& body, const std::string& style = "") {
  return "<g inkscape:groupmode=\"layer\" inkscape:label=\"" + name + "\" id=\"" + name + "\"" + style + ">\n" +
         body + "</g>\n";
}

std::string document(double width, double height, const std::string& pages, const Layers& layers) {
  std::string svg = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
                    "<svg xmlns=\"http://www.w3.org/2000/svg\" "
                    "xmlns:inkscape=\"http://www.inkscape.org/namespaces/inkscape\" width=\"" +
                    num(width) + "mm\" height=\"" + num(height) + "mm\" viewBox=\"0 0 " + num(width) + " " +
                    num(height) + "\">\n";
  if (!pages.empty()) svg += layer("pages", pages);
  svg += layer("cut", layers.cut) + layer("score", layers.score);
  svg += layer("labels", layers.labels,
               " font-family=\"sans-serif\" fill=\"#000000\" text-anchor=\"middle\" dominant-baseline=\"central\"");
  return svg + "</svg>\n";
}

}  // namespace

Blueprint make_blueprint(const std::vector<BlueprintPiece>& pieces, const BlueprintOptions& options) {
  validate(options);
  for (const BlueprintPiece& piece : pieces) validate(piece);
  const Area area{options.page.width_mm - 2.0 * options.margin_mm, options.page.height_mm - 2.0 * options.margin_mm};

  Blueprint result;
  double scale = options.scale;
  if (!(scale > 0.0) && options.size_mm > 0.0 && options.object_extent > 0.0)
    scale = options.size_mm / options.object_extent;
  if (!(scale > 0.0) && !pieces.empty()) {
    scale = 1e300;
    for (const BlueprintPiece& piece : pieces) scale = std::min(scale, largest_scale(piece, options, area));
    scale = round_down_3_digits(scale);
    // Bisection assumes the fit only fails above one scale; step down should a piece disagree.
    auto all_fit = [&](double s) {
      return std::all_of(pieces.begin(), pieces.end(), [&](const BlueprintPiece& piece) {
        return fits_some_way(make_shape(piece, s, options), area);
      });
    };
    for (int step = 0; step < 100 && !all_fit(scale); ++step) scale = round_down_3_digits(scale * 0.999);
  }
  if (!(scale > 0.0)) scale = 1.0;  // no pieces: any scale will do
  result.scale = scale;

  // Each piece upright, or a quarter turn more when only that way fits the page.
  std::vector<Shape> shapes;
  std::vector<Rigid> turns(pieces.size());
  std::vector<Vec2> sizes;
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    shapes.push_back(make_shape(pieces[i], scale, options));
    const Shape& shape = shapes.back();
    if (fits(shape.width, shape.height, area)) {
      sizes.emplace_back(shape.width, shape.height);
    } else if (fits(shape.height, shape.width, area)) {
      turns[i].rotation << 0.0, -1.0, 1.0, 0.0;
      turns[i].shift = Vec2(shape.height, 0.0);
      sizes.emplace_back(shape.height, shape.width);
    } else {
      throw_too_large(pieces[i], shape, scale, options, area);
    }
  }
  const std::vector<Placement> placements = pack(sizes, options, result.pages);

  const double page_w = options.page.width_mm, page_h = options.page.height_mm;
  std::string frames;
  for (std::size_t p = 0; p < result.pages; ++p)
    frames += "<rect id=\"page_" + std::to_string(p + 1) + "\" x=\"" + num(p * (page_w + kPageGap)) +
              "\" y=\"0\" width=\"" + num(page_w) + "\" height=\"" + num(page_h) +
              "\" fill=\"none\" stroke=\"#808080\" stroke-width=\"0.2\"/>\n";
  Layers layers;
  // The title block, in the bottom margin of page 1.
  std::string title = "scale " + format("%.6g", scale) + " mm per unit";
  if (options.object_extent > 0.0) {
    title += "; object " + mm(options.object_extent * scale) + " mm across";
  } else if (!shapes.empty()) {
    const auto largest = std::max_element(shapes.begin(), shapes.end(), [](const Shape& a, const Shape& b) {
      return a.width * a.height < b.width * b.height;
    });
    title += "; largest piece " + mm(largest->width) + " x " + mm(largest->height) + " mm";
  }
  title += "; " + std::to_string(result.pages) + (result.pages == 1 ? " page" : " pages");
  const double title_size =
      options.margin_mm > 0.0 ? std::min(options.label_mm, 0.6 * options.margin_mm) : options.label_mm;
  layers.labels += "<text id=\"title\" class=\"title\" x=\"" + num(options.margin_mm) + "\" y=\"" +
                   num(page_h - 0.5 * options.margin_mm) + "\" font-size=\"" + num(title_size) +
                   "\" text-anchor=\"start\">" + xml_escape(title) + "</text>\n";
  for (std::size_t i = 0; i < pieces.size(); ++i) {
    Rigid onto_page;
    onto_page.shift = placements[i].corner + Vec2(placements[i].page * (page_w + kPageGap), 0.0);
    draw_piece(pieces[i], shapes[i], followed_by(followed_by(shapes[i].upright, turns[i]), onto_page), page_h, options,
               layers);
  }
  const double total_w = result.pages * page_w + (result.pages - 1) * kPageGap;
  result.svg = document(total_w, page_h, frames, layers);

  for (std::size_t i = 0; i < pieces.size(); ++i) {
    Layers alone;
    Rigid margin;
    margin.shift = Vec2(kPieceMargin, kPieceMargin);
    const double w = shapes[i].width + 2.0 * kPieceMargin, h = shapes[i].height + 2.0 * kPieceMargin;
    draw_piece(pieces[i], shapes[i], followed_by(shapes[i].upright, margin), h, options, alone);
    result.pieces.push_back(document(w, h, "", alone));
  }
  return result;
}

}  // namespace devfab
