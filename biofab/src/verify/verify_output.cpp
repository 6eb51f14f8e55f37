// Outputs of `biofab verify`: convergence.csv, the log-log plot of error against wall
// seconds as SVG, and the printed table with the observed order of convergence.
#include "biofab/verify.h"

#include "output/text_format.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

namespace biofab {

namespace {

std::string number(double value) {
  if (std::isnan(value)) return "nan";
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.10g", value);
  return buffer;
}

std::string fixed(const char* pattern, double value) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, pattern, value);
  return buffer;
}

// Decades [low, high] covering the positive values, at least one decade wide.
void decade_range(const std::vector<double>& values, int& low, int& high) {
  double smallest = 0.0, largest = 0.0;
  bool any = false;
  for (double v : values) {
    if (!(v > 0.0) || !std::isfinite(v)) continue;
    smallest = any ? std::min(smallest, v) : v;
    largest = any ? std::max(largest, v) : v;
    any = true;
  }
  if (!any) {
    low = -1;
    high = 0;
    return;
  }
  low = static_cast<int>(std::floor(std::log10(smallest)));
  high = static_cast<int>(std::ceil(std::log10(largest)));
  if (high <= low) high = low + 1;
}

std::string power_label(int exponent) {
  if (exponent >= -2 && exponent <= 3) return number(std::pow(10.0, exponent));
  return "1e" + std::to_string(exponent);
}

}  // namespace

double VerifyLevel::quantity(const std::string& name) const {
  for (const auto& [key, value] : quantities)
    if (key == name) return value;
  return std::nan("");
}

std::string convergence_csv(const VerifyResult& result) {
  std::ostringstream text;
  // The problem's own quantities (the same names at every level) follow the common columns.
  const std::vector<std::pair<std::string, double>> extra =
      result.levels.empty() ? std::vector<std::pair<std::string, double>>() : result.levels.front().quantities;
  text << "level,particles,dt,steps,seconds,error,reference,measured";
  for (const auto& quantity : extra) text << "," << quantity.first;
  text << "\n";
  for (const VerifyLevel& level : result.levels) {
    text << level.level << "," << level.particles << "," << number(level.dt) << "," << level.steps << ","
         << number(level.seconds) << "," << number(level.error) << "," << number(level.reference) << ","
         << number(level.measured);
    for (const auto& quantity : extra) text << "," << number(level.quantity(quantity.first));
    text << "\n";
  }
  return text.str();
}

std::string convergence_svg(const VerifyResult& result) {
  const double width = 640.0, height = 480.0;
  const double left = 90.0, right = 30.0, top = 50.0, bottom = 70.0;
  const double plot_width = width - left - right, plot_height = height - top - bottom;
  std::vector<double> seconds, errors;
  for (const VerifyLevel& level : result.levels) {
    seconds.push_back(level.seconds);
    errors.push_back(level.error);
  }
  int x_low = 0, x_high = 0, y_low = 0, y_high = 0;
  decade_range(seconds, x_low, x_high);
  decade_range(errors, y_low, y_high);
  auto x_of = [&](double value) {
    return left + (std::log10(value) - x_low) / (x_high - x_low) * plot_width;
  };
  auto y_of = [&](double value) {
    return top + (y_high - std::log10(value)) / (y_high - y_low) * plot_height;
  };

  std::ostringstream svg;
  svg << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
      << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
      << "\" viewBox=\"0 0 " << width << " " << height << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
      << "<rect x=\"0\" y=\"0\" width=\"" << width << "\" height=\"" << height << "\" fill=\"white\"/>\n"
      << "<text x=\"" << width / 2 << "\" y=\"24\" text-anchor=\"middle\" font-size=\"15\">biofab verify "
      << detail::xml_escaped(result.problem) << ": error against run time</text>\n";
  // Grid, ticks and tick labels at every decade (with 2 and 5 when an axis spans few decades).
  auto minor = [](int low, int high) { return high - low <= 2; };
  for (int e = x_low; e <= x_high; ++e) {
    for (int m : {1, 2, 5}) {
      if (m != 1 && (!minor(x_low, x_high) || e == x_high)) continue;
      const double value = m * std::pow(10.0, e);
      const double x = x_of(value);
      svg << "<line x1=\"" << x << "\" y1=\"" << top << "\" x2=\"" << x << "\" y2=\"" << top + plot_height
          << "\" stroke=\"#dddddd\"/>\n"
          << "<line x1=\"" << x << "\" y1=\"" << top + plot_height << "\" x2=\"" << x << "\" y2=\""
          << top + plot_height + 5 << "\" stroke=\"black\"/>\n"
          << "<text x=\"" << x << "\" y=\"" << top + plot_height + 19 << "\" text-anchor=\"middle\">"
          << (m == 1 ? power_label(e) : number(value)) << "</text>\n";
    }
  }
  for (int e = y_low; e <= y_high; ++e) {
    for (int m : {1, 2, 5}) {
      if (m != 1 && (!minor(y_low, y_high) || e == y_high)) continue;
      const double value = m * std::pow(10.0, e);
      const double y = y_of(value);
      svg << "<line x1=\"" << left << "\" y1=\"" << y << "\" x2=\"" << left + plot_width << "\" y2=\"" << y
          << "\" stroke=\"#dddddd\"/>\n"
          << "<line x1=\"" << left - 5 << "\" y1=\"" << y << "\" x2=\"" << left << "\" y2=\"" << y
          << "\" stroke=\"black\"/>\n"
          << "<text x=\"" << left - 8 << "\" y=\"" << y + 4 << "\" text-anchor=\"end\">"
          << (m == 1 ? power_label(e) : number(value)) << "</text>\n";
    }
  }
  svg << "<rect x=\"" << left << "\" y=\"" << top << "\" width=\"" << plot_width << "\" height=\"" << plot_height
      << "\" fill=\"none\" stroke=\"black\"/>\n"
      << "<text x=\"" << left + plot_width / 2 << "\" y=\"" << height - 20
      << "\" text-anchor=\"middle\">wall seconds (log)</text>\n"
      << "<text transform=\"translate(22," << top + plot_height / 2
      << ") rotate(-90)\" text-anchor=\"middle\">relative error (log)</text>\n";
  // Points joined in level order, each labelled.
  std::string path;
  for (const VerifyLevel& level : result.levels) {
    if (!(level.seconds > 0.0) || !(level.error > 0.0) || !std::isfinite(level.error)) continue;
    path += (path.empty() ? "M " : " L ") + fixed("%.2f", x_of(level.seconds)) + " " +
            fixed("%.2f", y_of(level.error));
  }
  if (!path.empty()) svg << "<path d=\"" << path << "\" fill=\"none\" stroke=\"#1f77b4\" stroke-width=\"1.5\"/>\n";
  for (const VerifyLevel& level : result.levels) {
    if (!(level.seconds > 0.0) || !(level.error > 0.0) || !std::isfinite(level.error)) continue;
    const double x = x_of(level.seconds), y = y_of(level.error);
    const bool right_half = x > left + 0.5 * plot_width;  // keep the label inside the plot
    svg << "<circle cx=\"" << fixed("%.2f", x) << "\" cy=\"" << fixed("%.2f", y)
        << "\" r=\"4\" fill=\"#1f77b4\"/>\n"
        << "<text x=\"" << fixed("%.2f", right_half ? x - 7 : x + 7) << "\" y=\"" << fixed("%.2f", y - 7)
        << "\" text-anchor=\"" << (right_half ? "end" : "start") << "\">level " << level.level
        << " (" << level.particles << ")</text>\n";
  }
  svg << "</svg>\n";
  return svg.str();
}

std::string convergence_table(const VerifyResult& result) {
  std::ostringstream text;
  text << "biofab verify " << result.problem << ": " << result.quantity << "\n";
  text << "level  particles   spacing        dt   steps   seconds      reference       measured      error\n";
  for (const VerifyLevel& level : result.levels) {
    char line[256];
    std::snprintf(line, sizeof line, "%5d %10zu %9.4g %9.3g %7zu %9.2f %14.8g %14.8g %10.3e\n", level.level,
                  level.particles, level.spacing, level.dt, level.steps, level.seconds, level.reference,
                  level.measured, level.error);
    text << line;
    if (!level.details.empty()) text << "        " << level.details << "\n";
  }
  const double order = observed_order(result.levels);
  text << "observed order (slope of log error against log spacing): "
       << (std::isnan(order) ? std::string("n/a") : fixed("%.2f", order)) << "\n";
  for (const std::string& note : result.notes) text << note << "\n";
  return text.str();
}

}  // namespace biofab
