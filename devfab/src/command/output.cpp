// Text of the files `devfab field` writes (see output.h).
#include "devfab/output.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

namespace devfab {
namespace {

std::string number(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.9g", value);
  return buffer;
}

std::string pixel(double value) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.1f", value);
  return buffer;
}

// Orthographic camera looking along the view direction, z up on the screen, framing the
// given points in `width` pixels.
class Camera {
public:
  static constexpr double margin = 20.0;

  Camera(const Eigen::Vector3d& view_direction, const std::vector<Eigen::Vector3d>& points, int width)
      : view_(view_direction.normalized()) {
    right_ = view_.cross(Eigen::Vector3d::UnitZ());
    if (right_.norm() < 1e-6) right_ = Eigen::Vector3d::UnitX();
    right_.normalize();
    up_ = right_.cross(view_).normalized();
    low_ = Eigen::Vector2d(1e300, 1e300);
    Eigen::Vector2d high(-1e300, -1e300);
    for (const auto& p : points) {
      low_ = low_.cwiseMin(screen(p));
      high = high.cwiseMax(screen(p));
    }
    const double extent = std::max(high.x() - low_.x(), 1e-300);
    scale_ = (width - 2 * margin) / extent;
    // Room below the picture for the caption.
    height_ = static_cast<int>(std::ceil((high.y() - low_.y()) * scale_ + 2 * margin + 40));
  }

  const Eigen::Vector3d& view() const { return view_; }
  int height() const { return height_; }
  Eigen::Vector2d to_pixels(const Eigen::Vector3d& p) const {
    const Eigen::Vector2d s = screen(p);
    return Eigen::Vector2d(margin + (s.x() - low_.x()) * scale_, margin + (s.y() - low_.y()) * scale_);
  }

private:
  Eigen::Vector2d screen(const Eigen::Vector3d& p) const { return Eigen::Vector2d(p.dot(right_), -p.dot(up_)); }

  Eigen::Vector3d view_, right_, up_;
  Eigen::Vector2d low_;
  double scale_ = 1.0;
  int height_ = 0;
};

// An element of the picture at its depth along the view.
struct Item {
  double depth;
  std::string text;
};

// Shaded faces (unless there are too many) and a field cross on every stride-th face that
// faces the camera, about maximum_crosses of them.
std::vector<Item> face_items(const TriangleSurface& surface, const CrossField& field, const Camera& camera,
                             const PictureOptions& options) {
  double area = 0.0;
  for (Index f = 0; f < surface.num_faces(); ++f) area += surface.face_area(f);
  const std::size_t face_count = surface.num_faces();
  const std::size_t crosses = std::min(options.maximum_crosses, face_count);
  const std::size_t stride = std::max<std::size_t>(1, face_count / std::max<std::size_t>(crosses, 1));
  const double arm = 0.3 * std::sqrt(area / std::max<double>(static_cast<double>(crosses), 1.0));
  const bool shade = face_count <= options.maximum_faces;
  const Eigen::Vector3d& view = camera.view();

  std::vector<Item> items;
  for (Index f = 0; f < face_count; ++f) {
    const Eigen::Vector3d& n = field.face_normal[f];
    const double facing = -n.dot(view);
    const bool sampled = f % stride == 0;
    if (!shade && (!sampled || facing <= 0.0)) continue;
    const Eigen::Vector3d c = surface.face_centroid(f);
    std::string text;
    if (shade) {
      const int grey = static_cast<int>(90 + 150 * std::abs(facing));
      const auto& t = surface.triangles[f];
      text += "<polygon points=\"";
      for (int i = 0; i < 3; ++i) {
        const Eigen::Vector2d q = camera.to_pixels(surface.positions[t[i]]);
        text += pixel(q.x()) + "," + pixel(q.y()) + (i < 2 ? " " : "");
      }
      char fill[64];
      std::snprintf(fill, sizeof fill, "\" fill=\"rgb(%d,%d,%d)\" stroke=\"none\"/>\n", grey, grey, grey + (grey < 245 ? 10 : 0));
      text += fill;
    }
    if (sampled && facing > 0.0) {
      const Eigen::Vector3d d = field.face_direction[f];
      const Eigen::Vector3d q = n.cross(d);
      const Eigen::Vector2d a = camera.to_pixels(c - arm * d), b = camera.to_pixels(c + arm * d);
      const Eigen::Vector2d e = camera.to_pixels(c - arm * q), g = camera.to_pixels(c + arm * q);
      text += "<path d=\"M" + pixel(a.x()) + " " + pixel(a.y()) + "L" + pixel(b.x()) + " " + pixel(b.y()) + "M" +
              pixel(e.x()) + " " + pixel(e.y()) + "L" + pixel(g.x()) + " " + pixel(g.y()) +
              "\" stroke=\"#8b1a1a\" stroke-width=\"1.2\"/>\n";
    }
    if (!text.empty()) items.push_back({c.dot(view), std::move(text)});
  }
  return items;
}

// A dot per singularity on the side facing the camera, drawn just in front of its faces.
void add_singularity_items(const TriangleSurface& surface, const CrossField& field, const Camera& camera,
                           std::vector<Item>& items) {
  for (const Singularity& s : field.singularities) {
    const Eigen::Vector3d& p = surface.positions[s.vertex];
    if (field.vertex_normal[s.vertex].dot(camera.view()) > 0.0) continue;
    const Eigen::Vector2d q = camera.to_pixels(p);
    const char* colour = s.index > 0 ? "#1f5fd1" : "#e07b00";
    items.push_back({p.dot(camera.view()) - 1e-9, "<circle cx=\"" + pixel(q.x()) + "\" cy=\"" + pixel(q.y()) +
                                                        "\" r=\"5\" fill=\"" + colour + "\" stroke=\"black\"/>\n"});
  }
}

}  // namespace

std::string cross_field_csv(const TriangleSurface& surface, const Curvature& curvature, const CrossField& field) {
  std::string out = "face,cx,cy,cz,dx,dy,dz,anisotropy\n";
  out.reserve(out.size() + surface.num_faces() * 90);
  for (Index f = 0; f < surface.num_faces(); ++f) {
    const Eigen::Vector3d c = surface.face_centroid(f);
    const Eigen::Vector3d& d = field.face_direction[f];
    out += std::to_string(f) + "," + number(c.x()) + "," + number(c.y()) + "," + number(c.z()) + "," + number(d.x()) +
           "," + number(d.y()) + "," + number(d.z()) + "," + number(curvature.face_anisotropy[f]) + "\n";
  }
  return out;
}

std::string singularities_csv(const TriangleSurface& surface, const CrossField& field) {
  std::string out = "vertex,x,y,z,index\n";
  for (const Singularity& s : field.singularities) {
    const Eigen::Vector3d& p = surface.positions[s.vertex];
    out += std::to_string(s.vertex) + "," + number(p.x()) + "," + number(p.y()) + "," + number(p.z()) + "," +
           std::to_string(s.index) + "\n";
  }
  return out;
}

std::string polylines_obj(const std::vector<Polyline>& polylines) {
  std::string out = "# traced field-aligned paths, one polyline each\n";
  std::size_t base = 1;
  for (const Polyline& line : polylines) {
    for (const auto& p : line) out += "v " + number(p.x()) + " " + number(p.y()) + " " + number(p.z()) + "\n";
    if (line.size() >= 2) {
      out += "l";
      for (std::size_t i = 0; i < line.size(); ++i) out += " " + std::to_string(base + i);
      out += "\n";
    }
    base += line.size();
  }
  return out;
}

std::string field_svg(const TriangleSurface& surface, const CrossField& field, const std::vector<Polyline>& paths,
                      const PictureOptions& options) {
  const Camera camera(options.view_direction, surface.positions, options.width);
  std::vector<Item> items = face_items(surface, field, camera, options);
  add_singularity_items(surface, field, camera, items);
  // Far to near (painter's algorithm).
  std::stable_sort(items.begin(), items.end(), [](const Item& a, const Item& b) { return a.depth > b.depth; });

  // The paths over everything, then the caption.
  const int height = camera.height();
  std::ostringstream out;
  out << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << options.width << "\" height=\"" << height
      << "\" viewBox=\"0 0 " << options.width << " " << height << "\">\n";
  out << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  for (const Item& item : items) out << item.text;
  for (const Polyline& line : paths) {
    if (line.size() < 2) continue;
    out << "<polyline fill=\"none\" stroke=\"#1a9e3a\" stroke-opacity=\"0.7\" stroke-width=\"1.5\" points=\"";
    for (const auto& p : line) {
      const Eigen::Vector2d q = camera.to_pixels(p);
      out << pixel(q.x()) << "," << pixel(q.y()) << " ";
    }
    out << "\"/>\n";
  }
  out << "<text x=\"" << Camera::margin << "\" y=\"" << height - 12 << "\" font-family=\"sans-serif\" font-size=\"14\">"
      << "cross-field (red crosses), singularities +1/4 blue, -1/4 orange, paths green; " << surface.num_faces()
      << " faces, " << field.singularities.size() << " singularities</text>\n";
  out << "</svg>\n";
  return out.str();
}

std::string strips_preview_svg(const StripSet& strips, const PictureOptions& options) {
  const Camera camera(options.view_direction,
                      strips.points.empty() ? std::vector<Eigen::Vector3d>{Eigen::Vector3d::Zero()} : strips.points,
                      options.width);
  std::vector<Item> items;
  for (std::size_t k = 0; k < strips.strips.size(); ++k) {
    const Strip& strip = strips.strips[k];
    // Hues a golden angle apart, so that neighbouring strip numbers differ in colour.
    const double hue = std::fmod(0.618033988749895 * static_cast<double>(k), 1.0);
    for (const auto& t : strip.triangles) {
      const Eigen::Vector3d& a = strips.points[strip.points[t[0]]];
      const Eigen::Vector3d& b = strips.points[strip.points[t[1]]];
      const Eigen::Vector3d& c = strips.points[strip.points[t[2]]];
      const Eigen::Vector3d n = (b - a).cross(c - a);
      if (!(n.norm() > 0.0)) continue;
      const double light = 0.45 + 0.55 * std::abs(n.normalized().dot(camera.view()));
      // HSV (hue, 0.55, light) to RGB.
      const double h = hue * 6.0, f = h - std::floor(h), v = light, p = v * 0.45, q = v * (1.0 - 0.55 * f),
                   u = v * (1.0 - 0.55 * (1.0 - f));
      double rgb[3];
      switch (static_cast<int>(h) % 6) {
        case 0: rgb[0] = v; rgb[1] = u; rgb[2] = p; break;
        case 1: rgb[0] = q; rgb[1] = v; rgb[2] = p; break;
        case 2: rgb[0] = p; rgb[1] = v; rgb[2] = u; break;
        case 3: rgb[0] = p; rgb[1] = q; rgb[2] = v; break;
        case 4: rgb[0] = u; rgb[1] = p; rgb[2] = v; break;
        default: rgb[0] = v; rgb[1] = p; rgb[2] = q; break;
      }
      std::string text = "<polygon points=\"";
      for (const Eigen::Vector3d* corner : {&a, &b, &c}) {
        const Eigen::Vector2d s = camera.to_pixels(*corner);
        text += pixel(s.x()) + "," + pixel(s.y()) + (corner != &c ? " " : "");
      }
      char fill[96];
      std::snprintf(fill, sizeof fill, "\" fill=\"rgb(%d,%d,%d)\" stroke=\"#333\" stroke-width=\"0.3\"/>\n",
                    static_cast<int>(255 * rgb[0]), static_cast<int>(255 * rgb[1]), static_cast<int>(255 * rgb[2]));
      text += fill;
      items.push_back({(a + b + c).dot(camera.view()) / 3.0, std::move(text)});
    }
  }
  // Far to near (painter's algorithm).
  std::stable_sort(items.begin(), items.end(), [](const Item& x, const Item& y) { return x.depth > y.depth; });
  std::string out = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + std::to_string(options.width) +
                    "\" height=\"" + std::to_string(camera.height()) + "\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  for (const Item& item : items) out += item.text;
  out += "<text x=\"20\" y=\"" + std::to_string(camera.height() - 15) + "\" font-family=\"sans-serif\" font-size=\"14\">" +
         std::to_string(strips.strips.size()) + " strips</text>\n</svg>\n";
  return out;
}

std::string sweep_svg(const std::vector<SweepRow>& rows) {
  const double width = 700.0, panel = 260.0, left = 70.0, right = 80.0, top = 30.0, gap = 70.0;
  double seconds = 0.0, error = 0.0, patches = 0.0;
  for (const SweepRow& row : rows) {
    seconds = std::max(seconds, row.seconds);
    error = std::max({error, row.emax, row.status == "ok" ? row.hausdorff_max : 0.0});
    if (row.status == "ok") patches = std::max(patches, static_cast<double>(row.patches));
  }
  seconds = seconds > 0.0 ? 1.1 * seconds : 1.0;
  error = error > 0.0 ? 1.1 * error : 1.0;
  patches = patches > 0.0 ? 1.1 * patches : 1.0;
  const double height = top + 2.0 * panel + gap + 50.0;
  auto x = [&](double s) { return left + (width - left - right) * s / seconds; };
  auto text = [](double px, double py, const std::string& body, const char* anchor = "start") {
    return "<text x=\"" + pixel(px) + "\" y=\"" + pixel(py) + "\" font-family=\"sans-serif\" font-size=\"12\" text-anchor=\"" +
           anchor + "\">" + body + "</text>\n";
  };
  auto format_number = [](double v) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.3g", v);
    return std::string(buffer);
  };
  std::string out = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" + pixel(width) + "\" height=\"" + pixel(height) +
                    "\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  for (int p = 0; p < 2; ++p) {
    const double y0 = top + p * (panel + gap), y1 = y0 + panel;
    const double range = p == 0 ? error : patches;
    auto y = [&](double v) { return y1 - panel * v / range; };
    out += "<rect x=\"" + pixel(left) + "\" y=\"" + pixel(y0) + "\" width=\"" + pixel(width - left - right) + "\" height=\"" +
           pixel(panel) + "\" fill=\"none\" stroke=\"black\"/>\n";
    for (int k = 0; k <= 4; ++k) {
      const double v = range * k / 4.0, s = seconds * k / 4.0;
      out += text(left - 6, y(v) + 4, format_number(v), "end");
      out += text(x(s), y1 + 16, format_number(s), "middle");
    }
    out += text(left, y0 - 8, p == 0 ? "Hausdorff distance (fraction of the diagonal; open: emax)" : "patches");
    out += text(0.5 * (left + width - right), y1 + 34, "seconds", "middle");
    std::string line;
    for (const SweepRow& row : rows) {
      if (row.status != "ok") {
        out += text(x(row.seconds), y1 - 6, "refused at emax " + format_number(row.emax), "middle");
        continue;
      }
      const double v = p == 0 ? row.hausdorff_max : static_cast<double>(row.patches);
      line += (line.empty() ? "M" : " L") + pixel(x(row.seconds)) + " " + pixel(y(v));
      out += "<circle cx=\"" + pixel(x(row.seconds)) + "\" cy=\"" + pixel(y(v)) + "\" r=\"4\" fill=\"#1f5fd1\"/>\n";
      if (p == 0)
        out += "<circle cx=\"" + pixel(x(row.seconds)) + "\" cy=\"" + pixel(y(row.emax)) +
               "\" r=\"4\" fill=\"none\" stroke=\"#c03030\"/>\n";
      out += text(x(row.seconds) + 7, y(v) - 6, "emax " + format_number(row.emax));
    }
    if (!line.empty()) out += "<path d=\"" + line + "\" fill=\"none\" stroke=\"#1f5fd1\"/>\n";
  }
  return out + "</svg>\n";
}

}  // namespace devfab
