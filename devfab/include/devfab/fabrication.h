// Fabrication (thesis 3.2.2 "final discretization", 4.2.5, figure 4.15): every patch of a
// viable layout remeshed as one strip of flat triangles, unfolded exactly into the plane,
// and the strips' distance from the input measured.
//
// Strips. The points of a strip are the corners of its patch and the ends of its rulings,
// all on the patch's boundary, together with the points the neighbouring patches put on the
// arcs they share with it: every point on an arc belongs to the patches on both sides, at
// the average of where their morphed boundaries place it (each boundary vertex averaged with
// its twin), so neighbouring strips share their seams exactly and the strips are watertight
// with no T-junction. The rulings join opposite points; the regions between them are
// triangulated by the cheapest triangulation of each polygon (dynamic programming over its
// diagonals: each priced by the square of how far it strays from the morphed patch, which on
// a ruled patch prefers the diagonals along the rulings; no needle). Every vertex lies on the
// strip's boundary, so a strip has no interior vertex, no angle defect, and is developable by
// construction.
//
// Flattening. Each strip is unfolded triangle by triangle across its tree of triangles,
// keeping the orientation, so that every 2D edge has its 3D length. A strip whose outline
// then overlaps itself is split along the ruling nearest its middle (the 3D geometry, and so
// the error, stay as they are), again until every piece is simple.
#pragma once

#include "devfab/layout.h"
#include "devfab/prepare.h"

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <vector>

namespace devfab {

struct Strip {
  std::size_t patch = 0;  // the layout's patch it comes from
  std::vector<Index> points;                    // strip vertex -> shared point
  std::vector<std::array<Index, 3>> triangles;  // over strip vertices, counter-clockwise from outside
  std::vector<Eigen::Vector2d> flat;            // each strip vertex unfolded
  std::vector<std::array<Index, 2>> rulings;    // ruling edges (strip vertices): score lines
  // The boundary: strip vertices in order, the strip on the left (counter-clockwise in the
  // plane), and per edge k (outline[k] to outline[k + 1], wrapping) the arc of the layout it
  // lies on, invalid_index on the surface's own boundary.
  std::vector<Index> outline;
  std::vector<Index> outline_arc;
};

struct StripSet {
  std::vector<Eigen::Vector3d> points;  // shared by the strips
  std::vector<Strip> strips;
  std::size_t splits = 0;  // strips split along a ruling because their flattening overlapped
};

struct StripOptions {
  // Points of one refined edge closer than this fraction of it merge into one (and into an end
  // of the edge), so that no strip has a needle edge.
  double merge = 0.02;
  // Per patch of the layout, the rounds of refinement (none where missing or 0): round k puts
  // 2^k - 1 points between every two consecutive points of the patch's boundary, which the
  // triangulation joins across the patch as rulings between its rulings.
  std::vector<std::size_t> refine;
};

// Throws fabcore::NumericalError when a patch of `layout` has no model (a layout that is not
// viable) or its strip cannot be built.
StripSet build_strips(const LayoutEvaluation& layout, const StripOptions& options = {});

struct StripChecks {
  double isometric_error = 0.0;  // largest relative difference of a 2D edge from its 3D length
  bool developable = false;      // every strip vertex on its strip's boundary, every strip a disk
  bool bijective = false;        // every flattened triangle positively oriented, every outline simple
  bool watertight = false;       // every seam edge used as often each way, on the same arcs (matching labels)
  double seam_length = 0.0;      // total length of the seams (each counted once)
};

StripChecks check_strips(const StripSet& strips);

// The triangles of all strips, each strip with its own copy of its points (so that each is
// a disk, whatever its neighbours); and those of one strip.
TriangleSoup strips_soup(const StripSet& strips);
TriangleSoup strip_soup(const StripSet& strips, const Strip& strip);

struct SurfaceDistance {
  double hausdorff = 0.0;  // symmetric, within `error` (CGAL PMP::bounded_error_symmetric_Hausdorff_distance)
  double mean = 0.0;       // area-weighted mean of the two one-sided distances, from samples
};

// Distances between two triangle sets, each a manifold (or a union of disjoint manifolds).
SurfaceDistance surface_distance(const TriangleSoup& a, const TriangleSoup& b, double error);

struct PartDistances {
  SurfaceDistance total;      // between the union of the parts and `to`
  std::vector<double> away;   // per part, the one-sided Hausdorff distance from it to `to`
};

// The distances between the union of `parts` (disjoint triangle sets, e.g. the strips) and
// `to` (the input), each Hausdorff distance within `error`, computed in parallel in pieces
// whose number does not depend on the threads (so neither does the result): `to` in eight
// runs of its triangles against all parts, each part against the triangles of `to` that
// come within `bound` + `error` of its bounding box. A part farther than that from `to` is
// measured against the whole of it, so every distance is the exact one (within `error`).
PartDistances part_distances(const std::vector<TriangleSoup>& parts, const TriangleSoup& to, double bound,
                             double error);

}  // namespace devfab
