// Sites: the canonical form of a point on the surface that the refinement works with. A
// point is a vertex, a point of an edge (by its parameter) or a point inside a face, after
// snapping, so that two curves through the same vertex or edge point meet exactly there.
#pragma once

#include "devfab/embedding.h"

#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace devfab::internal {

enum class SiteKind : std::uint8_t { vertex, edge, face };

struct Site {
  SiteKind kind = SiteKind::vertex;
  Index element = invalid_index;  // the vertex, edge or face
  double t = 0.0;                 // on an edge: from edge_vertices[e][0] (0) to [1] (1)
  Eigen::Vector3d weights = Eigen::Vector3d::Zero();  // inside a face
};

bool same_site(const Site& a, const Site& b);
Site snap_point(const TriangleSurface& surface, const SurfacePoint& point, double snap);
Eigen::Vector3d site_position(const TriangleSurface& surface, const Site& site);
// Faces the site lies in (a vertex: its fan; an edge point: one or two; a face point: one).
void site_faces(const TriangleSurface& surface, const Site& site, std::vector<Index>& faces);
// The weights of the site in `face`, one of its faces.
Eigen::Vector3d site_weights(const TriangleSurface& surface, const Site& site, Index face);
// An edge that holds both sites (ends included), or invalid_index.
Index common_edge(const TriangleSurface& surface, const Site& a, const Site& b);
// A face that holds both sites, or invalid_index.
Index common_face(const TriangleSurface& surface, const Site& a, const Site& b);

// The sites of a curve, consecutive ones sharing a face (a closed curve's last shares one
// with its first, which is not repeated). Throws NumericalError naming `curve_index` when
// two points cannot be joined.
std::vector<Site> route_curve(const TriangleSurface& surface, const SurfaceCurve& curve, double snap,
                              Index curve_index);

}  // namespace devfab::internal
