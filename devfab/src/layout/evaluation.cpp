// One evaluation of a layout (see layout.h): embed, smooth, embed again, cut the patches,
// model the disks (from the cache where the patch is unchanged), morph, and judge.
#include "devfab/layout.h"

#include <algorithm>
#include <cstdio>
#include <exception>

namespace devfab {
namespace {

std::string format_fraction(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", value);
  return text;
}

}  // namespace

LayoutEvaluator::LayoutEvaluator(const TriangleSurface& surface, const Curvature& curvature,
                                 const LayoutOptions& options)
    : surface_(&surface), options_(options) {
  diagonal_ = options.diagonal > 0.0 ? options.diagonal : surface.bounding_box_diagonal();
  isotropy_.resize(surface.num_faces());
  for (Index f = 0; f < surface.num_faces(); ++f)
    isotropy_[f] = f < curvature.face_anisotropy.size() ? 1.0 - curvature.face_anisotropy[f] : 1.0;
  if (!(options_.rulings.spacing > 0.0)) options_.rulings.spacing = options.ruling_spacing * surface.mean_edge_length();
}

double LayoutEvaluator::patch_emax(const LayoutEvaluation& layout, std::size_t p) const {
  if (options_.tight_faces.empty()) return options_.emax;
  for (Index f : layout.patches.patches[p].faces) {
    const Index origin = layout.embedding.face_origin[f];
    if (origin < options_.tight_faces.size() && options_.tight_faces[origin]) return std::min(options_.emax, options_.tight_emax);
  }
  return options_.emax;
}

LayoutEvaluation LayoutEvaluator::evaluate(const std::vector<SurfaceCurve>& paths, bool trial) {
  fabcore::StageTimer timer(seconds_.slot("embedding"));
  const Embedding raw = embed_curves(*surface_, paths, options_.embedding);
  timer.stop();
  return evaluate(raw, {}, trial);
}

LayoutEvaluation LayoutEvaluator::evaluate(const Embedding& raw, const std::vector<std::uint8_t>& active, bool trial) {
  ++evaluations_;
  LayoutEvaluation result;
  fabcore::StageTimer smoothing(seconds_.slot("smoothing"));
  const std::vector<SurfaceCurve> arcs = smooth_network(*surface_, raw, active, options_.smoothing);
  smoothing.stop();
  fabcore::StageTimer embedding(seconds_.slot("embedding"));
  result.embedding = embed_curves(*surface_, arcs, options_.embedding);
  embedding.stop();
  PatchOptions patch_options = options_.patches;
  patch_options.max_arcs = options_.max_arcs;
  fabcore::StageTimer patches(seconds_.slot("patches"));
  result.patches = build_patches(result.embedding, patch_options);
  patches.stop();
  fabcore::StageTimer modelling(seconds_.slot("models"));
  const std::size_t count = result.patches.patches.size();
  result.models.assign(count, nullptr);
  result.reports.resize(count);

  // Models: from the cache, or made (in parallel) for the disks the cache lacks.
  std::vector<std::size_t> missing;
  for (std::size_t p = 0; p < count; ++p) {
    const Patch& patch = result.patches.patches[p];
    PatchReport& report = result.reports[p];
    report.faces = patch.faces.size();
    report.arcs = patch.arcs;
    report.disk = patch.disk;
    if (!patch.disk) {
      report.failure = "not a disk (" + std::to_string(patch.boundary_loops.size()) + " boundary loops, Euler characteristic " +
                       std::to_string(patch.euler_characteristic) + ")";
      continue;
    }
    if (patch.arcs > options_.max_arcs) {
      report.failure = std::to_string(patch.arcs) + " sides, more than " + std::to_string(options_.max_arcs);
      continue;
    }
    const auto found = cache_.find(patch.key);
    if (found != cache_.end() && found->second.vertices == patch.vertex_origin.size() &&
        found->second.triangles == patch.triangles.size()) {
      result.models[p] = found->second.model;
    } else {
      missing.push_back(p);
    }
  }
  auto fails_before_the_morph = [&] {
    if (!trial) return false;
    for (const PatchReport& report : result.reports)
      if (!report.failure.empty()) return true;
    return false;
  };
  if (fails_before_the_morph()) {
    result.viable = false;
    return result;
  }
  std::vector<std::exception_ptr> failures(missing.size());
#pragma omp parallel for schedule(dynamic, 1)
  for (long k = 0; k < static_cast<long>(missing.size()); ++k) {
    try {
      const Patch& patch = result.patches.patches[missing[k]];
      std::vector<Eigen::Vector3d> local;
      local.reserve(patch.vertex_origin.size());
      for (Index v : patch.vertex_origin) local.push_back(result.embedding.surface.positions[v]);
      result.models[missing[k]] = std::make_shared<const PatchModel>(model_patch(patch, local, options_.rulings));
    } catch (...) {
      failures[k] = std::current_exception();
    }
  }
  for (const auto& failure : failures)
    if (failure) std::rethrow_exception(failure);
  if (cache_.size() > 4096) cache_.clear();
  for (std::size_t p : missing) {
    const Patch& patch = result.patches.patches[p];
    cache_[patch.key] = CachedModel{patch.vertex_origin.size(), patch.triangles.size(), result.models[p]};
  }
  models_made_ += missing.size();
  MirrorMap mirror;
  if (options_.mirror_axis >= 0)
    mirror = mirror_models(result.embedding, result.patches, result.models, options_.mirror_axis, options_.mirror_value,
                           diagonal_, options_.rulings);
  modelling.stop();

  std::vector<const PatchModel*> morphed(count, nullptr);
  for (std::size_t p = 0; p < count; ++p) {
    if (result.models[p] == nullptr) continue;
    result.reports[p].simple = result.models[p]->simple;
    result.reports[p].ruling_family = result.models[p]->family;
    if (!result.models[p]->simple) {
      result.reports[p].failure = "overlaps itself when flattened";
      continue;
    }
    morphed[p] = result.models[p].get();
  }
  if (fails_before_the_morph()) {
    result.viable = false;
    return result;
  }
  fabcore::StageTimer morph(seconds_.slot("morph"));
  result.morph = morph_layout(result.embedding, result.patches, morphed, isotropy_, options_.weights);
  symmetrise_morph(result.morph, result.models, mirror);
  result.patch_mirror = mirror.patch_image;
  morph.stop();
  result.viable = true;
  for (std::size_t p = 0; p < count; ++p) {
    PatchReport& report = result.reports[p];
    if (morphed[p] != nullptr) {
      const double emax = patch_emax(result, p);
      report.max_displacement = result.morph.patch_displacement[p] / diagonal_;
      result.max_displacement = std::max(result.max_displacement, report.max_displacement);
      if (result.morph.patch_displacement[p] > emax * diagonal_)
        report.failure = "the morph moves a vertex by " + format_fraction(report.max_displacement) +
                         " of the diagonal, more than " + (emax < options_.emax ? "the tighter bound " : "emax ") +
                         format_fraction(emax);
    }
    report.viable = report.failure.empty();
    result.viable = result.viable && report.viable;
  }
  return result;
}

double LayoutEvaluator::reshape(LayoutEvaluation& layout) {
  const fabcore::StageTimer timer(seconds_.slot("reshape"));
  const std::size_t count = layout.patches.patches.size();
  if (!layout.viable || layout.morph.positions.size() != count) return -1.0;
  // Each refined vertex at the mean of where the patches around it morphed their copies.
  std::vector<Eigen::Vector3d> sum(layout.embedding.surface.num_vertices(), Eigen::Vector3d::Zero());
  std::vector<int> copies(sum.size(), 0);
  for (std::size_t p = 0; p < count; ++p) {
    const Patch& patch = layout.patches.patches[p];
    const auto& x = layout.morph.positions[p];
    if (layout.models[p] == nullptr || x.size() < patch.vertex_origin.size()) return -1.0;
    for (Index v = 0; v < patch.vertex_origin.size(); ++v) {
      sum[patch.vertex_origin[v]] += x[v];
      ++copies[patch.vertex_origin[v]];
    }
  }
  std::vector<std::shared_ptr<const PatchModel>> models(count);
  std::vector<std::exception_ptr> failures(count);
#pragma omp parallel for schedule(dynamic, 1)
  for (long p = 0; p < static_cast<long>(count); ++p) {
    try {
      const Patch& patch = layout.patches.patches[static_cast<std::size_t>(p)];
      std::vector<Eigen::Vector3d> local;
      local.reserve(patch.vertex_origin.size());
      for (Index v : patch.vertex_origin) local.push_back(sum[v] / static_cast<double>(copies[v]));
      // The rulings of the morphed patch; the morph's targets where the first morph had them,
      // on the input, whose distance the bound is about.
      PatchModel model = model_patch(patch, local, options_.rulings);
      local.clear();
      for (Index v : patch.vertex_origin) local.push_back(layout.embedding.surface.positions[v]);
      if (model.simple && !model.rulings.empty()) place_model(model, local);
      models[static_cast<std::size_t>(p)] = std::make_shared<const PatchModel>(std::move(model));
    } catch (...) {
      failures[static_cast<std::size_t>(p)] = std::current_exception();
    }
  }
  for (const auto& failure : failures)
    if (failure) std::rethrow_exception(failure);
  MirrorMap mirror;
  if (options_.mirror_axis >= 0)
    mirror = mirror_models(layout.embedding, layout.patches, models, options_.mirror_axis, options_.mirror_value,
                           diagonal_, options_.rulings);
  std::vector<const PatchModel*> morphed(count);
  for (std::size_t p = 0; p < count; ++p) {
    if (!models[p]->simple || models[p]->rulings.empty() != layout.models[p]->rulings.empty()) return -1.0;
    morphed[p] = models[p].get();
  }
  MorphResult morph = morph_layout(layout.embedding, layout.patches, morphed, isotropy_, options_.weights);
  symmetrise_morph(morph, models, mirror);
  // Kept only within the bounds the layout was judged by.
  for (std::size_t p = 0; p < count; ++p)
    if (!(morph.patch_displacement[p] <= patch_emax(layout, p) * diagonal_)) return -1.0;
  layout.models = std::move(models);
  layout.morph = std::move(morph);
  for (std::size_t p = 0; p < count; ++p) layout.reports[p].ruling_family = layout.models[p]->family;
  return layout.morph.max_displacement / diagonal_;
}

}  // namespace devfab
