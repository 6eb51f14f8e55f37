// The morph of a layout into ruled patches (thesis 4.2.3.4, eq. 4.10 to 4.14, read with the
// errata of DESIGN.md section 7): one sparse least-squares problem over the vertices of
// every modelled patch (each patch with its own copy of its boundary), solved with
// fabcore::LeastSquares for the three coordinates at once.
//
//   E_approx   every vertex near where it was (the errata: all vertices, all measured);
//   E_laplace  every vertex off the rulings (B and I) where its neighbours' cotangent-
//              weighted average (weights of the flattened patch) puts it, up to the offset it
//              has from that average on the input: the morph's displacement stays smooth.
//              Eq. 4.12 read literally (no offset) would pull each boundary vertex into its
//              patch (a half ring's average lies inside), flatten every crease and bend a
//              cylinder towards its axis, displacements no ruled surface needs: the
//              straightness of the rulings is what makes the patch ruled;
//   E_straight consecutive ruling vertices on a straight line, at the parameters of the plane,
//              each triplet's residual scaled to the sagitta its curvature would give the
//              whole ruling: a plain second difference weakens as h^2, and its sum over a
//              ruling as N^-3, as the mesh is refined, so that 1e5 would not hold a ruling
//              of 70 vertices straight (it holds one of 10);
//   E_seams    each boundary vertex on its twin of the neighbouring patch: a copy of the same
//              vertex, or the point of the neighbour's boundary edge at the same place;
//   E_smooth   along each side, the second difference of consecutive boundary vertices as
//              it was (no wiggles the input does not have);
//   E_flat     across the rulings, the second difference of three consecutive rulings (a
//              ruling vertex and the points of the neighbouring rulings across from it) as it
//              was, weighted by the isotropy 1 - anisotropy. Penalising the difference itself
//              (thesis) would flatten every cylinder across its rulings; its purpose, no fold
//              along a ruling that the input does not have, is what keeps it as it was.
#include "devfab/patches.h"

#include "fabcore/least_squares.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <unordered_map>

namespace devfab {
namespace {

using Row = std::vector<std::pair<Eigen::Index, double>>;

double bounded_cotangent(const Eigen::Vector2d& u, const Eigen::Vector2d& v) {
  const double cross = std::abs(u.x() * v.y() - u.y() * v.x());
  if (!(cross > 0.0)) return 1e3;
  return std::clamp(u.dot(v) / cross, 1e-3, 1e3);
}

std::uint64_t undirected(Index a, Index b) {
  return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | static_cast<std::uint64_t>(std::max(a, b));
}

// One side of a refined path edge as a patch sees it: the model vertices along the patch's
// local edge, by their parameter from the refined vertex `from`.
struct EdgeSide {
  std::size_t model;
  Index from;
  std::vector<std::pair<double, Index>> points;  // (parameter, model vertex)
};

}  // namespace

MorphResult morph_layout(const Embedding& embedding, const PatchLayout& layout,
                         const std::vector<const PatchModel*>& models, const std::vector<double>& isotropy,
                         const MorphWeights& weights) {
  MorphResult result;
  const std::size_t patch_count = layout.patches.size();
  std::vector<Eigen::Index> offset(patch_count + 1, 0);
  for (std::size_t p = 0; p < patch_count; ++p)
    offset[p + 1] = offset[p] + (models[p] != nullptr ? static_cast<Eigen::Index>(models[p]->positions.size()) : 0);
  const Eigen::Index unknowns = offset[patch_count];
  result.unknowns = static_cast<std::size_t>(unknowns);
  result.positions.resize(patch_count);
  result.patch_displacement.assign(patch_count, 0.0);
  if (unknowns == 0) return result;
  // AMD alone: CHOLMOD's default also tries METIS on a system this large and keeps METIS's
  // sparser factor (15.8 million entries against AMD's 22.1 on an 80 000-face torus), but
  // the analysis costs more than the denser factor: devfab run on that torus at emax 0.02
  // took 22.2 s with the default, 20.0 s with AMD alone (morph 13.2 s to 10.9 s); at 0.01,
  // 42.6 s to 38.6 s; the same strips to the last digit of the report.
  fabcore::CholeskyOptions amd;
  amd.ordering = fabcore::CholeskyOrdering::amd;
  fabcore::LeastSquares problem(unknowns, 3, amd);
  auto add = [&](const Row& row, const Eigen::Vector3d& rhs, double weight) {
    if (weight > 0.0) problem.add_row(row, rhs.transpose(), weight);
  };

  for (std::size_t p = 0; p < patch_count; ++p) {
    const PatchModel* model = models[p];
    if (model == nullptr) continue;
    const Eigen::Index base = offset[p];
    const std::vector<Eigen::Vector3d>& x = model->positions;
    const std::size_t count = x.size();
    auto id = [base](Index v) { return base + static_cast<Eigen::Index>(v); };

    // E_approx.
    for (Index v = 0; v < count; ++v) add({{id(v), 1.0}}, x[v], weights.approx);

    // E_straight, and which vertices lie on rulings. A vertex on two rulings (where the
    // lines of a fan converge, closer than the snapping tolerance, and at its apex) cannot
    // lie on both lines: it is left out of the straightness of each, or the lines would be
    // bent towards one another (a flat triangle's fan moved by 13 % of its diagonal).
    std::vector<std::uint8_t> on_ruling(count, 0);
    for (const auto& chain : model->rulings)
      for (Index v : chain) on_ruling[v] = on_ruling[v] < 2 ? on_ruling[v] + 1 : 2;
    for (std::size_t r = 0; r < model->rulings.size(); ++r) {
      std::vector<Index> chain;
      for (Index v : model->rulings[r])
        if (on_ruling[v] == 1) chain.push_back(v);
      if (chain.size() < 3) continue;
      const Eigen::Vector2d& d = model->line_direction[model->ruling_line[r]];
      const double length = std::abs(d.dot(model->uv[chain.back()] - model->uv[chain.front()]));
      // Spacings below a quarter of the mean count as that much: two vertices snapped close
      // together would otherwise scale their triplet beyond what the solver can resolve.
      const double least = 0.25 * length / static_cast<double>(chain.size() - 1);
      for (std::size_t k = 1; k + 1 < chain.size(); ++k) {
        const double sa = d.dot(model->uv[chain[k - 1]]), sb = d.dot(model->uv[chain[k]]), sc = d.dot(model->uv[chain[k + 1]]);
        const double before = std::max(std::abs(sb - sa), least), after = std::max(std::abs(sc - sb), least);
        if (!(std::abs(sc - sa) > 0.0)) continue;
        const double alpha = (sc - sb) / (sc - sa);
        // The second difference over spacings h1, h2 is the curvature times h1 h2 / 2; scaled
        // by L^2 / (4 h1 h2) it is the sagitta the whole ruling of length L would have at
        // that curvature, a length whatever the number of vertices on the ruling. The scale
        // is capped at 1000 (a ruling of 60 evenly spaced vertices): with 1e5 on top the
        // normal equations stay within what double precision resolves, and a ruling of N
        // vertices still outweighs its vertices' E_approx by 1.6e13 / N^4 (over 100 for
        // N = 600).
        const double scale = std::min(length * length / (4.0 * before * after), 1000.0);
        add({{id(chain[k - 1]), scale * alpha}, {id(chain[k + 1]), scale * (1.0 - alpha)}, {id(chain[k]), -scale}},
            Eigen::Vector3d::Zero(), weights.straight);
      }
    }

    // E_laplace over B and I, cotangent weights of the flattened patch.
    // Each vertex's neighbours in increasing order, each weight summed over the triangles in
    // their order: (vertex, neighbour, weight) sorted stably by the pair, then merged.
    struct HalfWeight {
      Index from, to;
      double weight;
    };
    std::vector<HalfWeight> halves;
    halves.reserve(6 * model->triangles.size());
    for (const auto& t : model->triangles) {
      for (int i = 0; i < 3; ++i) {
        const Index a = t[i], b = t[(i + 1) % 3], c = t[(i + 2) % 3];
        const double w = 0.5 * bounded_cotangent(model->uv[a] - model->uv[c], model->uv[b] - model->uv[c]);
        halves.push_back({a, b, w});
        halves.push_back({b, a, w});
      }
    }
    std::stable_sort(halves.begin(), halves.end(), [](const HalfWeight& l, const HalfWeight& r) {
      return l.from < r.from || (l.from == r.from && l.to < r.to);
    });
    std::vector<std::pair<Index, double>> ring;
    for (std::size_t k = 0; k < halves.size();) {
      const Index v = halves[k].from;
      ring.clear();
      for (; k < halves.size() && halves[k].from == v; ++k) {
        if (!ring.empty() && ring.back().first == halves[k].to) {
          ring.back().second += halves[k].weight;
        } else {
          ring.emplace_back(halves[k].to, halves[k].weight);
        }
      }
      if (on_ruling[v]) continue;
      double total = 0.0;
      for (const auto& [u, w] : ring) total += w;
      Row row{{id(v), 1.0}};
      Eigen::Vector3d laplacian = x[v];
      for (const auto& [u, w] : ring) {
        row.emplace_back(id(u), -w / total);
        laplacian -= (w / total) * x[u];
      }
      add(row, laplacian, weights.laplace);
    }

    // E_smooth along each side.
    for (const auto& side : model->sides)
      for (std::size_t k = 1; k + 1 < side.size(); ++k) {
        const Index a = side[k - 1], b = side[k], c = side[k + 1];
        const double before = (x[b] - x[a]).norm(), after = (x[c] - x[b]).norm();
        if (!(before + after > 0.0)) continue;
        const double alpha = after / (before + after);
        add({{id(a), alpha}, {id(c), 1.0 - alpha}, {id(b), -1.0}}, alpha * x[a] + (1.0 - alpha) * x[c] - x[b],
            weights.smooth);
      }

    // E_flat across the rulings: from each ruling vertex along the normal of its line to the
    // rulings of the lines before and after it.
    // The isotropy at a vertex: the mean over the model triangles around it (of the input
    // faces they lie in), so that it does not depend on which of them is named first.
    std::vector<double> vertex_isotropy(count, 0.0);
    {
      std::vector<int> around(count, 0);
      const Patch& patch = layout.patches[p];
      for (std::size_t t = 0; t < model->triangles.size(); ++t) {
        const double value = isotropy[embedding.face_origin[patch.faces[model->triangle_base[t]]]];
        for (Index v : model->triangles[t]) {
          vertex_isotropy[v] += value;
          ++around[v];
        }
      }
      for (std::size_t v = 0; v < count; ++v) vertex_isotropy[v] /= std::max(around[v], 1);
    }
    std::unordered_map<Index, std::vector<std::size_t>> line_rulings;
    for (std::size_t r = 0; r < model->rulings.size(); ++r) line_rulings[model->ruling_line[r]].push_back(r);
    for (std::size_t r = 0; r < model->rulings.size(); ++r) {
      const Index line = model->ruling_line[r];
      const Eigen::Vector2d& d = model->line_direction[line];
      const Eigen::Vector2d n(-d.y(), d.x());
      for (Index v : model->rulings[r]) {
        struct Hit {
          double along = std::numeric_limits<double>::infinity();
          Index a = invalid_index, b = invalid_index;
          double mu = 0.0;
        };
        Hit hits[2];  // [0]: the line before (negative side expected), [1]: the line after
        for (int side = 0; side < 2; ++side) {
          if (side == 0 && line == 0) continue;
          const Index other = side == 0 ? line - 1 : line + 1;
          const auto found = line_rulings.find(other);
          if (found == line_rulings.end()) continue;
          for (std::size_t q : found->second) {
            const auto& chain = model->rulings[q];
            for (std::size_t k = 0; k + 1 < chain.size(); ++k) {
              const Eigen::Vector2d a = model->uv[chain[k]], e = model->uv[chain[k + 1]] - a;
              // uv[v] + lambda n = a + mu e
              const double determinant = n.x() * (-e.y()) - n.y() * (-e.x());
              if (!(std::abs(determinant) > 0.0)) continue;
              const Eigen::Vector2d g = a - model->uv[v];
              const double lambda = (g.x() * (-e.y()) - g.y() * (-e.x())) / determinant;
              const double mu = (n.x() * g.y() - n.y() * g.x()) / determinant;
              if (mu < 0.0 || mu > 1.0) continue;
              if (std::abs(lambda) < std::abs(hits[side].along)) hits[side] = {lambda, chain[k], chain[k + 1], mu};
            }
          }
        }
        if (hits[0].a == invalid_index || hits[1].a == invalid_index) continue;
        if (!(hits[0].along * hits[1].along < 0.0)) continue;
        const double alpha = hits[1].along / (hits[1].along - hits[0].along);
        const double weight = weights.flat * vertex_isotropy[v];
        const Row row{{id(hits[0].a), alpha * (1.0 - hits[0].mu)}, {id(hits[0].b), alpha * hits[0].mu},
                      {id(hits[1].a), (1.0 - alpha) * (1.0 - hits[1].mu)}, {id(hits[1].b), (1.0 - alpha) * hits[1].mu},
                      {id(v), -1.0}};
        Eigen::Vector3d target = -x[v];
        for (std::size_t k = 0; k + 1 < row.size(); ++k) target += row[k].second * x[row[k].first - base];
        add(row, target, weight);
      }
    }
  }

  // E_seams. Copies of one refined vertex (one per patch fan around it) are held together.
  std::unordered_map<Index, std::vector<std::pair<std::size_t, Index>>> copies;  // refined vertex -> (patch, model vertex)
  std::unordered_map<std::uint64_t, std::vector<EdgeSide>> sides;  // refined edge -> its sides
  std::unordered_map<std::uint64_t, std::uint8_t> left_out_edges;
  for (std::size_t p = 0; p < patch_count; ++p) {
    const Patch& patch = layout.patches[p];
    const PatchModel* model = models[p];
    if (model == nullptr) {
      // A patch left out holds its boundary where it is: its copies are fixed points.
      for (const auto& loop : patch.boundary_loops)
        for (std::size_t k = 0; k < loop.size(); ++k) {
          copies[patch.vertex_origin[loop[k]]].emplace_back(p, loop[k]);
          left_out_edges[undirected(patch.vertex_origin[loop[k]], patch.vertex_origin[loop[(k + 1) % loop.size()]])] = 1;
        }
      continue;
    }
    for (const auto& loop : patch.boundary_loops) {
      for (std::size_t k = 0; k < loop.size(); ++k) {
        const Index a = loop[k], b = loop[(k + 1) % loop.size()];
        copies[patch.vertex_origin[a]].emplace_back(p, a);
        EdgeSide side{p, patch.vertex_origin[a], {{0.0, a}, {1.0, b}}};
        sides[undirected(patch.vertex_origin[a], patch.vertex_origin[b])].push_back(side);
      }
    }
  }
  // Split points of each side, by their parameter from the side's `from` vertex: each
  // model's split vertices gathered once by the edge they split.
  std::vector<std::unordered_map<std::uint64_t, std::vector<Index>>> splits(patch_count);
  for (std::size_t p = 0; p < patch_count; ++p) {
    const PatchModel* model = models[p];
    if (model == nullptr) continue;
    for (Index v = 0; v < model->positions.size(); ++v) {
      const auto& ends = model->edge_ends[v];
      if (model->base_vertex[v] != invalid_index || ends[0] == invalid_index) continue;
      splits[p][undirected(ends[0], ends[1])].push_back(v);
    }
  }
  for (auto& [key, list] : sides)
    for (EdgeSide& side : list) {
      const PatchModel& model = *models[side.model];
      const Index a = side.points.front().second, b = side.points.back().second;
      const auto found = splits[side.model].find(undirected(a, b));
      if (found == splits[side.model].end()) continue;
      for (Index v : found->second) {
        const auto& ends = model.edge_ends[v];
        if (ends[0] == a && ends[1] == b) side.points.emplace_back(model.edge_t[v], v);
        if (ends[0] == b && ends[1] == a) side.points.emplace_back(1.0 - model.edge_t[v], v);
      }
      std::sort(side.points.begin(), side.points.end());
    }
  auto unknown = [&](std::size_t p, Index v) { return offset[p] + static_cast<Eigen::Index>(v); };
  for (auto& [vertex, list] : copies) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
    const Eigen::Vector3d& at = embedding.surface.positions[vertex];
    // Every two copies held together (a chain in the patches' order would make the morph
    // depend on how the patches are numbered, and break a mirror-symmetric layout's symmetry).
    std::size_t held = list.size();
    for (std::size_t k = 0; k < list.size(); ++k) {
      if (models[list[k].first] == nullptr) continue;
      for (std::size_t j = 0; j < k; ++j)
        if (models[list[j].first] != nullptr)
          add({{unknown(list[j].first, list[j].second), 1.0}, {unknown(list[k].first, list[k].second), -1.0}},
              Eigen::Vector3d::Zero(), weights.seams);
      held = k;
    }
    const bool fixed_copy = std::any_of(list.begin(), list.end(), [&](const auto& c) { return models[c.first] == nullptr; });
    if (fixed_copy && held < list.size())
      add({{unknown(list[held].first, list[held].second), 1.0}}, at, weights.seams);
  }
  for (auto& [key, list] : sides) {
    if (list.size() != 2) continue;  // the surface's own boundary, or a patch left out
    for (int s = 0; s < 2; ++s) {
      const EdgeSide& side = list[s];
      const EdgeSide& other = list[1 - s];
      const PatchModel& model = *models[side.model];
      for (const auto& [t, v] : side.points) {
        if (model.base_vertex[v] != invalid_index) continue;
        const double there = other.from == side.from ? t : 1.0 - t;
        const auto& points = other.points;
        std::size_t k = 1;
        while (k + 1 < points.size() && points[k].first < there) ++k;
        const double span = points[k].first - points[k - 1].first;
        const double mu = span > 0.0 ? std::clamp((there - points[k - 1].first) / span, 0.0, 1.0) : 0.0;
        add({{unknown(side.model, v), 1.0},
             {unknown(other.model, points[k - 1].second), -(1.0 - mu)},
             {unknown(other.model, points[k].second), -mu}},
            Eigen::Vector3d::Zero(), weights.seams);
      }
    }
  }
  // Split points of a side whose other side is a patch left out hold to where they are.
  for (auto& [key, list] : sides) {
    if (list.size() != 1 || left_out_edges.count(key) == 0) continue;
    const EdgeSide& side = list.front();
    const PatchModel& model = *models[side.model];
    for (const auto& [t, v] : side.points)
      if (model.base_vertex[v] == invalid_index) add({{unknown(side.model, v), 1.0}}, model.positions[v], weights.seams);
  }

  const Eigen::MatrixXd solution = problem.solve();
  for (std::size_t p = 0; p < patch_count; ++p) {
    const PatchModel* model = models[p];
    if (model == nullptr) continue;
    auto& positions = result.positions[p];
    positions.resize(model->positions.size());
    for (Index v = 0; v < model->positions.size(); ++v) {
      positions[v] = solution.row(offset[p] + static_cast<Eigen::Index>(v)).transpose();
      const double moved = (positions[v] - model->positions[v]).norm();
      result.patch_displacement[p] = std::max(result.patch_displacement[p], moved);
    }
    result.max_displacement = std::max(result.max_displacement, result.patch_displacement[p]);
  }
  return result;
}

}  // namespace devfab
