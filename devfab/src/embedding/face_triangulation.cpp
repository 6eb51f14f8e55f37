// Constrained Delaunay triangulation of one face with its curve pieces (see
// face_triangulation_internal.h): CGAL's Constrained_triangulation_plus_2 over exact
// constructions, so that pieces crossing inside the face meet at one exactly computed point
// that both pieces list, and the boundary with its edge points bounds the domain.
#include "embedding/face_triangulation_internal.h"

#include "fabcore/error.h"

#include <CGAL/Constrained_Delaunay_triangulation_2.h>
#include <CGAL/Constrained_triangulation_plus_2.h>
#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <deque>

namespace devfab::internal {
namespace {

using Kernel = CGAL::Exact_predicates_exact_constructions_kernel;
// The local index of a vertex; -1 until set, which marks a vertex the triangulation made at
// a crossing (CGAL leaves a plain int info uninitialised).
struct VertexInfo {
  int index = -1;
};
using VertexBase = CGAL::Triangulation_vertex_base_with_info_2<VertexInfo, Kernel>;
using FaceInfoBase = CGAL::Triangulation_face_base_with_info_2<int, Kernel>;
using FaceBase = CGAL::Constrained_triangulation_face_base_2<Kernel, FaceInfoBase>;
using Structure = CGAL::Triangulation_data_structure_2<VertexBase, FaceBase>;
using Delaunay = CGAL::Constrained_Delaunay_triangulation_2<Kernel, Structure, CGAL::Exact_intersections_tag>;
using Triangulation = CGAL::Constrained_triangulation_plus_2<Delaunay>;
using VertexHandle = Triangulation::Vertex_handle;
using FaceHandle = Triangulation::Face_handle;

// Faces reachable from the infinite face without crossing a constraint are outside (info
// 0); the others are inside the face's boundary (info 1).
void mark_inside(Triangulation& triangulation) {
  for (FaceHandle f : triangulation.all_face_handles()) f->info() = 1;
  std::deque<FaceHandle> queue{triangulation.infinite_face()};
  triangulation.infinite_face()->info() = 0;
  while (!queue.empty()) {
    const FaceHandle f = queue.front();
    queue.pop_front();
    for (int i = 0; i < 3; ++i) {
      const FaceHandle g = f->neighbor(i);
      if (g->info() == 0 || triangulation.is_constrained({f, i})) continue;
      g->info() = 0;
      queue.push_back(g);
    }
  }
}

}  // namespace

FaceTriangulation triangulate_face(const FaceTriangulationInput& input) {
  Triangulation triangulation;
  const int count = static_cast<int>(input.points.size());
  std::vector<VertexHandle> handles(static_cast<std::size_t>(count));
  FaceTriangulation result;
  result.alias.resize(static_cast<std::size_t>(count));
  for (int k = 0; k < count; ++k) {
    handles[k] = triangulation.insert(Kernel::Point_2(input.points[k].x(), input.points[k].y()));
    if (handles[k]->info().index < 0) handles[k]->info().index = k;
    result.alias[k] = handles[k]->info().index;
  }
  const std::size_t boundary_size = input.boundary.size();
  for (std::size_t k = 0; k < boundary_size; ++k) {
    const VertexHandle a = handles[input.boundary[k]], b = handles[input.boundary[(k + 1) % boundary_size]];
    if (a != b) triangulation.insert_constraint(a, b);
  }
  std::vector<Triangulation::Constraint_id> constraints;
  std::vector<int> constrained(input.segments.size(), 0);
  for (std::size_t s = 0; s < input.segments.size(); ++s) {
    const VertexHandle a = handles[input.segments[s][0]], b = handles[input.segments[s][1]];
    if (a == b) {
      constraints.emplace_back();
      continue;
    }
    constraints.push_back(triangulation.insert_constraint(a, b));
    constrained[s] = 1;
  }
  // Number the crossings the triangulation made.
  for (VertexHandle v : triangulation.finite_vertex_handles()) {
    if (v->info().index >= 0) continue;
    const auto& p = v->point();
    v->info().index = count + static_cast<int>(result.crossings.size());
    result.crossings.emplace_back(CGAL::to_double(p.x()), CGAL::to_double(p.y()));
  }
  mark_inside(triangulation);
  for (FaceHandle f : triangulation.finite_face_handles()) {
    if (f->info() == 0) continue;
    result.triangles.push_back({f->vertex(0)->info().index, f->vertex(1)->info().index, f->vertex(2)->info().index});
  }
  result.segment_vertices.resize(input.segments.size());
  for (std::size_t s = 0; s < input.segments.size(); ++s) {
    auto& list = result.segment_vertices[s];
    if (!constrained[s]) {
      list = {result.alias[input.segments[s][0]]};
      continue;
    }
    for (auto v = triangulation.vertices_in_constraint_begin(constraints[s]);
         v != triangulation.vertices_in_constraint_end(constraints[s]); ++v)
      list.push_back((*v)->info().index);
    if (list.front() != result.alias[input.segments[s][0]]) std::reverse(list.begin(), list.end());
    if (list.front() != result.alias[input.segments[s][0]] || list.back() != result.alias[input.segments[s][1]])
      throw fabcore::NumericalError("embedding: a curve piece lost its ends in a face's triangulation");
  }
  return result;
}

}  // namespace devfab::internal
