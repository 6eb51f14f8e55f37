// The layout loop (thesis 4.2.4 and 3.2.2, figures 3.4, 4.12 and 4.13): candidate paths are
// inserted one by one, each the candidate farthest from those inserted (graph distance
// on the field graph from all their nodes at once, averaged over the candidate's nodes)
// that splits a failing patch and crosses no inserted path tangentially, the layout being
// evaluated after each insertion, until every patch is viable; then the paths are tested for
// removal in reverse order of insertion, and removed while the layout stays viable. With
// T-junctions (figure 3.2) single arcs are then tested for removal as well.
//
// An evaluation embeds the inserted paths (embedding.h), smooths the network with its nodes
// fixed, embeds the smoothed arcs, cuts the patches (patches.h), models each disk patch with
// at most max_arcs sides (its parametrisation and rulings, kept in a cache by the patch's
// geometry, so a patch no insertion touched is not modelled again) and morphs the layout.
// A patch is viable when it is a disk with at most max_arcs sides, flattens without
// overlap, and the morph moves none of its vertices by more than emax.
#pragma once

#include "devfab/embedding.h"
#include "devfab/field.h"
#include "devfab/patches.h"
#include "devfab/paths.h"
#include "devfab/prepare.h"

#include "fabcore/stage_timer.h"

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <unordered_map>
#include <vector>

namespace devfab {

struct LayoutOptions {
  // The largest displacement the morph may make, as a fraction of `diagonal` (the input's
  // bounding-box diagonal; 0 takes the surface's).
  double emax = 0.01;
  double diagonal = 0.0;
  std::size_t max_arcs = 6;
  bool tjunctions = false;
  // The iteration cap: insertions before the loop gives up; and the time cap in seconds (0:
  // none), so that a large or hard input ends in bounded time. It counts from `time_origin`
  // (the command's start; the loop's own start when left at its default), and the loop keeps
  // `reserve_seconds` of it for what its caller does after it (devfab run's strips and their
  // distance): an evaluation is begun only when, taking as long as the last one, it ends by
  // max_seconds - reserve_seconds. An insertion that cannot be begun is a failure
  // with the reason; a removal that cannot, ends the removals (the layout is viable with the
  // paths not yet tested).
  std::size_t max_insertions = 80;
  double max_seconds = 0.0;
  fabcore::Clock::time_point time_origin{};
  double reserve_seconds = 0.0;
  // Distance between rulings in mean edge lengths of the surface.
  double ruling_spacing = 3.0;
  EmbeddingOptions embedding;
  NetworkSmoothingOptions smoothing;
  PatchOptions patches;
  RulingOptions rulings;
  MorphWeights weights;
  // Feature lines of the surface (chains of its vertices, feature_lines in prepare.h): paths
  // of every layout from the start, never removed; candidates that run along them are not
  // inserted. A crease cannot be ruled across, so a polyhedron starts as its faces.
  std::vector<std::vector<Index>> features;
  // Resuming a layout (thesis' loop continued where strips miss emax): the loop starts with
  // these candidates (indices into the candidates given to build_layout, e.g. a Layout's
  // `paths` and `inserted`) already inserted, and holds every patch over one of the faces of
  // the surface marked in `tight_faces` within tight_emax (a fraction of the diagonal, at
  // most emax) instead of emax.
  std::vector<Index> start_paths;
  std::vector<std::uint8_t> tight_faces;
  double tight_emax = 0.0;
  // The final patch-shape optimisation (thesis 4.2.5, figure 4.15): once the loop has its
  // layout, the parametrisation and the rulings are chosen again on the morphed patches (each
  // boundary vertex first at the mean of its copies on the patches around it), and the morph
  // solved again along them. The thesis morphs the morphed mesh again; here the second morph
  // pulls towards the input, as the first does, since the bound is a distance to the input
  // (morphing the morphed mesh moved a 20 000-face torus by a further 0.027 of its diagonal,
  // more than the emax of 0.02 it was laid out for). The result is kept only when the second
  // morph too keeps every patch within its bound (emax, or tight_emax); the reports keep the
  // first morph's figures.
  bool reshape = false;
  // A layout of a surface that is its own mirror image in the plane where coordinate
  // mirror_axis (0, 1, 2; -1: none) equals mirror_value: each evaluation makes its patch
  // models each other's mirror images (mirror_models) before the morph, so that the morphed
  // layout is symmetric too.
  int mirror_axis = -1;
  double mirror_value = 0.0;
  // Told a line of progress after each evaluation, when set.
  std::function<void(const std::string&)> progress;
};

struct PatchReport {
  std::size_t faces = 0;
  std::size_t arcs = 0;
  bool disk = false;
  bool simple = false;
  double max_displacement = 0.0;  // fraction of the diagonal
  std::string ruling_family;
  bool viable = false;
  std::string failure;  // why not, empty when viable
};

struct LayoutEvaluation {
  Embedding embedding;
  PatchLayout patches;
  std::vector<std::shared_ptr<const PatchModel>> models;  // null where a patch is not modelled
  MorphResult morph;
  std::vector<PatchReport> reports;
  bool viable = false;
  double max_displacement = 0.0;  // fraction of the diagonal
  // With LayoutOptions::mirror_axis: each patch's mirror image (invalid where it has none).
  std::vector<Index> patch_mirror;
};

// Evaluates layouts of one surface, keeping the patch models it made.
class LayoutEvaluator {
public:
  LayoutEvaluator(const TriangleSurface& surface, const Curvature& curvature, const LayoutOptions& options);

  // The layout of the given paths (curves on the surface), all arcs kept.
  // A `trial` (a removal, which keeps the layout only if it is viable) stops at the first
  // patch that fails before the morph (not a disk, too many sides, overlapping when
  // flattened) and returns viable = false with neither the other models nor the morph; its
  // reports are then incomplete. A viable trial is the full evaluation.
  LayoutEvaluation evaluate(const std::vector<SurfaceCurve>& paths, bool trial = false);
  // The layout of the arcs of `raw` (the paths embedded as traced) with active[a] != 0.
  LayoutEvaluation evaluate(const Embedding& raw, const std::vector<std::uint8_t>& active, bool trial = false);
  // The final patch-shape optimisation of a viable `layout` (see LayoutOptions::reshape):
  // its models and morph replaced by those made on its morphed patches. Returns the largest
  // displacement of the second morph from the input (a fraction of the diagonal), or a
  // negative value, leaving `layout` as it is, when a morphed patch has no ruling family or
  // overlaps itself when flattened, or the second morph moves a vertex of a patch by more
  // than its bound (patch_emax).
  double reshape(LayoutEvaluation& layout);
  // The bound patch p of `layout` is judged by (a fraction of the diagonal): emax, or
  // tight_emax when it lies over a face marked in tight_faces.
  double patch_emax(const LayoutEvaluation& layout, std::size_t p) const;

  std::size_t evaluations() const { return evaluations_; }
  std::size_t models_made() const { return models_made_; }
  double diagonal() const { return diagonal_; }
  // Seconds spent in each part of the evaluations so far (embedding, smoothing, patches,
  // models, morph).
  const fabcore::StageSeconds& seconds() const { return seconds_; }

private:
  const TriangleSurface* surface_;
  LayoutOptions options_;
  std::vector<double> isotropy_;
  double diagonal_ = 0.0;
  std::size_t evaluations_ = 0;
  std::size_t models_made_ = 0;
  fabcore::StageSeconds seconds_;
  struct CachedModel {
    std::size_t vertices;
    std::size_t triangles;
    std::shared_ptr<const PatchModel> model;
  };
  std::unordered_map<std::uint64_t, CachedModel> cache_;
};

struct Layout {
  // The feature lines' curves carry path ids feature_path_base + k.
  static constexpr Index feature_path_base = 1000000;
  std::size_t features = 0;     // feature lines, in every layout
  std::vector<Index> inserted;  // candidate indices of the paths kept, in insertion order
  std::vector<Index> removed;   // candidate indices removed, in the order of removal
  std::size_t removed_arcs = 0;  // with T-junctions
  bool removals_stopped = false;  // the time cap stopped the removals
  std::size_t insertions = 0;
  std::size_t candidates = 0;    // traced before the loop and during it
  std::size_t traced_later = 0;  // traced from inside failing patches no candidate reached
  std::size_t evaluations = 0;
  std::size_t models_made = 0;
  fabcore::StageSeconds seconds;  // of the evaluations' parts, and the choice of candidates
  // With LayoutOptions::reshape: whether the result was reshaped, and the largest
  // displacement of its second morph from the input (fraction of the diagonal).
  bool reshaped = false;
  double reshape_displacement = 0.0;
  // The candidates as the loop ended (those it was given, then those it traced from inside
  // failing patches): with `inserted`, what a resumed layout starts from.
  std::vector<TracedPath> paths;
  LayoutEvaluation result;
};

// The loop over `candidates` (traced on `graph`, the field graph of `surface`; when none
// of them passes through a failing patch, more are traced from inside it). Throws
// fabcore::NumericalError naming the failing patch and why when no viable layout is found
// within options.max_insertions insertions, or when no path can split a failing patch.
Layout build_layout(const TriangleSurface& surface, const Curvature& curvature, const FieldGraph& graph,
                    const std::vector<TracedPath>& candidates, const LayoutOptions& options);

// Symmetry preservation (thesis 3.2, figure 3.3): the layout of one half of a mirror-
// symmetric surface (clip_surface at coordinate `axis` = `value`), mirrored onto the other
// half, the two glued along the plane, whose trace on the surface becomes a path of the
// layout. Each arc of that path is then removed where the layout stays viable, merging the
// patch on one side with its mirror image.
struct MirroredLayout {
  TriangleSurface surface;  // the half and its mirror image, glued along the plane
  Layout layout;            // on `surface`; inserted and removed are the half's paths
  std::size_t plane_arcs = 0;
  std::size_t merged = 0;   // arcs of the plane removed
};

// Which patch and model vertex is the mirror image of which (see mirror_models).
struct MirrorMap {
  int axis = -1;
  double value = 0.0;
  std::vector<Index> patch_image;   // per patch, its image (invalid where none was made)
  // Per patch with an image, the image model's vertex at the image of each model vertex.
  std::vector<std::vector<Index>> vertex_image;
};

// The models of a layout whose refined surface is its own mirror image in the plane
// coordinate `axis` = `value` (within a millionth of the diagonal) made mirror images of
// each other: of a patch and its image, the image's model becomes the mirror of the
// patch's own (its flattening reflected, the same lines reflected); a patch that is its own
// image is flattened symmetrically (its flattening averaged with its reflection about the
// best-fitting axis) and ruled by the straightest family that is its own mirror image. A
// patch whose vertices or faces have no images keeps its model.
MirrorMap mirror_models(const Embedding& embedding, const PatchLayout& patches,
                        std::vector<std::shared_ptr<const PatchModel>>& models, int axis, double value,
                        double diagonal, const RulingOptions& options);

// The morph of mirror-image models made exactly symmetric: each morphed vertex and its
// image at the mean of the one and the other's reflection. The problem being symmetric, its
// exact solution is, and the mean is no farther from it than the solve; what it removes is
// rounding, which the straightness weight (1e5) amplifies to about 1e-6 of the diagonal.
// The displacements are measured again.
void symmetrise_morph(MorphResult& morph, const std::vector<std::shared_ptr<const PatchModel>>& models,
                      const MirrorMap& map);

// Throws fabcore::NumericalError when the mirrored layout is not viable (the morph now
// holds the two halves together along the plane), fabcore::InputError when the half and its
// image do not glue into a manifold surface.
MirroredLayout mirror_layout(const TriangleSurface& half, const Curvature& half_curvature, const Layout& half_layout,
                             int axis, double value, const LayoutOptions& options);

}  // namespace devfab
