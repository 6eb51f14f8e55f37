// The run's pictures (output.h): metrics.svg, the morphology and volume against time, and
// silhouettes.svg, a time-lapse strip of the doublet's silhouettes. Plain SVG 1.1 that a
// browser opens and rsvg-convert renders.
#include "biofab/output.h"

#include "output/text_format.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <optional>

namespace biofab {

namespace {

std::string fixed(double x, int digits = 2) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, x);
  return buffer;
}

std::string short_number(double x) {
  char buffer[48];
  std::snprintf(buffer, sizeof buffer, "%.4g", x);
  return buffer;
}

// One series of a panel: a value per row where it has one.
struct Series {
  std::string label;
  std::function<std::optional<double>(const MetricsRow&)> value;
  bool dashed = false;
};

// A panel of `series` against time at (x, y), w x h pixels: axes, ticks at the ends, polylines.
std::string panel(const std::vector<MetricsRow>& rows, const std::string& title, const std::vector<Series>& series,
                  double x, double y, double w, double h) {
  double t0 = std::numeric_limits<double>::infinity(), t1 = -t0, v0 = t0, v1 = -t0;
  for (const MetricsRow& row : rows)
    for (const Series& s : series)
      if (const std::optional<double> v = s.value(row); v && std::isfinite(*v)) {
        t0 = std::min(t0, row.time);
        t1 = std::max(t1, row.time);
        v0 = std::min(v0, *v);
        v1 = std::max(v1, *v);
      }
  std::string svg = "<g>\n<text x=\"" + fixed(x) + "\" y=\"" + fixed(y - 8) + "\" font-size=\"13\">" + detail::xml_escaped(title) +
                    "</text>\n<rect x=\"" + fixed(x) + "\" y=\"" + fixed(y) + "\" width=\"" + fixed(w) + "\" height=\"" +
                    fixed(h) + "\" fill=\"none\" stroke=\"#888\"/>\n";
  if (!(t1 >= t0) || !(v1 >= v0)) return svg + "<text x=\"" + fixed(x + 10) + "\" y=\"" + fixed(y + h / 2) +
                                          "\" font-size=\"11\">no values</text>\n</g>\n";
  if (t1 == t0) t1 = t0 + 1.0;
  if (v1 - v0 < 1e-12 * std::max(1.0, std::abs(v1))) {
    v0 -= 0.5 * std::max(1e-12, std::abs(v0) * 0.01);
    v1 += 0.5 * std::max(1e-12, std::abs(v1) * 0.01);
  }
  const double pad = 0.05 * (v1 - v0);
  v0 -= pad;
  v1 += pad;
  auto px = [&](double t) { return x + (t - t0) / (t1 - t0) * w; };
  auto py = [&](double v) { return y + h - (v - v0) / (v1 - v0) * h; };
  svg += "<text x=\"" + fixed(x - 4) + "\" y=\"" + fixed(y + 10) + "\" font-size=\"10\" text-anchor=\"end\">" +
         short_number(v1) + "</text>\n<text x=\"" + fixed(x - 4) + "\" y=\"" + fixed(y + h) +
         "\" font-size=\"10\" text-anchor=\"end\">" + short_number(v0) + "</text>\n<text x=\"" + fixed(x) + "\" y=\"" +
         fixed(y + h + 14) + "\" font-size=\"10\">" + short_number(t0) + "</text>\n<text x=\"" + fixed(x + w) +
         "\" y=\"" + fixed(y + h + 14) + "\" font-size=\"10\" text-anchor=\"end\">time " + short_number(t1) + "</text>\n";
  const char* colours[] = {"#1f5fa8", "#c0392b", "#2e8b57", "#8e44ad"};
  for (std::size_t k = 0; k < series.size(); ++k) {
    std::string points;
    for (const MetricsRow& row : rows)
      if (const std::optional<double> v = series[k].value(row); v && std::isfinite(*v))
        points += fixed(px(row.time)) + "," + fixed(py(*v)) + " ";
    if (points.empty()) continue;
    const char* colour = colours[k % 4];
    svg += std::string("<polyline fill=\"none\" stroke=\"") + colour + "\" stroke-width=\"1.5\"" +
           (series[k].dashed ? " stroke-dasharray=\"5,3\"" : "") + " points=\"" + points + "\"/>\n";
    svg += std::string("<text x=\"") + fixed(x + w - 4) + "\" y=\"" + fixed(y + 14 + 12.0 * static_cast<double>(k)) +
           "\" font-size=\"10\" text-anchor=\"end\" fill=\"" + colour + "\">" + detail::xml_escaped(series[k].label) + "</text>\n";
  }
  return svg + "</g>\n";
}

std::optional<double> doublet(const MetricsRow& row, double DoubletMorphology::*field) {
  if (row.pairs.empty()) return std::nullopt;
  return row.pairs.front().*field;
}

std::optional<double> surface_doublet_value(const MetricsRow& row, double DoubletMorphology::*field) {
  if (!row.surface || !row.surface->has_doublet) return std::nullopt;
  return row.surface->doublet.*field;
}

}  // namespace

std::string metrics_svg(const std::vector<MetricsRow>& rows, const std::string& title) {
  const bool surfaces = std::any_of(rows.begin(), rows.end(), [](const MetricsRow& r) { return r.surface.has_value(); });
  auto pair_series = [&](const std::string& name, double DoubletMorphology::*field) {
    std::vector<Series> list = {{name + " (particles)", [field](const MetricsRow& r) { return doublet(r, field); }, false}};
    if (surfaces)
      list.push_back({name + " (surface)", [field](const MetricsRow& r) { return surface_doublet_value(r, field); }, true});
    return list;
  };
  std::vector<std::pair<std::string, std::vector<Series>>> panels = {
      {"doublet length", pair_series("length", &DoubletMorphology::length)},
      {"doublet width", pair_series("width", &DoubletMorphology::width)},
      {"contact length", pair_series("contact", &DoubletMorphology::contact_length)},
      {"sin^2 theta", pair_series("sin^2 theta", &DoubletMorphology::sin2theta)}};
  std::vector<Series> volume = {{"particles", [](const MetricsRow& r) { return std::optional<double>(r.total_volume); }, false}};
  if (surfaces) {
    volume.push_back({"surface", [](const MetricsRow& r) {
                        return r.surface ? std::optional<double>(r.surface->volume) : std::nullopt;
                      }, true});
    panels.push_back({"surface area", {{"surface", [](const MetricsRow& r) {
                                          return r.surface ? std::optional<double>(r.surface->area) : std::nullopt;
                                        }, true}}});
  }
  panels.push_back({"volume", volume});
  const double w = 300, h = 150, gap_x = 90, gap_y = 70, left = 70, top = 60;
  const std::size_t per_row = 2, lines = (panels.size() + per_row - 1) / per_row;
  const double width = left + per_row * (w + gap_x), height = top + static_cast<double>(lines) * (h + gap_y);
  std::string svg = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" "
                    "width=\"" + fixed(width, 0) + "\" height=\"" + fixed(height, 0) + "\" viewBox=\"0 0 " +
                    fixed(width, 0) + " " + fixed(height, 0) + "\" font-family=\"sans-serif\">\n"
                    "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n<text x=\"" + fixed(left) +
                    "\" y=\"24\" font-size=\"15\">" + detail::xml_escaped(title) + "</text>\n";
  for (std::size_t k = 0; k < panels.size(); ++k) {
    const double x = left + static_cast<double>(k % per_row) * (w + gap_x);
    const double y = top + static_cast<double>(k / per_row) * (h + gap_y);
    svg += panel(rows, panels[k].first, panels[k].second, x, y, w, h);
  }
  return svg + "</svg>\n";
}

std::string silhouettes_svg(const std::vector<MetricsRow>& rows, std::size_t count, const std::string& length_unit) {
  std::vector<const MetricsRow*> frames;
  for (const MetricsRow& row : rows)
    if (row.surface && row.surface->has_doublet && !row.surface->silhouette.empty()) frames.push_back(&row);
  std::vector<const MetricsRow*> chosen;
  if (!frames.empty()) {
    const std::size_t n = std::min(count, frames.size());
    for (std::size_t k = 0; k < n; ++k)
      chosen.push_back(frames[n == 1 ? 0 : k * (frames.size() - 1) / (n - 1)]);
  }
  // One scale for every frame: the largest extent of any chosen silhouette.
  double reach = 0.0;
  for (const MetricsRow* row : chosen)
    for (const Eigen::Vector3d& c : row->surface->silhouette)
      reach = std::max({reach, std::abs(c.x()), std::abs(c.y()), std::abs(c.z())});
  const double cell = 220, scale = reach > 0.0 ? 0.45 * cell / reach : 1.0;
  const double width = std::max<double>(1, static_cast<double>(chosen.size())) * cell, height = cell + 60;
  std::string svg = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<svg xmlns=\"http://www.w3.org/2000/svg\" version=\"1.1\" "
                    "width=\"" + fixed(width, 0) + "\" height=\"" + fixed(height, 0) + "\" viewBox=\"0 0 " +
                    fixed(width, 0) + " " + fixed(height, 0) + "\" font-family=\"sans-serif\">\n"
                    "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  if (chosen.empty())
    svg += "<text x=\"10\" y=\"30\" font-size=\"13\">no doublet silhouettes (a single spheroid, or no surfaces)</text>\n";
  for (std::size_t k = 0; k < chosen.size(); ++k) {
    const double cx = (static_cast<double>(k) + 0.5) * cell, cy = 0.5 * cell + 10;
    const std::vector<Eigen::Vector3d>& columns = chosen[k]->surface->silhouette;
    std::string path;
    for (std::size_t c = 0; c < columns.size(); ++c)
      path += (c == 0 ? "M" : "L") + fixed(cx + scale * columns[c].x()) + "," + fixed(cy - scale * columns[c].z()) + " ";
    for (std::size_t c = columns.size(); c-- > 0;)
      path += "L" + fixed(cx + scale * columns[c].x()) + "," + fixed(cy - scale * columns[c].y()) + " ";
    svg += "<path d=\"" + path + "Z\" fill=\"#9bb7d4\" stroke=\"#1f5fa8\" stroke-width=\"1\"/>\n";
    svg += "<text x=\"" + fixed(cx) + "\" y=\"" + fixed(cell + 30) + "\" font-size=\"12\" text-anchor=\"middle\">frame " +
           std::to_string(chosen[k]->frame) + ", t = " + short_number(chosen[k]->time) + "</text>\n";
  }
  // A scale bar of one length unit (or the nearest power of ten that fits).
  if (reach > 0.0) {
    double bar = std::pow(10.0, std::floor(std::log10(reach)));
    svg += "<line x1=\"10\" y1=\"" + fixed(height - 12) + "\" x2=\"" + fixed(10 + scale * bar) + "\" y2=\"" +
           fixed(height - 12) + "\" stroke=\"black\" stroke-width=\"2\"/>\n<text x=\"" + fixed(14 + scale * bar) +
           "\" y=\"" + fixed(height - 8) + "\" font-size=\"11\">" + short_number(bar) + " " + detail::xml_escaped(length_unit) +
           "</text>\n";
  }
  return svg + "</svg>\n";
}

}  // namespace biofab
