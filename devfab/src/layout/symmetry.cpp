// The mirrored layout (see layout.h): the half surface glued to its image, the half's arcs,
// their images and the plane's trace embedded together, evaluated as they are (the arcs are
// smoothed already), then the plane's arcs removed where the layout stays viable.
#include "devfab/layout.h"

#include "fabcore/error.h"

#include <algorithm>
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

}  // namespace devfab
