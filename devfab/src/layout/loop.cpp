// The insert-then-remove loop (see layout.h).
#include "devfab/layout.h"

#include "embedding/sites_internal.h"

#include "fabcore/error.h"

#include <algorithm>
#include <cstdio>
#include <limits>
#include <queue>
#include <utility>

namespace devfab {
namespace {

// Graph distance from the nodes of the given vertices (all four directions of each), over
// the field graph: how far a candidate runs from the inserted paths and the boundary.
std::vector<double> distances_from(const FieldGraph& graph, const std::vector<Index>& vertices) {
  std::vector<double> distance(graph.num_nodes(), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, Index>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  for (Index v : vertices)
    for (Index d = 0; d < 4; ++d) {
      distance[4 * v + d] = 0.0;
      queue.emplace(0.0, 4 * v + d);
    }
  const auto& offsets = graph.arc_offsets();
  const auto& targets = graph.arc_targets();
  const auto& costs = graph.arc_costs();
  while (!queue.empty()) {
    const auto [d, node] = queue.top();
    queue.pop();
    if (d > distance[node]) continue;
    for (Index a = offsets[node]; a < offsets[node + 1]; ++a) {
      const double candidate = d + costs[a];
      if (candidate < distance[targets[a]]) {
        distance[targets[a]] = candidate;
        queue.emplace(candidate, targets[a]);
      }
    }
  }
  return distance;
}

// Which patch of an evaluated layout holds a point of the input surface: the refined
// faces of each input face, tested in turn.
class PatchSampler {
public:
  PatchSampler(const TriangleSurface& surface, const LayoutEvaluation& evaluation)
      : surface_(surface), evaluation_(evaluation) {
    const Embedding& e = evaluation.embedding;
    offsets_.assign(surface.num_faces() + 1, 0);
    for (Index f : e.face_origin) ++offsets_[f + 1];
    for (std::size_t f = 0; f < surface.num_faces(); ++f) offsets_[f + 1] += offsets_[f];
    refined_.resize(e.face_origin.size());
    std::vector<Index> fill(offsets_.begin(), offsets_.end() - 1);
    for (Index g = 0; g < e.face_origin.size(); ++g) refined_[fill[e.face_origin[g]]++] = g;
  }

  // Whether the curve passes through the inside of a failing patch: points at a third and
  // two thirds of each of its steps, located among the refined faces (a step runs inside
  // one input face, or along one of its edges).
  bool crosses_failing(const SurfaceCurve& curve) const {
    const std::size_t count = curve.points.size();
    const std::size_t steps = curve.closed ? count : count - 1;
    for (std::size_t i = 0; i < steps; ++i) {
      const internal::Site a = internal::snap_point(surface_, curve.points[i], 0.0);
      const internal::Site b = internal::snap_point(surface_, curve.points[(i + 1) % count], 0.0);
      const Index face = internal::common_face(surface_, a, b);
      if (face == invalid_index) continue;
      const Eigen::Vector3d wa = internal::site_weights(surface_, a, face), wb = internal::site_weights(surface_, b, face);
      for (double t : {1.0 / 3.0, 2.0 / 3.0}) {
        const Index patch = patch_at(face, (1.0 - t) * wa + t * wb);
        if (patch != invalid_index && !evaluation_.reports[patch].viable) return true;
      }
    }
    return false;
  }

private:
  Index patch_at(Index face, const Eigen::Vector3d& weights) const {
    const auto& t = surface_.triangles[face];
    const Eigen::Vector3d x = weights[0] * surface_.positions[t[0]] + weights[1] * surface_.positions[t[1]] +
                              weights[2] * surface_.positions[t[2]];
    const TriangleSurface& refined = evaluation_.embedding.surface;
    Index on_edge = invalid_index;
    for (Index k = offsets_[face]; k < offsets_[face + 1]; ++k) {
      const Index g = refined_[k];
      const auto& r = refined.triangles[g];
      const Eigen::Vector3d a = refined.positions[r[0]], u = refined.positions[r[1]] - a, v = refined.positions[r[2]] - a;
      const Eigen::Vector3d w = x - a;
      const double uu = u.dot(u), uv = u.dot(v), vv = v.dot(v), wu = w.dot(u), wv = w.dot(v);
      const double determinant = uu * vv - uv * uv;
      if (!(determinant > 0.0)) continue;
      const double beta = (vv * wu - uv * wv) / determinant, gamma = (uu * wv - uv * wu) / determinant;
      const double smallest = std::min({1.0 - beta - gamma, beta, gamma});
      if (smallest > 1e-9) return evaluation_.patches.face_patch[g];
      // On an edge of the refined face (a step along an input edge): that face's patch,
      // unless a face has the point inside. A step along a path edge runs with the path and
      // is no candidate anyway (it crosses tangentially).
      if (smallest > -1e-9 && on_edge == invalid_index) on_edge = evaluation_.patches.face_patch[g];
    }
    return on_edge;
  }

  const TriangleSurface& surface_;
  const LayoutEvaluation& evaluation_;
  std::vector<Index> offsets_, refined_;
};

std::string fraction(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%.4g", value);
  return text;
}

std::string summary(const LayoutEvaluation& evaluation) {
  std::size_t failing = 0;
  for (const auto& report : evaluation.reports) failing += report.viable ? 0 : 1;
  return std::to_string(evaluation.reports.size()) + " patches, " + std::to_string(failing) +
         " failing, largest displacement " + fraction(evaluation.max_displacement);
}

// The first failing patch and why, for the error of a loop that gives up.
std::string first_failure(const LayoutEvaluation& evaluation) {
  for (std::size_t p = 0; p < evaluation.reports.size(); ++p) {
    const PatchReport& report = evaluation.reports[p];
    if (report.viable) continue;
    std::string what = "patch " + std::to_string(p) + " (" + std::to_string(report.faces) + " faces, " +
                       std::to_string(report.arcs) + " sides";
    if (!report.ruling_family.empty()) what += ", rulings '" + report.ruling_family + "'";
    return what + "): " + report.failure;
  }
  return "no failing patch";
}

}  // namespace

// New candidates from inside the failing patches that none of the traced ones passes
// through: loops in both directions from a few vertices spread over each such patch, and
// border paths from its boundary vertices, kept off the nodes of the inserted paths in
// their directions (so that they cross them orthogonally, as QuadWild's tracing does).
// Traced in parallel, kept in source order.
std::vector<TracedPath> trace_into_failing(const TriangleSurface& surface, const FieldGraph& graph,
                                           const LayoutEvaluation& current, std::size_t per_patch,
                                           const std::vector<std::uint8_t>& blocked) {
  const Embedding& embedding = current.embedding;
  const TriangleSurface& refined = embedding.surface;
  std::vector<std::vector<Index>> inside(current.reports.size());
  for (Index v = 0; v < surface.num_vertices(); ++v) {
    bool on_path = false;
    Index face = invalid_index;
    for (Index k = refined.ring_offsets[v]; k < refined.ring_offsets[v + 1]; ++k) {
      on_path = on_path || embedding.edge_path[refined.ring_edges[k]] != invalid_index;
      if (face == invalid_index) face = refined.ring_faces[k];
    }
    if (on_path || face == invalid_index) continue;
    const Index patch = current.patches.face_patch[face];
    if (!current.reports[patch].viable) inside[patch].push_back(v);
  }
  std::vector<Index> sources;
  std::vector<std::uint8_t> loop;
  for (const auto& vertices : inside) {
    const std::size_t count = std::min(per_patch, vertices.size());
    for (std::size_t k = 0; k < count; ++k) {
      const Index v = vertices[(k * vertices.size()) / count];
      if (surface.vertex_on_boundary[v]) {
        for (Index d = 0; d < 4; ++d)
          if (graph.enters(4 * v + d)) {
            sources.push_back(4 * v + d);
            loop.push_back(0);
          }
        continue;
      }
      for (Index d = 0; d < 2; ++d) {
        sources.push_back(4 * v + d);
        loop.push_back(1);
      }
    }
  }
  std::vector<TracedPath> traced(sources.size());
  const double limit = 4.0 * surface.bounding_box_diagonal();
#pragma omp parallel
  {
    TraceWorkspace workspace(graph.num_nodes());
#pragma omp for schedule(dynamic, 1)
    for (long i = 0; i < static_cast<long>(sources.size()); ++i) {
      if (blocked[sources[i]]) continue;
      traced[i] = loop[i] ? trace_loop(graph, sources[i], workspace, limit, &blocked)
                          : trace_border_path(graph, sources[i], workspace, limit, &blocked);
    }
  }
  std::vector<TracedPath> kept;
  for (auto& path : traced)
    if (!path.nodes.empty()) kept.push_back(std::move(path));
  return filter_candidates(graph, std::move(kept));
}

Layout build_layout(const TriangleSurface& surface, const Curvature& curvature, const FieldGraph& graph,
                    const std::vector<TracedPath>& traced, const LayoutOptions& options) {
  LayoutEvaluator evaluator(surface, curvature, options);
  std::vector<TracedPath> candidates = traced;
  std::vector<SurfaceCurve> all_curves = path_curves(surface, candidates);
  // The feature lines, in every layout; a candidate along one of their edges is not taken.
  std::vector<SurfaceCurve> features;
  std::vector<std::pair<Index, Index>> feature_edges;
  std::vector<Index> feature_vertices;
  for (const auto& chain : options.features) {
    if (chain.size() < 2) continue;
    SurfaceCurve curve;
    curve.closed = chain.size() > 2 && chain.front() == chain.back();
    curve.path = Layout::feature_path_base + static_cast<Index>(features.size());
    const std::size_t count = curve.closed ? chain.size() - 1 : chain.size();
    for (std::size_t i = 0; i < count; ++i) curve.points.push_back(vertex_point(surface, chain[i]));
    for (std::size_t i = 0; i + 1 < chain.size(); ++i)
      feature_edges.emplace_back(std::min(chain[i], chain[i + 1]), std::max(chain[i], chain[i + 1]));
    feature_vertices.insert(feature_vertices.end(), chain.begin(), chain.end());
    features.push_back(std::move(curve));
  }
  std::sort(feature_edges.begin(), feature_edges.end());
  auto along_feature = [&](const TracedPath& path) {
    for (std::size_t i = 0; i + 1 < path.nodes.size(); ++i) {
      const Index a = path.vertex(i), b = path.vertex(i + 1);
      if (std::binary_search(feature_edges.begin(), feature_edges.end(), std::make_pair(std::min(a, b), std::max(a, b))))
        return true;
    }
    return false;
  };
  auto curves_of = [&](const std::vector<Index>& ids) {
    std::vector<SurfaceCurve> curves = features;
    for (Index id : ids) curves.push_back(all_curves[id]);
    return curves;
  };
  auto tell = [&](const std::string& line) {
    if (options.progress) options.progress(line);
  };
  std::vector<Index> boundary_vertices;
  for (Index v = 0; v < surface.num_vertices(); ++v)
    if (surface.vertex_on_boundary[v]) boundary_vertices.push_back(v);

  Layout layout;
  double choice_seconds = 0.0;
  const fabcore::Clock::time_point start =
      options.time_origin == fabcore::Clock::time_point{} ? fabcore::Clock::now() : options.time_origin;
  double last_evaluation = 0.0;  // seconds
  auto evaluate = [&](auto&&... arguments) {
    const fabcore::Clock::time_point begun = fabcore::Clock::now();
    LayoutEvaluation evaluation = evaluator.evaluate(std::forward<decltype(arguments)>(arguments)...);
    last_evaluation = fabcore::seconds_since(begun);
    return evaluation;
  };
  // Whether an evaluation begun now, as long as the last one, would end past the time the
  // loop has (the cap less what its caller keeps for after it). The next layout differs from
  // the last by one path; the longest so far would be a poor guide, since the first, often
  // one patch over the whole surface, is usually the longest (it stopped a 200 000-face
  // torus after two insertions with more than half its cap left).
  auto no_time_for_evaluation = [&] {
    return options.max_seconds > 0.0 &&
           fabcore::seconds_since(start) + last_evaluation > options.max_seconds - options.reserve_seconds;
  };
  auto cap_text = [&] {
    char text[96];
    if (options.reserve_seconds > 0.0)
      std::snprintf(text, sizeof text, "%.4g s, %.3g s of it kept for the stages after the layout", options.max_seconds,
                    options.reserve_seconds);
    else
      std::snprintf(text, sizeof text, "%.4g s", options.max_seconds);
    return std::string(text);
  };
  std::vector<std::uint8_t> inserted_flag(candidates.size(), 0);
  for (Index id : options.start_paths)
    if (id < candidates.size() && !inserted_flag[id]) {
      layout.inserted.push_back(id);
      inserted_flag[id] = 1;
    }
  // The first evaluation is always made: a layout viable from the start needs no other.
  LayoutEvaluation current = evaluate(curves_of(layout.inserted));
  std::string start_text = features.empty() ? "" : std::to_string(features.size()) + " feature lines";
  if (!layout.inserted.empty())
    start_text += (start_text.empty() ? "" : ", ") + std::to_string(layout.inserted.size()) + " paths to resume from";
  tell((start_text.empty() ? std::string("no path") : start_text) + ": " + summary(current));
  while (!current.viable) {
    if (layout.insertions >= options.max_insertions)
      throw fabcore::NumericalError("layout: no viable layout within the cap of " +
                                    std::to_string(options.max_insertions) + " path insertions; " +
                                    first_failure(current) + " (raise emax or max-arcs)");
    if (no_time_for_evaluation())
      throw fabcore::NumericalError("layout: no viable layout within the time cap of " + cap_text() + ": " +
                                    std::to_string(layout.insertions) + " path insertions, and the next evaluation, " +
                                    "as long as the last, would end past it; " + first_failure(current) +
                                    " (raise emax, max-arcs or the time cap)");
    auto choose = [&]() -> Index {
      const Embedding& embedding = current.embedding;
      const PatchSampler sampler(surface, current);
      // Boundary loops of the failing patches that are not disks, marked on the corners of
      // the input faces they pass: a candidate that reaches two loops of one patch joins
      // them (an annulus cut across becomes a disk), which distance alone does not prefer.
      std::vector<std::vector<std::uint32_t>> loops_near(surface.num_vertices());
      std::uint32_t loop_id = 0;
      std::vector<Index> loop_patch;
      for (std::size_t p = 0; p < current.patches.patches.size(); ++p) {
        const Patch& patch = current.patches.patches[p];
        if (current.reports[p].viable || patch.disk) continue;
        for (const auto& loop : patch.boundary_loops) {
          for (Index local : loop) {
            const Index face = embedding.vertex_origin[patch.vertex_origin[local]].face;
            for (Index corner : surface.triangles[face]) {
              auto& marks = loops_near[corner];
              if (marks.empty() || marks.back() != loop_id) marks.push_back(loop_id);
            }
          }
          loop_patch.push_back(static_cast<Index>(p));
          ++loop_id;
        }
      }
      std::vector<Index> sources = boundary_vertices;
      sources.insert(sources.end(), feature_vertices.begin(), feature_vertices.end());
      for (Index id : layout.inserted)
        for (std::size_t i = 0; i < candidates[id].nodes.size(); ++i) sources.push_back(candidates[id].vertex(i));
      const std::vector<double> distance = distances_from(graph, sources);
      const double far = 10.0 * surface.bounding_box_diagonal() + 1.0;
      Index best = invalid_index;
      double best_score = -1.0;
      int best_joins = 0;
      std::vector<std::uint32_t> reached;
      for (Index c = 0; c < candidates.size(); ++c) {
        if (inserted_flag[c]) continue;
        const TracedPath& path = candidates[c];
        const bool splits = sampler.crosses_failing(all_curves[c]);
        double total = 0.0;
        reached.clear();
        for (std::size_t i = 0; i < path.nodes.size(); ++i) {
          total += std::min(distance[path.nodes[i]], far);
          for (std::uint32_t l : loops_near[path.vertex(i)]) reached.push_back(l);
        }
        if (!splits) continue;
        std::sort(reached.begin(), reached.end());
        reached.erase(std::unique(reached.begin(), reached.end()), reached.end());
        int joins = 0;
        for (std::size_t k = 1; k < reached.size(); ++k)
          if (loop_patch[reached[k]] == loop_patch[reached[k - 1]]) joins = 1;
        const double score = total / static_cast<double>(path.nodes.size());
        if (joins < best_joins || (joins == best_joins && !(score > best_score))) continue;
        if (!feature_edges.empty() && along_feature(path)) continue;
        bool tangential = false;
        for (Index id : layout.inserted)
          if (cross_tangentially(path, candidates[id])) {
            tangential = true;
            break;
          }
        if (tangential) continue;
        best = c;
        best_score = score;
        best_joins = joins;
      }
      return best;
    };
    fabcore::StageTimer choosing(choice_seconds);
    Index best = choose();
    if (best == invalid_index) {
      // None of the candidates reaches into a failing patch: trace some from inside them.
      // Where an inserted path passes a vertex, the node in its direction and the opposite
      // one are closed to the new paths.
      std::vector<std::uint8_t> blocked(graph.num_nodes(), 0);
      for (Index id : layout.inserted)
        for (Index node : candidates[id].nodes) {
          blocked[node] = 1;
          blocked[node ^ 2u] = 1;
        }
      std::vector<TracedPath> more = trace_into_failing(surface, graph, current, 6, blocked);
      std::vector<SurfaceCurve> more_curves = path_curves(surface, more);
      for (std::size_t k = 0; k < more.size(); ++k) {
        more_curves[k].path = static_cast<Index>(candidates.size());
        candidates.push_back(std::move(more[k]));
        all_curves.push_back(std::move(more_curves[k]));
        inserted_flag.push_back(0);
      }
      layout.traced_later += more.size();
      best = choose();
    }
    choosing.stop();
    if (best == invalid_index)
      throw fabcore::NumericalError(
          "layout: no candidate path splits the failing patches; " + first_failure(current) +
          " (raise emax, or remesh finer with --remesh --target-edge F: the mean edge is " +
          fraction(surface.mean_edge_length() / evaluator.diagonal()) + " of the diagonal)");
    layout.inserted.push_back(best);
    inserted_flag[best] = 1;
    ++layout.insertions;
    current = evaluate(curves_of(layout.inserted));
    tell("insert path " + std::to_string(best) + (candidates[best].loop ? " (loop)" : " (border to border)") + ": " +
         summary(current));
  }

  // Removal in reverse order of insertion; past the time cap the paths not yet tested stay
  // (the layout is viable with them).
  auto out_of_time = [&] {
    if (!no_time_for_evaluation()) return false;
    if (!layout.removals_stopped)
      tell("time cap reached (" + cap_text() + "): the paths not yet tested for removal stay");
    layout.removals_stopped = true;
    return true;
  };
  for (std::size_t k = layout.inserted.size(); k-- > 0;) {
    if (out_of_time()) break;
    std::vector<Index> trial = layout.inserted;
    const Index id = trial[k];
    trial.erase(trial.begin() + static_cast<long>(k));
    LayoutEvaluation evaluation = evaluate(curves_of(trial), true);
    if (evaluation.viable) {
      layout.inserted = trial;
      layout.removed.push_back(id);
      current = std::move(evaluation);
      tell("remove path " + std::to_string(id) + ": " + summary(current));
    }
  }

  if (options.tjunctions && !layout.inserted.empty()) {
    // Single arcs of the paths as traced, tested in reverse order of their path's insertion.
    const Embedding raw = embed_curves(surface, curves_of(layout.inserted), options.embedding);
    std::vector<std::uint8_t> active(raw.arcs.size(), 1);
    for (std::size_t k = layout.inserted.size(); k-- > 0 && !out_of_time();) {
      for (std::size_t a = 0; a < raw.arcs.size(); ++a) {
        if (raw.arcs[a].path != layout.inserted[k] || raw.arcs[a].closed) continue;
        active[a] = 0;
        // No arc may be left ending inside the surface with nothing to meet.
        std::vector<Index> valence(raw.surface.num_vertices(), 0);
        for (std::size_t b = 0; b < raw.arcs.size(); ++b)
          if (active[b] && !raw.arcs[b].closed) {
            ++valence[raw.arcs[b].vertices.front()];
            ++valence[raw.arcs[b].vertices.back()];
          }
        bool dangling = false;
        for (Index node : raw.nodes)
          dangling = dangling || (valence[node] == 1 && !raw.surface.vertex_on_boundary[node]);
        if (!dangling) {
          LayoutEvaluation evaluation = evaluate(raw, active, true);
          if (evaluation.viable) {
            current = std::move(evaluation);
            ++layout.removed_arcs;
            tell("remove an arc of path " + std::to_string(raw.arcs[a].path) + ": " + summary(current));
            continue;
          }
        }
        active[a] = 1;
      }
    }
  }
  if (options.reshape && no_time_for_evaluation()) {
    tell("not reshaped: the time cap (" + cap_text() + ") leaves no time for it");
  } else if (options.reshape) {
    const double moved = evaluator.reshape(current);
    layout.reshaped = moved >= 0.0;
    layout.reshape_displacement = std::max(moved, 0.0);
    tell(layout.reshaped ? "reshaped: rulings chosen again on the morphed patches, morphed again by at most " +
                               fraction(moved) + " of the diagonal"
                         : std::string("not reshaped: on the morphed patches a patch has no rulings or overlaps "
                                       "when flattened, or the second morph moves more than emax"));
  }
  layout.features = features.size();
  layout.candidates = candidates.size();
  layout.paths = std::move(candidates);
  layout.seconds = evaluator.seconds();
  layout.seconds.add("choice", choice_seconds);
  layout.evaluations = evaluator.evaluations();
  layout.models_made = evaluator.models_made();
  layout.result = std::move(current);
  return layout;
}

}  // namespace devfab
