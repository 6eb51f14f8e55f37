// The mirrored layout (see layout.h): the half surface glued to its image, the half's arcs,
// their images and the plane's trace embedded together, evaluated as they are (the arcs are
// smoothed already), then the plane's arcs removed where the layout stays viable.
#include "devfab/layout.h"

#include "fabcore/error.h"
#include "fabcore/kd_tree.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>

namespace devfab {
namespace {

std::string summary(const LayoutEvaluation& evaluation) {
  std::size_t failing = 0;
  for (const auto& report : evaluation.reports) failing += report.viable ? 0 : 1;
  char text[64];
  std::snprintf(text, sizeof text, "%.4g", evaluation.max_displacement);
  return std::to_string(evaluation.reports.size()) + " patches, " + std::to_string(failing) +
         " failing, largest displacement " + text;
}


Eigen::Vector3d reflected(Eigen::Vector3d p, int axis, double value) {
  p[axis] = 2.0 * value - p[axis];
  return p;
}

std::uint64_t edge_key(Index a, Index b) {
  return (static_cast<std::uint64_t>(std::min(a, b)) << 32) | static_cast<std::uint64_t>(std::max(a, b));
}

// Each local vertex of `patch` (triangles in the order of its faces) matched with the local
// vertex of `image` at the mirror image of its refined vertex, through the faces' images;
// empty when some vertex has no consistent match.
std::vector<Index> local_images(const Patch& patch, const Patch& image, const std::vector<Index>& vertex_image,
                                const std::vector<Index>& face_image, const std::vector<Index>& face_triangle) {
  std::vector<Index> result(patch.vertex_origin.size(), invalid_index);
  for (std::size_t t = 0; t < patch.triangles.size(); ++t) {
    const Index other = face_triangle[face_image[patch.faces[t]]];
    for (Index w : patch.triangles[t]) {
      Index match = invalid_index;
      for (Index u : image.triangles[other])
        if (image.vertex_origin[u] == vertex_image[patch.vertex_origin[w]]) match = u;
      if (match == invalid_index || (result[w] != invalid_index && result[w] != match)) return {};
      result[w] = match;
    }
  }
  for (Index w : result)
    if (w == invalid_index) return {};
  return result;
}

// The flattening of a patch that is its own mirror image (local vertex w's image
// image[w]) made exactly symmetric under (u, v) -> (u, -v): moved to its centroid, turned so
// that the reflection which best maps each point onto its image's is the one about the u
// axis, and averaged with its reflection. Empty when no such reflection is defined.
std::vector<Eigen::Vector2d> symmetric_flattening(const std::vector<Eigen::Vector2d>& uv, const std::vector<Index>& image) {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  for (const auto& p : uv) centre += p;
  centre /= static_cast<double>(uv.size());
  // The reflection x -> Q x about the line at angle a maximises sum image . Q x, which is
  // linear in (cos 2a, sin 2a).
  double c = 0.0, s = 0.0;
  for (std::size_t w = 0; w < uv.size(); ++w) {
    const Eigen::Vector2d x = uv[w] - centre, y = uv[image[w]] - centre;
    c += y.x() * x.x() - y.y() * x.y();
    s += y.x() * x.y() + y.y() * x.x();
  }
  if (!(std::hypot(c, s) > 0.0)) return {};
  const Eigen::Rotation2Dd turn(-0.5 * std::atan2(s, c));
  std::vector<Eigen::Vector2d> turned(uv.size());
  for (std::size_t w = 0; w < uv.size(); ++w) turned[w] = turn * (uv[w] - centre);
  std::vector<Eigen::Vector2d> result(uv.size());
  for (std::size_t w = 0; w < uv.size(); ++w) {
    const Eigen::Vector2d& other = turned[image[w]];
    result[w] = Eigen::Vector2d(0.5 * (turned[w].x() + other.x()), 0.5 * (turned[w].y() - other.y()));
  }
  return result;
}

}  // namespace

MirroredLayout mirror_layout(const TriangleSurface& half, const Curvature& half_curvature, const Layout& half_layout,
                             int axis, double value, const LayoutOptions& options) {
  const Index vertex_count = static_cast<Index>(half.num_vertices());
  const Index face_count = static_cast<Index>(half.num_faces());
  std::vector<std::uint8_t> on_plane(vertex_count, 0);
  for (Index v = 0; v < vertex_count; ++v) on_plane[v] = half.positions[v][axis] == value;

  // The glued surface: the half's vertices and faces first, then the images of the vertices
  // off the plane and of every face (turned over, so it faces out as its original does).
  std::vector<Eigen::Vector3d> positions = half.positions;
  std::vector<Index> image(vertex_count);
  for (Index v = 0; v < vertex_count; ++v) {
    if (on_plane[v]) {
      image[v] = v;
      continue;
    }
    Eigen::Vector3d p = half.positions[v];
    p[axis] = 2.0 * value - p[axis];
    image[v] = static_cast<Index>(positions.size());
    positions.push_back(p);
  }
  std::vector<std::array<Index, 3>> triangles = half.triangles;
  for (const auto& t : half.triangles) triangles.push_back({image[t[0]], image[t[2]], image[t[1]]});
  MirroredLayout result;
  result.surface = assemble_triangle_surface(std::move(positions), std::move(triangles));
  Curvature curvature;
  curvature.face_anisotropy = half_curvature.face_anisotropy;
  curvature.face_anisotropy.insert(curvature.face_anisotropy.end(), half_curvature.face_anisotropy.begin(),
                                   half_curvature.face_anisotropy.end());

  // The half's arcs as laid out, and their images.
  const Embedding& laid = half_layout.result.embedding;
  Index next_path = 0;
  for (const auto& arc : laid.arcs) next_path = std::max(next_path, arc.path + 1);
  std::vector<SurfaceCurve> curves;
  for (int side = 0; side < 2; ++side)
    for (const auto& arc : laid.arcs) {
      SurfaceCurve curve;
      curve.closed = arc.closed;
      curve.path = side == 0 ? arc.path : arc.path + next_path;
      const std::size_t count = arc.closed ? arc.vertices.size() - 1 : arc.vertices.size();
      for (std::size_t i = 0; i < count; ++i) {
        SurfacePoint point = laid.vertex_origin[arc.vertices[i]];
        if (side == 1) {
          point.face += face_count;
          std::swap(point.weights[1], point.weights[2]);
        }
        curve.points.push_back(point);
      }
      curves.push_back(std::move(curve));
    }
  // The plane's trace: chains of the half's boundary edges on the plane.
  const Index plane_path = 2 * next_path;
  std::vector<std::vector<Index>> neighbours(vertex_count);
  for (Index e = 0; e < half.num_edges(); ++e) {
    const auto& ends = half.edge_vertices[e];
    if (!half.is_boundary_edge(e) || !on_plane[ends[0]] || !on_plane[ends[1]]) continue;
    neighbours[ends[0]].push_back(ends[1]);
    neighbours[ends[1]].push_back(ends[0]);
  }
  std::vector<std::uint8_t> visited(vertex_count, 0);
  auto walk = [&](Index start, bool closed) {
    SurfaceCurve curve;
    curve.closed = closed;
    curve.path = plane_path;
    Index previous = invalid_index, v = start;
    while (v != invalid_index && !visited[v]) {
      visited[v] = 1;
      curve.points.push_back(vertex_point(result.surface, v));
      Index next = invalid_index;
      for (Index w : neighbours[v])
        if (w != previous && !visited[w]) next = w;
      previous = v;
      v = next;
    }
    if (curve.points.size() >= 2) curves.push_back(std::move(curve));
  };
  for (Index v = 0; v < vertex_count; ++v)  // open chains from their ends
    if (!visited[v] && neighbours[v].size() == 1) walk(v, false);
  for (Index v = 0; v < vertex_count; ++v)  // what is left are loops
    if (!visited[v] && neighbours[v].size() == 2) walk(v, true);

  LayoutOptions glued = options;
  glued.smoothing.iterations = 0;
  glued.mirror_axis = axis;
  glued.mirror_value = value;
  LayoutEvaluator evaluator(result.surface, curvature, glued);
  const Embedding raw = embed_curves(result.surface, curves, glued.embedding);
  std::vector<std::uint8_t> active(raw.arcs.size(), 1);
  LayoutEvaluation current = evaluator.evaluate(raw, active);
  if (options.progress) options.progress("mirrored: " + summary(current));
  if (!current.viable) {
    std::string why;
    for (std::size_t p = 0; p < current.reports.size() && why.empty(); ++p)
      if (!current.reports[p].viable) why = "patch " + std::to_string(p) + ": " + current.reports[p].failure;
    throw fabcore::NumericalError("symmetry: the mirrored layout is not viable once its halves are held together; " +
                                  why + " (lower emax for the half or lay out without --symmetry)");
  }
  // Patches merged with their images where the layout allows it.
  for (std::size_t a = 0; a < raw.arcs.size(); ++a) {
    if (raw.arcs[a].path != plane_path) continue;
    ++result.plane_arcs;
    active[a] = 0;
    std::vector<Index> valence(raw.surface.num_vertices(), 0);
    for (std::size_t b = 0; b < raw.arcs.size(); ++b)
      if (active[b] && !raw.arcs[b].closed) {
        ++valence[raw.arcs[b].vertices.front()];
        ++valence[raw.arcs[b].vertices.back()];
      }
    bool dangling = false;
    for (Index node : raw.nodes) dangling = dangling || (valence[node] == 1 && !raw.surface.vertex_on_boundary[node]);
    if (!dangling) {
      LayoutEvaluation evaluation = evaluator.evaluate(raw, active, true);
      if (evaluation.viable) {
        current = std::move(evaluation);
        ++result.merged;
        if (options.progress) options.progress("merge across the plane: " + summary(current));
        continue;
      }
    }
    active[a] = 1;
  }
  result.layout = half_layout;
  if (options.reshape) {
    const double moved = evaluator.reshape(current);
    result.layout.reshaped = moved >= 0.0;
    result.layout.reshape_displacement = std::max(moved, 0.0);
  }
  result.layout.evaluations += evaluator.evaluations();
  result.layout.models_made += evaluator.models_made();
  for (const auto& [name, seconds] : evaluator.seconds().list()) result.layout.seconds.add(name, seconds);
  result.layout.result = std::move(current);
  return result;
}

MirrorMap mirror_models(const Embedding& embedding, const PatchLayout& layout,
                        std::vector<std::shared_ptr<const PatchModel>>& models, int axis, double value,
                        double diagonal, const RulingOptions& options) {
  const TriangleSurface& surface = embedding.surface;
  const std::size_t vertex_count = surface.num_vertices(), face_count = surface.num_faces();
  MirrorMap map;
  map.axis = axis;
  map.value = value;
  map.patch_image.assign(layout.patches.size(), invalid_index);
  map.vertex_image.resize(layout.patches.size());
  if (vertex_count == 0 || axis < 0 || axis > 2) return map;
  // The image of each refined vertex and face (invalid where there is none).
  const fabcore::KdTree tree(surface.positions);
  const double tolerance = 1e-6 * diagonal;
  std::vector<Index> vertex_image(vertex_count, invalid_index);
  std::vector<fabcore::Neighbour> nearest;
  for (Index v = 0; v < vertex_count; ++v) {
    tree.knn(reflected(surface.positions[v], axis, value), 1, nearest);
    if (!nearest.empty() && nearest.front().squared_distance <= tolerance * tolerance)
      vertex_image[v] = nearest.front().index;
  }
  std::map<std::array<Index, 3>, Index> face_at;
  for (Index f = 0; f < face_count; ++f) {
    std::array<Index, 3> corners = surface.triangles[f];
    std::sort(corners.begin(), corners.end());
    face_at.emplace(corners, f);
  }
  std::vector<Index> face_image(face_count, invalid_index);
  for (Index f = 0; f < face_count; ++f) {
    std::array<Index, 3> corners;
    for (int i = 0; i < 3; ++i) corners[i] = vertex_image[surface.triangles[f][i]];
    if (std::count(corners.begin(), corners.end(), invalid_index) > 0) continue;
    std::sort(corners.begin(), corners.end());
    const auto found = face_at.find(corners);
    if (found != face_at.end()) face_image[f] = found->second;
  }
  // Each patch's image: the patch of its faces' images, when they are all in one.
  const std::size_t count = layout.patches.size();
  std::vector<Index> face_triangle(face_count, invalid_index);
  std::vector<Index> patch_image(count, invalid_index);
  for (std::size_t p = 0; p < count; ++p) {
    const Patch& patch = layout.patches[p];
    for (std::size_t t = 0; t < patch.faces.size(); ++t) face_triangle[patch.faces[t]] = static_cast<Index>(t);
    Index image = invalid_index;
    bool whole = !patch.faces.empty();
    for (Index f : patch.faces) {
      const Index g = face_image[f];
      const Index q = g == invalid_index ? invalid_index : layout.face_patch[g];
      if (q == invalid_index || (image != invalid_index && q != image)) whole = false;
      image = q;
    }
    if (whole && layout.patches[image].faces.size() == patch.faces.size()) patch_image[p] = image;
  }
  auto local_positions = [&](const Patch& patch) {
    std::vector<Eigen::Vector3d> local;
    local.reserve(patch.vertex_origin.size());
    for (Index v : patch.vertex_origin) local.push_back(surface.positions[v]);
    return local;
  };
  auto usable = [&](std::size_t p) {
    return models[p] != nullptr && models[p]->simple;
  };
  std::vector<std::shared_ptr<const PatchModel>> replaced(count);
  std::vector<std::vector<Index>> local(count);  // local vertex -> the image patch's
#pragma omp parallel for schedule(dynamic, 1)
  for (long k = 0; k < static_cast<long>(count); ++k) {
    const std::size_t p = static_cast<std::size_t>(k);
    const Index q = patch_image[p];
    if (q == invalid_index || patch_image[q] != p || !usable(std::min<std::size_t>(p, q))) continue;
    const Patch& patch = layout.patches[p];
    std::vector<Index> image = local_images(patch, layout.patches[q], vertex_image, face_image, face_triangle);
    if (image.empty()) continue;
    if (q == p) {
      // Its own image: flattened and ruled symmetrically.
      const std::vector<Eigen::Vector2d> uv(models[p]->uv.begin(),
                                            models[p]->uv.begin() + static_cast<long>(patch.vertex_origin.size()));
      const std::vector<Eigen::Vector2d> symmetric = symmetric_flattening(uv, image);
      if (symmetric.empty()) continue;
      RulingChoice choice;
      choice.symmetric = true;
      replaced[p] = std::make_shared<const PatchModel>(rule_patch(patch, local_positions(patch), symmetric, options, choice));
    } else if (q < p) {
      // The image of patch q (the first of the two): its flattening and its lines reflected.
      const PatchModel& model = *models[q];
      std::vector<Eigen::Vector2d> uv(patch.vertex_origin.size());
      for (std::size_t w = 0; w < uv.size(); ++w) uv[w] = Eigen::Vector2d(model.uv[image[w]].x(), -model.uv[image[w]].y());
      RulingChoice choice;
      choice.given = true;
      choice.family = model.family + " (mirrored)";
      for (std::size_t l = 0; l < model.line_point.size(); ++l)
        choice.lines.push_back({Eigen::Vector2d(model.line_point[l].x(), -model.line_point[l].y()),
                                Eigen::Vector2d(model.line_direction[l].x(), -model.line_direction[l].y())});
      replaced[p] = std::make_shared<const PatchModel>(rule_patch(patch, local_positions(patch), uv, options, choice));
    }
    local[p] = std::move(image);
  }
  // A pair is mirrored when the later of the two (or a patch that is its own image) was made
  // again from the other.
  std::vector<std::uint8_t> mirrored(count, 0);
  for (std::size_t p = 0; p < count; ++p)
    mirrored[p] = !local[p].empty() && replaced[std::max<std::size_t>(p, patch_image[p])] != nullptr;
  for (std::size_t p = 0; p < count; ++p)
    if (replaced[p] != nullptr) models[p] = std::move(replaced[p]);
  // The model vertices' images: a patch vertex's through its refined vertex, a split's
  // through the two vertices it splits (an edge is split once, whichever line splits it).
  for (std::size_t p = 0; p < count; ++p) {
    const Index q = patch_image[p];
    if (!mirrored[p] || !mirrored[q]) continue;
    const PatchModel& model = *models[p];
    const PatchModel& other = *models[q];
    const std::size_t base = local[p].size();
    std::unordered_map<std::uint64_t, Index> split_at;
    for (Index v = static_cast<Index>(base); v < other.positions.size(); ++v) {
      const auto& ends = other.split_ends[v];
      split_at.emplace(edge_key(ends[0], ends[1]), v);
    }
    std::vector<Index> image(model.positions.size(), invalid_index);
    bool whole = other.positions.size() == model.positions.size();
    for (std::size_t v = 0; v < model.positions.size() && whole; ++v) {
      if (v < base) {
        image[v] = local[p][v];
        continue;
      }
      const Index a = image[model.split_ends[v][0]], b = image[model.split_ends[v][1]];
      const auto found = split_at.find(edge_key(a, b));
      whole = found != split_at.end();
      if (whole) image[v] = found->second;
    }
    if (!whole) continue;
    map.patch_image[p] = q;
    map.vertex_image[p] = std::move(image);
  }
  return map;
}

void symmetrise_morph(MorphResult& morph, const std::vector<std::shared_ptr<const PatchModel>>& models,
                      const MirrorMap& map) {
  if (map.axis < 0) return;
  const std::vector<std::vector<Eigen::Vector3d>> solved = morph.positions;
  morph.max_displacement = 0.0;
  for (std::size_t p = 0; p < morph.positions.size(); ++p) {
    const Index q = map.patch_image[p];
    if (q != invalid_index && map.patch_image[q] == p && solved[p].size() == map.vertex_image[p].size() &&
        solved[q].size() == solved[p].size())
      for (std::size_t v = 0; v < solved[p].size(); ++v)
        morph.positions[p][v] = 0.5 * (solved[p][v] + reflected(solved[q][map.vertex_image[p][v]], map.axis, map.value));
    if (models[p] == nullptr) continue;
    morph.patch_displacement[p] = 0.0;
    for (std::size_t v = 0; v < morph.positions[p].size(); ++v)
      morph.patch_displacement[p] = std::max(morph.patch_displacement[p], (morph.positions[p][v] - models[p]->positions[v]).norm());
    morph.max_displacement = std::max(morph.max_displacement, morph.patch_displacement[p]);
  }
}

}  // namespace devfab
