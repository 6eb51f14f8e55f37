// Text of the files `devfab layout` writes (see output.h).
#include "devfab/output.h"

#include <cmath>
#include <cstdio>

namespace devfab {
namespace {

std::string number(double value) {
  char buffer[40];
  std::snprintf(buffer, sizeof buffer, "%.12g", value);
  return buffer;
}

std::string vertex_line(const Eigen::Vector3d& p) {
  return "v " + number(p.x()) + " " + number(p.y()) + " " + number(p.z()) + "\n";
}

std::string quoted(const std::string& text) {
  std::string out = "\"";
  for (char c : text) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      char escape[8];
      std::snprintf(escape, sizeof escape, "\\u%04x", static_cast<unsigned>(c));
      out += escape;
      continue;
    }
    out += c;
  }
  return out + "\"";
}

// "stages": {"name": seconds, ...}
std::string stages_json(const std::vector<std::pair<std::string, double>>& stages) {
  std::string out = "\"stages\": {";
  for (std::size_t k = 0; k < stages.size(); ++k)
    out += (k > 0 ? ", " : "") + quoted(stages[k].first) + ": " + number(stages[k].second);
  return out + "}";
}

template <class List, class Write>
std::string json_list(const List& list, Write write) {
  std::string out = "[";
  for (std::size_t k = 0; k < list.size(); ++k) out += (k > 0 ? ", " : "") + write(list[k]);
  return out + "]";
}

}  // namespace

std::string surface_obj(const TriangleSurface& surface, const std::string& comment,
                        const std::vector<std::vector<Index>>& groups, const std::string& prefix) {
  std::string out = "# " + comment + "\n";
  for (const auto& p : surface.positions) out += vertex_line(p);
  auto face_line = [&](Index f) {
    const auto& t = surface.triangles[f];
    out += "f " + std::to_string(t[0] + 1) + " " + std::to_string(t[1] + 1) + " " + std::to_string(t[2] + 1) + "\n";
  };
  if (groups.empty())
    for (Index f = 0; f < surface.num_faces(); ++f) face_line(f);
  for (std::size_t k = 0; k < groups.size(); ++k) {
    out += "g " + prefix + std::to_string(k) + "\n";
    for (Index f : groups[k]) face_line(f);
  }
  return out;
}

std::string layout_obj(const LayoutEvaluation& layout) {
  std::vector<std::vector<Index>> groups;
  for (const Patch& patch : layout.patches.patches) groups.push_back(patch.faces);
  return surface_obj(layout.embedding.surface, "the refined surface, one group per patch", groups, "patch_");
}

std::string morphed_obj(const LayoutEvaluation& layout) {
  std::string out = "# the morphed patches, each with its own vertices, and their rulings as edges\n";
  std::size_t base = 1;
  for (std::size_t k = 0; k < layout.models.size(); ++k) {
    const PatchModel* model = layout.models[k].get();
    if (model == nullptr || k >= layout.morph.positions.size() || layout.morph.positions[k].empty()) continue;
    const auto& x = layout.morph.positions[k];
    for (const auto& p : x) out += vertex_line(p);
    out += "g patch_" + std::to_string(k) + "\n";
    for (const auto& t : model->triangles)
      out += "f " + std::to_string(base + t[0]) + " " + std::to_string(base + t[1]) + " " + std::to_string(base + t[2]) + "\n";
    for (const auto& chain : model->rulings) {
      out += "l";
      for (Index v : chain) out += " " + std::to_string(base + v);
      out += "\n";
    }
    base += x.size();
  }
  return out;
}

std::string rulings_obj(const LayoutEvaluation& layout) {
  std::string out = "# the rulings of the morphed patches, one polyline each\n";
  std::size_t base = 1;
  for (std::size_t k = 0; k < layout.models.size(); ++k) {
    const PatchModel* model = layout.models[k].get();
    if (model == nullptr || k >= layout.morph.positions.size() || layout.morph.positions[k].empty()) continue;
    out += "g patch_" + std::to_string(k) + "\n";
    for (const auto& chain : model->rulings) {
      for (Index v : chain) out += vertex_line(layout.morph.positions[k][v]);
      out += "l";
      for (std::size_t i = 0; i < chain.size(); ++i) out += " " + std::to_string(base + i);
      out += "\n";
      base += chain.size();
    }
  }
  return out;
}

std::string arcs_obj(const Embedding& embedding) {
  std::string out = "# the paths of the layout, smoothed, one polyline per arc between nodes\n";
  std::size_t base = 1;
  for (const auto& arc : embedding.arcs) {
    for (Index v : arc.vertices) out += vertex_line(embedding.surface.positions[v]);
    if (arc.vertices.size() >= 2) {
      out += "l";
      for (std::size_t i = 0; i < arc.vertices.size(); ++i) out += " " + std::to_string(base + i);
      out += "\n";
    }
    base += arc.vertices.size();
  }
  return out;
}

std::string layout_json(const LayoutSummary& summary, const Layout& layout) {
  const LayoutEvaluation& result = layout.result;
  auto index = [](Index id) { return std::to_string(id); };
  std::string out = "{\n";
  out += "  \"mesh\": " + quoted(summary.mesh) + ",\n";
  out += "  \"patches\": " + std::to_string(result.reports.size()) + ",\n";
  out += "  \"emax\": " + number(summary.emax) + ",\n";
  out += "  \"max_displacement\": " + number(result.max_displacement) + ",\n";
  out += "  \"prepare_distance\": " + number(summary.prepare_distance) + ",\n";
  out += "  \"diagonal\": " + number(summary.diagonal) + ",\n";
  out += "  \"max_arcs\": " + std::to_string(summary.max_arcs) + ",\n";
  out += "  \"tjunctions\": " + std::string(summary.tjunctions ? "true" : "false") + ",\n";
  out += "  \"symmetry\": " + (summary.symmetry.empty() ? std::string("null") : quoted(summary.symmetry)) + ",\n";
  out += "  \"plane_arcs\": " + std::to_string(summary.plane_arcs) + ",\n";
  out += "  \"merged\": " + std::to_string(summary.merged) + ",\n";
  out += "  \"candidates\": " + std::to_string(summary.candidates) + ",\n";
  out += "  \"features\": " + std::to_string(layout.features) + ",\n";
  out += "  \"evaluations\": " + std::to_string(layout.evaluations) + ",\n";
  out += "  \"insertions\": " + std::to_string(layout.insertions) + ",\n";
  out += "  \"inserted\": " + json_list(layout.inserted, index) + ",\n";
  out += "  \"removed\": " + json_list(layout.removed, index) + ",\n";
  out += "  \"removed_arcs\": " + std::to_string(layout.removed_arcs) + ",\n";
  out += "  \"removals_stopped\": " + std::string(layout.removals_stopped ? "true" : "false") + ",\n";
  out += "  \"reshaped\": " + std::string(layout.reshaped ? "true" : "false") + ",\n";
  out += "  \"reshape_displacement\": " + number(layout.reshape_displacement) + ",\n";
  out += "  \"patch_models\": " + std::to_string(layout.models_made) + ",\n";
  out += "  \"threads\": " + std::to_string(summary.threads) + ",\n";
  out += "  \"seconds\": " + number(summary.seconds) + ",\n";
  out += "  " + stages_json(summary.stages) + ",\n";
  out += "  \"per_patch\": [\n";
  for (std::size_t p = 0; p < result.reports.size(); ++p) {
    const PatchReport& r = result.reports[p];
    out += "    {\"id\": " + std::to_string(p) + ", \"faces\": " + std::to_string(r.faces) +
           ", \"arcs\": " + std::to_string(r.arcs) + ", \"disk\": " + (r.disk ? "true" : "false") +
           ", \"max_displacement\": " + number(r.max_displacement) + ", \"ruling_family\": " + quoted(r.ruling_family) +
           "}" + (p + 1 < result.reports.size() ? ",\n" : "\n");
  }
  out += "  ]\n}\n";
  return out;
}

std::string patches_obj(const StripSet& strips) {
  std::string out = "# the strips, one object per patch; vt: the flattened strip in the units of the mesh\n";
  std::size_t base = 1;
  for (std::size_t k = 0; k < strips.strips.size(); ++k) {
    const Strip& strip = strips.strips[k];
    out += "o patch_" + std::to_string(k) + "\n";
    // Seventeen digits: the flattening is isometric to rounding, and so is what a reader gets.
    char line[96];
    for (Index v : strip.points) {
      const Eigen::Vector3d& p = strips.points[v];
      std::snprintf(line, sizeof line, "v %.17g %.17g %.17g\n", p.x(), p.y(), p.z());
      out += line;
    }
    for (const auto& q : strip.flat) {
      std::snprintf(line, sizeof line, "vt %.17g %.17g\n", q.x(), q.y());
      out += line;
    }
    for (const auto& t : strip.triangles) {
      out += "f";
      for (Index v : t) out += " " + std::to_string(base + v) + "/" + std::to_string(base + v);
      out += "\n";
    }
    base += strip.points.size();
  }
  return out;
}

std::string fabrication_json(const FabricationSummary& summary, const Layout& layout, const StripSet& strips) {
  const LayoutSummary& s = summary.layout;
  auto boolean = [](bool b) { return std::string(b ? "true" : "false"); };
  std::string out = "{\n";
  out += "  \"mesh\": " + quoted(s.mesh) + ",\n";
  out += "  \"patches\": " + std::to_string(strips.strips.size()) + ",\n";
  out += "  \"layout_patches\": " + std::to_string(layout.result.reports.size()) + ",\n";
  out += "  \"splits\": " + std::to_string(strips.splits) + ",\n";
  out += "  \"arcs_per_patch\": " + json_list(strips.strips, [&](const Strip& strip) {
           return std::to_string(layout.result.reports[strip.patch].arcs);
         }) + ",\n";
  out += "  \"hausdorff_max\": " + number(summary.distance.hausdorff) + ",\n";
  out += "  \"hausdorff_mean\": " + number(summary.distance.mean) + ",\n";
  out += "  \"seam_length\": " + number(summary.checks.seam_length) + ",\n";
  out += "  \"emax\": " + number(s.emax) + ",\n";
  out += "  \"diagonal\": " + number(s.diagonal) + ",\n";
  out += "  \"max_displacement\": " + number(layout.result.max_displacement) + ",\n";
  out += "  \"layout_emax\": " + number(summary.layout_emax) + ",\n";
  out += "  \"reshaped\": " + boolean(layout.reshaped) + ",\n";
  out += "  \"reshape_displacement\": " + number(layout.reshape_displacement) + ",\n";
  out += "  \"refinements\": " + std::to_string(summary.refinements) + ",\n";
  out += "  \"resumed\": " + std::to_string(summary.resumed) + ",\n";
  out += "  \"removals_stopped\": " + boolean(layout.removals_stopped) + ",\n";
  out += "  \"tight_emax\": " + number(summary.tight_emax) + ",\n";
  out += "  \"developable\": " + boolean(summary.checks.developable) + ",\n";
  out += "  \"isometric_error\": " + number(summary.checks.isometric_error) + ",\n";
  out += "  \"bijective\": " + boolean(summary.checks.bijective) + ",\n";
  out += "  \"watertight\": " + boolean(summary.checks.watertight) + ",\n";
  out += "  \"pages\": " + std::to_string(summary.pages) + ",\n";
  out += "  \"scale_mm_per_unit\": " + number(summary.scale) + ",\n";
  out += "  \"evaluations\": " + std::to_string(layout.evaluations) + ",\n";
  out += "  \"tjunctions\": " + boolean(s.tjunctions) + ",\n";
  out += "  \"symmetry\": " + (s.symmetry.empty() ? std::string("null") : quoted(s.symmetry)) + ",\n";
  out += "  \"threads\": " + std::to_string(s.threads) + ",\n";
  out += "  \"seconds\": " + number(s.seconds) + ",\n";
  out += "  " + stages_json(s.stages) + "\n}\n";
  return out;
}

std::string sweep_csv(const std::vector<SweepRow>& rows) {
  std::string out = "emax,patches,hausdorff_max,hausdorff_mean,seam_length,seconds,status\n";
  for (const SweepRow& row : rows) {
    std::string status = row.status;
    for (char& c : status)
      if (c == '"') c = '\'';
    const bool ok = row.status == "ok";
    out += number(row.emax) + "," + (ok ? std::to_string(row.patches) : "") + "," + (ok ? number(row.hausdorff_max) : "") +
           "," + (ok ? number(row.hausdorff_mean) : "") + "," + (ok ? number(row.seam_length) : "") + "," +
           number(row.seconds) + ",\"" + status + "\"\n";
  }
  return out;
}

}  // namespace devfab
