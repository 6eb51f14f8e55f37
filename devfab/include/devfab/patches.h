// Patches of a layout and their evaluation (thesis 4.2.2 and 4.2.3): the embedded paths
// cut the surface into patches; a patch is viable when it is a disk with at most
// `max_arcs` sides, its parametrisation does not overlap itself, and the morph of the whole
// layout into ruled patches moves no vertex by more than emax.
//
// Patches: faces flood-filled between path edges; each patch is cut open along the paths
// (a vertex where paths meet, or where a path returns to the patch, has one copy per fan of
// the patch's faces around it), so that its topology, its boundary loops, and its corners are
// those of the piece a maker cuts out. A corner is a boundary vertex that is a network node
// or on the surface's boundary where the patch's angle differs from a straight one by more
// than `corner_angle_degrees`; the sides ("arcs") are the boundary between corners.
//
// Rulings (4.2.3): a parametrisation per patch (least-squares conformal maps, Lévy et al.
// 2002, as CGAL's LSCM_parameterizer_3 computes them, then as-rigid-as-possible by local and
// global steps, Liu et al. 2008, on fabcore's SparseCholesky); a patch whose 2D boundary
// is not simple (CGAL::is_simple_2) overlaps itself when flattened and is not viable.
// Candidate families of straight 2D lines follow the corners (thesis figures 4.4 and 4.5):
// sweeps between each pair of non-adjacent sides, fans from a side to the opposite corner
// for odd corner counts, the direction between the corners and its normal for two corners,
// regular directions for fewer. The family kept is the one whose lines stay straightest
// when mapped to 3D: the smallest largest distance of a line's image from its chord (see
// rulings.cpp for why not the thesis's mean cross product). The kept lines are embedded by
// splitting the edges they cross.
//
// Morph (4.2.3.4 with the errata of DESIGN.md section 7): the patches, each with its own
// copy of its boundary, are morphed together by one sparse least-squares solve of
//   E = E_approx + E_laplace + 1e5 E_straight + 100 E_seams + E_smooth + 2 E_flat,
// and every vertex's displacement is measured (see morph.cpp for each term).
#pragma once

#include "devfab/embedding.h"
#include "devfab/prepare.h"

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace devfab {

struct PatchOptions {
  std::size_t max_arcs = 6;
  double corner_angle_degrees = 30.0;
};

struct Patch {
  // Refined faces of the patch, in a canonical order that depends only on their geometry
  // (so that a patch that did not change between two layouts is recognised).
  std::vector<Index> faces;
  // The patch cut open: local vertices (refined vertex of each), triangles over them in
  // the order of `faces`.
  std::vector<Index> vertex_origin;
  std::vector<std::array<Index, 3>> triangles;
  // Boundary loops of local vertices, the patch on the left; the first is the longest.
  std::vector<std::vector<Index>> boundary_loops;
  // Positions of the corners in boundary_loops[0], in order along it.
  std::vector<std::size_t> corners;
  std::size_t arcs = 0;  // sides between corners (one for a loop without corners)
  long euler_characteristic = 0;
  bool disk = false;  // one boundary loop, Euler characteristic 1
  // Hash of the patch's geometry (the positions of its faces' corners, in order).
  std::uint64_t key = 0;
};

struct PatchLayout {
  std::vector<Index> face_patch;  // patch of each refined face
  std::vector<Patch> patches;     // in the order of their first face
};

// The patches of an embedded network. `surface` is the refined surface of `embedding`.
PatchLayout build_patches(const Embedding& embedding, const PatchOptions& options = {});

struct RulingOptions {
  // Distance between neighbouring ruling lines (in the units of the surface); 0 lets the
  // evaluation choose 3 mean edge lengths of the input surface.
  double spacing = 0.0;
  int regular_directions = 8;  // over 180 degrees, for patches with fewer than two corners
  int arap_iterations = 12;
  // Samples per spacing along a line for the straightness measure.
  int straightness_samples = 4;
};

// A patch refined by its rulings, with what the morph needs; it depends on the patch's
// geometry only, so layouts share it while the patch does not change.
struct PatchModel {
  bool simple = false;            // the parametrisation's boundary is simple
  std::string family;             // name of the ruling family kept
  double sagitta = 0.0;           // the largest distance of one of its lines in 3D from its chord
  std::vector<Eigen::Vector3d> positions;  // on the surface
  std::vector<Eigen::Vector2d> uv;
  std::vector<std::array<Index, 3>> triangles;
  // Where each vertex comes from: a local vertex of the patch (base_vertex), or a point of
  // the patch's local edge (edge_ends) at parameter edge_t from edge_ends[0], or (for a
  // point inside a face, which a ruling split of an inner edge makes) both invalid.
  std::vector<Index> base_vertex;
  std::vector<std::array<Index, 2>> edge_ends;
  std::vector<double> edge_t;
  // A vertex a ruling split made lies at split_t from split_ends[0] to split_ends[1], two
  // earlier model vertices (invalid for the patch's own vertices).
  std::vector<std::array<Index, 2>> split_ends;
  std::vector<double> split_t;
  std::vector<Index> triangle_base;    // the patch triangle each model triangle lies in
  // Rulings: chains of vertices along one line, with the line's index in its family.
  std::vector<std::vector<Index>> rulings;
  std::vector<Index> ruling_line;
  std::vector<Eigen::Vector2d> line_point;      // per line of the family, a point of it in uv
  std::vector<Eigen::Vector2d> line_direction;  // per line of the family, unit, in uv
  // Boundary of the model (patch on the left), split into sides from corner to corner.
  std::vector<Index> boundary;
  std::vector<std::vector<Index>> sides;
};

// The parametrisation and the rulings of a disk patch whose local vertices lie at
// `local_positions`; the model of a patch that is not a disk, or whose flattening is not
// simple, has no rulings.
PatchModel model_patch(const Patch& patch, const std::vector<Eigen::Vector3d>& local_positions,
                       const RulingOptions& options);

// A ruling line in a patch's flattening.
struct RulingLine {
  Eigen::Vector2d point, direction;  // direction unit
};

// How rule_patch chooses the rulings: with `given`, `lines` (none: no rulings), named
// `family`; otherwise the straightest candidate family, and with `symmetric` only among the
// families that the reflection (u, v) -> (u, -v) maps onto themselves (each then made
// exactly symmetric) and lines across and along the u axis, for a patch that is its own
// mirror image flattened symmetrically.
struct RulingChoice {
  bool given = false;
  std::vector<RulingLine> lines;
  std::string family;
  bool symmetric = false;
};

// The model of a disk patch from a given flattening `uv` (one point per local vertex),
// as model_patch makes it from its own.
PatchModel rule_patch(const Patch& patch, const std::vector<Eigen::Vector3d>& local_positions,
                      const std::vector<Eigen::Vector2d>& uv, const RulingOptions& options,
                      const RulingChoice& choice = {});

// The model's vertices moved: the patch's local vertices to `local_positions`, each vertex
// of a ruling split to the same parameter between its two (parametrisation and rulings
// unchanged). Throws fabcore::InputError when the counts differ.
void place_model(PatchModel& model, const std::vector<Eigen::Vector3d>& local_positions);

struct MorphWeights {
  // Thesis eq. 4.14.
  double approx = 1.0;
  double laplace = 1.0;
  double straight = 1e5;
  double seams = 100.0;
  double smooth = 1.0;
  double flat = 2.0;
};

struct MorphResult {
  std::vector<std::vector<Eigen::Vector3d>> positions;  // per patch model, per vertex
  std::vector<double> patch_displacement;               // largest vertex displacement per patch
  double max_displacement = 0.0;
  std::size_t unknowns = 0;
};

// Morphs the modelled patches (models[p] null for a patch left out: it stays where it is
// and its neighbours' seams hold to it) into ruled surfaces. `isotropy` gives, per face of
// the input surface of the embedding, 1 - anisotropy (the weight of E_flat).
MorphResult morph_layout(const Embedding& embedding, const PatchLayout& layout,
                         const std::vector<const PatchModel*>& models, const std::vector<double>& isotropy,
                         const MorphWeights& weights = {});

}  // namespace devfab
