// Input preparation (thesis 4.2.1) on CGAL's Surface_mesh: soup checks and repair, one
// conversion, degenerate-face removal, and isotropic remeshing (CGAL Polygon Mesh
// Processing) when the triangles are poor. This is the one translation unit that includes
// the remeshing headers.
#include "devfab/prepare.h"

#include "fabcore/constants.h"
#include "fabcore/error.h"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_mesh_processing/border.h>
#include <CGAL/Polygon_mesh_processing/clip.h>
#include <CGAL/Polygon_mesh_processing/connected_components.h>
#include <CGAL/Polygon_mesh_processing/detect_features.h>
#include <CGAL/Polygon_mesh_processing/distance.h>
#include <CGAL/Polygon_mesh_processing/manifoldness.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/remesh.h>
#include <CGAL/Polygon_mesh_processing/repair.h>
#include <CGAL/Polygon_mesh_processing/repair_degeneracies.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/self_intersections.h>
#include <CGAL/Surface_mesh.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <iterator>
#include <map>
#include <sstream>

namespace devfab {
namespace {

namespace PMP = CGAL::Polygon_mesh_processing;
using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
using VertexHandle = Mesh::Vertex_index;
using FaceHandle = Mesh::Face_index;
using HalfedgeHandle = Mesh::Halfedge_index;
using EdgeHandle = Mesh::Edge_index;

[[noreturn]] void refuse(const std::string& source, const std::string& defect) {
  throw fabcore::InputError(source + ": " + defect);
}

double smallest_angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d corners[3] = {a, b, c};
  double smallest = fabcore::pi;
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d u = corners[(i + 1) % 3] - corners[i];
    const Eigen::Vector3d v = corners[(i + 2) % 3] - corners[i];
    const double angle = std::atan2(u.cross(v).norm(), u.dot(v));
    smallest = std::min(smallest, angle);
  }
  return smallest;
}

Eigen::Vector3d to_eigen(const Point& p) { return {p.x(), p.y(), p.z()}; }

// Exports the garbage-free mesh into the plain arrays of TriangleSurface.
TriangleSurface export_surface(const Mesh& mesh) {
  TriangleSurface surface;
  const std::size_t vertex_count = mesh.number_of_vertices();
  surface.positions.resize(vertex_count);
  for (VertexHandle v : mesh.vertices()) surface.positions[v.idx()] = to_eigen(mesh.point(v));

  surface.edge_vertices.resize(mesh.number_of_edges());
  surface.edge_faces.resize(mesh.number_of_edges());
  for (EdgeHandle e : mesh.edges()) {
    HalfedgeHandle h = mesh.halfedge(e);
    if (mesh.is_border(h)) h = mesh.opposite(h);
    surface.edge_vertices[e.idx()] = {static_cast<Index>(mesh.source(h).idx()),
                                      static_cast<Index>(mesh.target(h).idx())};
    const HalfedgeHandle o = mesh.opposite(h);
    surface.edge_faces[e.idx()] = {static_cast<Index>(mesh.face(h).idx()),
                                   mesh.is_border(o) ? invalid_index : static_cast<Index>(mesh.face(o).idx())};
  }

  surface.triangles.resize(mesh.number_of_faces());
  surface.face_edges.resize(mesh.number_of_faces());
  for (FaceHandle f : mesh.faces()) {
    HalfedgeHandle h = mesh.halfedge(f);
    for (int i = 0; i < 3; ++i) {
      surface.triangles[f.idx()][i] = static_cast<Index>(mesh.source(h).idx());
      surface.face_edges[f.idx()][i] = static_cast<Index>(mesh.edge(h).idx());
      h = mesh.next(h);
    }
  }

  surface.ring_offsets.assign(vertex_count + 1, 0);
  surface.vertex_on_boundary.assign(vertex_count, 0);
  for (VertexHandle v : mesh.vertices()) {
    // Start on the outgoing half-edge that has the boundary on its right, so that a
    // boundary fan is one open sweep.
    HalfedgeHandle start = mesh.opposite(mesh.halfedge(v));  // outgoing
    for (HalfedgeHandle h : CGAL::halfedges_around_source(v, mesh)) {
      if (mesh.is_border(mesh.opposite(h))) {
        start = h;
        surface.vertex_on_boundary[v.idx()] = 1;
        break;
      }
    }
    HalfedgeHandle h = start;
    do {
      surface.ring_vertices.push_back(static_cast<Index>(mesh.target(h).idx()));
      surface.ring_edges.push_back(static_cast<Index>(mesh.edge(h).idx()));
      if (mesh.is_border(h)) {
        surface.ring_faces.push_back(invalid_index);
        break;
      }
      surface.ring_faces.push_back(static_cast<Index>(mesh.face(h).idx()));
      h = mesh.opposite(mesh.prev(h));
    } while (h != start);
    surface.ring_offsets[v.idx() + 1] = static_cast<Index>(surface.ring_vertices.size());
  }
  return surface;
}

using Triangle = std::array<std::size_t, 3>;

void refuse_unusable_coordinates(const fabcore::MeshData& data, const std::string& source) {
  if (data.num_faces() == 0 || data.positions.empty())
    refuse(source, "the mesh is empty (no faces); give a triangle or polygon mesh");
  for (std::size_t v = 0; v < data.positions.size(); ++v) {
    if (!data.positions[v].allFinite()) {
      std::ostringstream out;
      out << "vertex " << v << " (counted from 0) has a non-finite coordinate (NaN or infinity); fix or remove it";
      refuse(source, out.str());
    }
  }
}

// The soup, triangulated by fans; faces with a repeated vertex are degenerate.
std::vector<Triangle> triangulate_polygons(const fabcore::MeshData& data, const std::string& source,
                                           PrepareReport& report) {
  std::vector<Triangle> triangles;
  std::size_t fanned = 0;
  std::size_t repeated_vertex_faces = 0;
  for (std::size_t f = 0; f < data.num_faces(); ++f) {
    const std::size_t begin = data.face_offsets[f];
    const std::size_t size = data.face_size(f);
    for (std::size_t k = 0; k < size; ++k) {
      if (data.face_vertices[begin + k] >= data.positions.size()) {
        std::ostringstream out;
        out << "face " << f << " uses vertex " << data.face_vertices[begin + k] << " but there are only "
            << data.positions.size() << " vertices";
        refuse(source, out.str());
      }
    }
    std::vector<std::size_t> polygon(data.face_vertices.begin() + begin, data.face_vertices.begin() + begin + size);
    std::vector<std::size_t> sorted = polygon;
    std::sort(sorted.begin(), sorted.end());
    if (size < 3 || std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()) {
      ++repeated_vertex_faces;
      continue;
    }
    if (size > 3) ++fanned;
    for (std::size_t k = 1; k + 1 < size; ++k) triangles.push_back({polygon[0], polygon[k], polygon[k + 1]});
  }
  if (fanned > 0) report.repairs.push_back("triangulated " + std::to_string(fanned) + " polygons");
  if (repeated_vertex_faces > 0)
    report.repairs.push_back("removed " + std::to_string(repeated_vertex_faces) + " faces with a repeated vertex");
  return triangles;
}

// Duplicate faces (same vertex set) are dropped, the first of each kept.
void remove_duplicate_faces(std::vector<Triangle>& triangles, PrepareReport& report) {
  std::map<Triangle, std::size_t> seen;
  std::vector<Triangle> unique;
  for (const auto& t : triangles) {
    Triangle key = t;
    std::sort(key.begin(), key.end());
    if (seen.emplace(key, unique.size()).second) unique.push_back(t);
  }
  if (unique.size() != triangles.size())
    report.repairs.push_back("removed " + std::to_string(triangles.size() - unique.size()) + " duplicate faces");
  triangles.swap(unique);
}

// An edge shared by more than two faces cannot be repaired without guessing which sheet is
// meant.
void refuse_non_manifold_edges(const std::vector<Triangle>& triangles, const std::string& source) {
  std::map<std::pair<std::size_t, std::size_t>, int> edge_use;
  for (const auto& t : triangles)
    for (int i = 0; i < 3; ++i) {
      const std::size_t a = t[i], b = t[(i + 1) % 3];
      ++edge_use[{std::min(a, b), std::max(a, b)}];
    }
  std::size_t non_manifold = 0;
  std::pair<std::size_t, std::size_t> first{0, 0};
  int first_count = 0;
  for (const auto& [edge, count] : edge_use)
    if (count > 2) {
      if (non_manifold == 0) {
        first = edge;
        first_count = count;
      }
      ++non_manifold;
    }
  if (non_manifold > 0) {
    std::ostringstream out;
    out << non_manifold << " non-manifold edge(s): the edge between vertices (counted from 0) " << first.first << " and "
        << first.second << " is shared by " << first_count
        << " faces; split the surface so every edge has at most two faces";
    refuse(source, out.str());
  }
}

// CGAL's soup repair and orientation, the conversion to a Surface_mesh, and the removal of
// what is left degenerate.
Mesh repaired_mesh(const std::vector<Eigen::Vector3d>& positions, const std::vector<Triangle>& triangles,
                   const std::string& source, PrepareReport& report) {
  std::vector<Point> points;
  points.reserve(positions.size());
  for (const auto& p : positions) points.emplace_back(p.x(), p.y(), p.z());
  std::vector<std::vector<std::size_t>> polygons;
  polygons.reserve(triangles.size());
  for (const auto& t : triangles) polygons.push_back({t[0], t[1], t[2]});

  const std::size_t points_before = points.size();
  const std::size_t polygons_before = polygons.size();
  PMP::repair_polygon_soup(points, polygons);
  if (polygons.size() != polygons_before)
    report.repairs.push_back("soup repair removed " + std::to_string(polygons_before - polygons.size()) + " faces");
  if (points.size() != points_before)
    report.repairs.push_back("soup repair merged or dropped " + std::to_string(points_before - points.size()) +
                             " duplicate or unused points");
  if (polygons.empty()) refuse(source, "the mesh has no faces left after removing degenerate ones");
  const std::size_t points_before_orient = points.size();
  if (!PMP::orient_polygon_soup(points, polygons)) {
    report.repairs.push_back("duplicated " + std::to_string(points.size() - points_before_orient) +
                             " non-manifold vertices (or vertices of non-orientable parts) while orienting");
  }
  if (!PMP::is_polygon_soup_a_polygon_mesh(polygons))
    refuse(source, "the faces do not form an orientable manifold surface even after repair");

  Mesh mesh;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, mesh);
  const std::size_t duplicated = PMP::duplicate_non_manifold_vertices(mesh);
  if (duplicated > 0)
    report.repairs.push_back("duplicated " + std::to_string(duplicated) + " non-manifold vertices");
  PMP::remove_isolated_vertices(mesh);

  const std::size_t faces_before_degenerate = mesh.number_of_faces();
  PMP::remove_degenerate_faces(mesh);
  mesh.collect_garbage();
  if (mesh.number_of_faces() != faces_before_degenerate)
    report.repairs.push_back("removed " + std::to_string(faces_before_degenerate - mesh.number_of_faces()) +
                             " degenerate (zero-area) faces");
  if (mesh.is_empty() || mesh.number_of_faces() == 0)
    refuse(source, "the mesh has no faces left after removing degenerate ones");
  return mesh;
}

// A surface that passes through itself cannot be cut and folded from a sheet: the first
// pair of intersecting faces found (of the first thousand) is named by their centroids (in
// the input's coordinates), which a mesh viewer can find.
void refuse_self_intersections(const Mesh& mesh, const std::string& source) {
  std::vector<std::pair<FaceHandle, FaceHandle>> pairs;
  PMP::self_intersections<CGAL::Sequential_tag>(mesh, std::back_inserter(pairs), CGAL::parameters::maximum_number(1000));
  // Faces that meet only where a non-manifold vertex was split in two (a bow tie) touch at
  // one point, which a sheet cut in two pieces can do.
  auto at_split_vertex = [&mesh](const std::pair<FaceHandle, FaceHandle>& pair) {
    for (VertexHandle u : CGAL::vertices_around_face(mesh.halfedge(pair.first), mesh))
      for (VertexHandle v : CGAL::vertices_around_face(mesh.halfedge(pair.second), mesh))
        if (u != v && mesh.point(u) == mesh.point(v)) return true;
    return false;
  };
  pairs.erase(std::remove_if(pairs.begin(), pairs.end(), at_split_vertex), pairs.end());
  if (pairs.empty()) return;
  auto centroid = [&mesh](FaceHandle f) {
    const HalfedgeHandle h = mesh.halfedge(f);
    return CGAL::centroid(mesh.point(mesh.source(h)), mesh.point(mesh.target(h)), mesh.point(mesh.target(mesh.next(h))));
  };
  const Point a = centroid(pairs.front().first), b = centroid(pairs.front().second);
  std::ostringstream text;
  text << "the surface intersects itself (the faces around (" << a.x() << ", " << a.y() << ", " << a.z() << ") and ("
       << b.x() << ", " << b.y() << ", " << b.z() << ") cross); repair it first (e.g. MeshLab's "
       << "\"Select Self Intersecting Faces\", or PMP::autorefine), since a sheet cannot pass through itself";
  refuse(source, text.str());
}

std::size_t count_components(Mesh& mesh) {
  auto component = mesh.add_property_map<FaceHandle, std::size_t>("f:devfab_component", 0).first;
  const std::size_t count = PMP::connected_components(mesh, component);
  mesh.remove_property_map(component);
  return count;
}

// Sharp edges that form lines of at least `minimum` edges (joined at their vertices) are
// features; shorter runs, which a noisy scan has everywhere, are not kept.
void keep_feature_lines(const Mesh& mesh, Mesh::Property_map<EdgeHandle, bool>& sharp, std::size_t minimum) {
  std::vector<EdgeHandle> edges;
  for (EdgeHandle e : mesh.edges())
    if (sharp[e]) edges.push_back(e);
  // Union-find over the vertices of sharp edges.
  std::map<std::size_t, std::size_t> parent;
  std::function<std::size_t(std::size_t)> root = [&](std::size_t v) {
    auto found = parent.find(v);
    if (found == parent.end()) return parent[v] = v;
    if (found->second == v) return v;
    return found->second = root(found->second);
  };
  for (EdgeHandle e : edges) {
    const std::size_t a = root(mesh.vertex(e, 0).idx()), b = root(mesh.vertex(e, 1).idx());
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
  std::map<std::size_t, std::size_t> size;
  for (EdgeHandle e : edges) ++size[root(mesh.vertex(e, 0).idx())];
  for (EdgeHandle e : edges)
    if (size[root(mesh.vertex(e, 0).idx())] < minimum) sharp[e] = false;
}

// Triangle quality decides whether to remesh:
// isotropically to the target edge length, boundaries and sharp edges kept; needles that may
// not be remeshed are refused. The distance between the remeshed surface and the mesh it
// came from is measured (both ways).
void remesh_if_poor(Mesh& mesh, const std::string& source, const PrepareOptions& options, PrepareReport& report) {
  std::size_t needles = 0;
  double edge_total = 0.0;
  for (FaceHandle f : mesh.faces()) {
    HalfedgeHandle h = mesh.halfedge(f);
    const double angle = smallest_angle(to_eigen(mesh.point(mesh.source(h))), to_eigen(mesh.point(mesh.target(h))),
                                        to_eigen(mesh.point(mesh.target(mesh.next(h)))));
    if (angle < options.poor_angle_degrees * fabcore::pi / 180.0) ++report.poor_triangles;
    if (angle < options.needle_angle_degrees * fabcore::pi / 180.0) ++needles;
  }
  for (EdgeHandle e : mesh.edges()) edge_total += std::sqrt(CGAL::squared_distance(mesh.point(mesh.vertex(e, 0)), mesh.point(mesh.vertex(e, 1))));
  const double mean_edge = mesh.number_of_edges() > 0 ? edge_total / static_cast<double>(mesh.number_of_edges()) : 0.0;
  const CGAL::Bbox_3 box = PMP::bbox(mesh);
  const double diagonal = std::sqrt(CGAL::square(box.xmax() - box.xmin()) + CGAL::square(box.ymax() - box.ymin()) +
                                    CGAL::square(box.zmax() - box.zmin()));
  double fraction = options.target_edge_fraction;
  if (options.error_bound > 0.0) fraction = std::min(fraction, options.error_bound);
  const double target = fraction * diagonal;
  const bool coarse = mesh.number_of_faces() < options.minimum_faces;
  if (coarse && options.allow_remesh)
    report.repairs.push_back("only " + std::to_string(mesh.number_of_faces()) + " faces: remeshed finer");
  report.mean_edge_fraction = diagonal > 0.0 ? mean_edge / diagonal : 0.0;
  const bool poor = coarse || needles > 0 ||
                    static_cast<double>(report.poor_triangles) > options.poor_fraction * mesh.number_of_faces();
  if (options.force_remesh || (poor && options.allow_remesh)) {
    report.target_edge_length = target;
    if (!(report.target_edge_length > 0.0)) refuse(source, "the mesh has a zero-size bounding box");
    const Mesh original = mesh;
    // Boundaries and sharp edges are protected: split to the target first, then never
    // moved or collapsed.
    auto sharp = mesh.add_property_map<EdgeHandle, bool>("e:devfab_sharp", false).first;
    PMP::detect_sharp_edges(mesh, options.sharp_angle_degrees, sharp);
    keep_feature_lines(mesh, sharp, options.minimum_feature_edges);
    std::size_t sharp_count = 0;
    for (EdgeHandle e : mesh.edges()) sharp_count += sharp[e] && !mesh.is_border(e) ? 1 : 0;
    // A coarse mesh (a polyhedron, a CAD export) has most of its edges sharp by design.
    if (!coarse &&
        static_cast<double>(sharp_count) > options.noisy_sharp_fraction * static_cast<double>(mesh.number_of_edges())) {
      report.repairs.push_back(std::to_string(sharp_count) + " sharp edges (" +
                               std::to_string(static_cast<int>(std::lround(100.0 * sharp_count / mesh.number_of_edges()))) +
                               " % of all) taken for noise, not features: not kept");
      for (EdgeHandle e : mesh.edges()) sharp[e] = false;
    }
    std::vector<EdgeHandle> kept;
    for (EdgeHandle e : mesh.edges())
      if (mesh.is_border(e) || sharp[e]) kept.push_back(e);
    for (EdgeHandle e : mesh.edges())
      if (sharp[e] && !mesh.is_border(e)) ++report.sharp_edges;
    PMP::split_long_edges(kept, report.target_edge_length, mesh, CGAL::parameters::edge_is_constrained_map(sharp));
    auto constrained = mesh.add_property_map<EdgeHandle, bool>("e:devfab_constrained", false).first;
    for (EdgeHandle e : mesh.edges()) constrained[e] = mesh.is_border(e) || sharp[e];
    mesh.remove_property_map(sharp);
    // Splits, collapses and flips first, without relaxation: CGAL 5.5's tangential
    // relaxation can crash on the needles and caps of a raw mesh (seen on CGAL's
    // b9_mesh.off); once they are gone, one iteration with relaxation evens the triangles.
    PMP::isotropic_remeshing(faces(mesh), report.target_edge_length, mesh,
                             CGAL::parameters::number_of_iterations(options.remesh_iterations)
                                 .number_of_relaxation_steps(0)
                                 .protect_constraints(true)
                                 .edge_is_constrained_map(constrained));
    mesh.collect_garbage();
    PMP::isotropic_remeshing(faces(mesh), report.target_edge_length, mesh,
                             CGAL::parameters::number_of_iterations(1)
                                 .protect_constraints(true)
                                 .edge_is_constrained_map(constrained));
    mesh.remove_property_map(constrained);
    mesh.collect_garbage();
    report.remeshed = true;
    // To a tenth of the edge: the remeshed surface lies on the input almost everywhere, where
    // the bounded-error search cannot prune, and a finer bound made this measure most of the
    // preparation's time on planar inputs (39 of 45 s for CGAL's cube).
    report.distance = PMP::bounded_error_symmetric_Hausdorff_distance<CGAL::Sequential_tag>(
        mesh, original, 0.1 * report.target_edge_length);
  } else if (needles > 0) {
    refuse(source, std::to_string(needles) + " needle triangle(s) with an angle under " +
                       std::to_string(options.needle_angle_degrees) +
                       " degrees and remeshing is disabled; allow remeshing or fix the mesh");
  }
}

}  // namespace

std::string PrepareReport::summary() const {
  std::ostringstream out;
  out << "input " << input_vertices << " vertices, " << input_faces << " faces; " << components
      << (components == 1 ? " component" : " components") << "; " << poor_triangles
      << " poor triangles";
  if (remeshed) {
    out << "; remeshed with target edge length " << target_edge_length;
    if (sharp_edges > 0) out << " keeping " << sharp_edges << " sharp edges";
    out << ", at most " << distance << " from the input";
  }
  for (const std::string& repair : repairs) out << "; " << repair;
  return out.str();
}

TriangleSurface prepare_surface(const fabcore::MeshData& data, const std::string& source,
                                const PrepareOptions& options, PrepareReport* report_out) {
  PrepareReport report;
  report.input_vertices = data.num_vertices();
  report.input_faces = data.num_faces();
  refuse_unusable_coordinates(data, source);
  std::vector<Triangle> triangles = triangulate_polygons(data, source, report);
  remove_duplicate_faces(triangles, report);
  refuse_non_manifold_edges(triangles, source);
  if (triangles.empty()) refuse(source, "the mesh has no non-degenerate faces");
  Mesh mesh = repaired_mesh(data.positions, triangles, source, report);
  report.components = count_components(mesh);
  if (report.components > 1 && !options.allow_components) {
    refuse(source, "the mesh has " + std::to_string(report.components) +
                       " connected components; give one component per file");
  }
  refuse_self_intersections(mesh, source);
  if (options.keep_repaired) {
    // The positions and triangles only: the distances need no edges or fans.
    mesh.collect_garbage();
    report.repaired.positions.resize(mesh.number_of_vertices());
    for (VertexHandle v : mesh.vertices()) report.repaired.positions[v.idx()] = to_eigen(mesh.point(v));
    for (FaceHandle f : mesh.faces()) {
      std::array<Index, 3> t{};
      HalfedgeHandle h = mesh.halfedge(f);
      for (int i = 0; i < 3; ++i, h = mesh.next(h)) t[i] = static_cast<Index>(mesh.source(h).idx());
      report.repaired.triangles.push_back(t);
    }
  }
  remesh_if_poor(mesh, source, options, report);
  mesh.collect_garbage();

  TriangleSurface surface = export_surface(mesh);
  if (report_out != nullptr) *report_out = report;
  return surface;
}

TriangleSurface clip_surface(const TriangleSurface& surface, int axis, double value, const std::string& source) {
  if (axis < 0 || axis > 2) throw fabcore::InputError(source + ": the mirror axis must be x, y or z");
  Mesh mesh;
  std::vector<VertexHandle> handles;
  handles.reserve(surface.num_vertices());
  // Vertices within rounding of the plane go onto it first, so that the clip passes through
  // them instead of making a second vertex a rounding error away.
  const double tolerance = 1e-9 * surface.bounding_box_diagonal();
  for (auto p : surface.positions) {
    if (std::abs(p[axis] - value) <= tolerance) p[axis] = value;
    handles.push_back(mesh.add_vertex(Point(p.x(), p.y(), p.z())));
  }
  for (const auto& t : surface.triangles) mesh.add_face(handles[t[0]], handles[t[1]], handles[t[2]]);
  std::size_t below = 0, above = 0;
  for (const auto& p : surface.positions) (p[axis] < value ? below : above) += 1;
  if (below == 0 || above == 0)
    refuse(source, std::string("the plane ") + "xyz"[axis] + " = " + std::to_string(value) +
                       " does not cut the surface; --symmetry needs a surface on both sides of its centre plane");
  Kernel::Vector_3 normal(axis == 0 ? 1 : 0, axis == 1 ? 1 : 0, axis == 2 ? 1 : 0);
  const Kernel::Plane_3 plane(Point(axis == 0 ? value : 0.0, axis == 1 ? value : 0.0, axis == 2 ? value : 0.0), normal);
  PMP::clip(mesh, plane, CGAL::parameters::clip_volume(false));
  PMP::remove_degenerate_edges(mesh);
  PMP::remove_degenerate_faces(mesh);
  PMP::remove_isolated_vertices(mesh);
  mesh.collect_garbage();
  if (mesh.number_of_faces() == 0) refuse(source, "nothing of the surface is left on one side of its centre plane");
  // The clip's vertices on the plane are rounded; put them on it.
  for (VertexHandle v : mesh.vertices()) {
    Point p = mesh.point(v);
    double c[3] = {p.x(), p.y(), p.z()};
    if (std::abs(c[axis] - value) <= tolerance) {
      c[axis] = value;
      mesh.point(v) = Point(c[0], c[1], c[2]);
    }
  }
  return export_surface(mesh);
}

}  // namespace devfab
