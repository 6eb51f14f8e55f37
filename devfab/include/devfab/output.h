// The outputs of `devfab field`: the cross-field and singularities as CSV, traced paths
// as OBJ polylines and an SVG picture (orthographic view, shaded faces, field crosses,
// singularity dots, paths); and of `devfab layout`: the refined surface by patch, the
// morphed patches with their rulings, the rulings, the embedded paths and the report.
// Text is built here; the command writes it atomically.
#pragma once

#include "devfab/fabrication.h"
#include "devfab/field.h"
#include "devfab/layout.h"
#include "devfab/paths.h"
#include "devfab/prepare.h"

#include <Eigen/Core>
#include <string>
#include <utility>
#include <vector>

namespace devfab {

// face,cx,cy,cz,dx,dy,dz,anisotropy (centroid and one unit field direction per face).
std::string cross_field_csv(const TriangleSurface& surface, const Curvature& curvature, const CrossField& field);
// vertex,x,y,z,index (index in quarter turns).
std::string singularities_csv(const TriangleSurface& surface, const CrossField& field);
// One `l` element per polyline.
std::string polylines_obj(const std::vector<Polyline>& polylines);

struct PictureOptions {
  int width = 1000;  // pixels; the height follows the view
  std::size_t maximum_crosses = 1500;
  std::size_t maximum_faces = 40000;  // larger surfaces are drawn without face shading
  Eigen::Vector3d view_direction = Eigen::Vector3d(-1.0, -1.6, -1.2);  // from the eye into the scene
};
std::string field_svg(const TriangleSurface& surface, const CrossField& field, const std::vector<Polyline>& paths,
                      const PictureOptions& options = {});

// A surface as OBJ after a `# comment` line: its vertices, then its faces, all of them when
// `groups` is empty, else one `g <prefix><k>` per group of faces.
std::string surface_obj(const TriangleSurface& surface, const std::string& comment,
                        const std::vector<std::vector<Index>>& groups = {}, const std::string& prefix = "");
// The refined surface with one `g patch_<k>` group per patch.
std::string layout_obj(const LayoutEvaluation& layout);
// The morphed patches (one `g patch_<k>` each, every patch its own vertices) with their
// rulings as `l` edges.
std::string morphed_obj(const LayoutEvaluation& layout);
// The morphed rulings as polylines, one `g patch_<k>` per patch.
std::string rulings_obj(const LayoutEvaluation& layout);
// The embedded arcs (the smoothed paths between their nodes) as polylines.
std::string arcs_obj(const Embedding& embedding);

struct LayoutSummary {
  std::string mesh;
  double emax = 0.0;
  double prepare_distance = 0.0;  // fraction of the diagonal
  double diagonal = 0.0;
  std::size_t candidates = 0;
  std::size_t threads = 1;
  std::string symmetry;  // empty, "x", "y" or "z"
  std::size_t plane_arcs = 0;  // with symmetry: arcs of the mirror plane's trace
  std::size_t merged = 0;      // and how many of them were removed
  bool tjunctions = false;
  std::size_t max_arcs = 6;
  double seconds = 0.0;
  std::vector<std::pair<std::string, double>> stages;
};
std::string layout_json(const LayoutSummary& summary, const Layout& layout);

// The strips, one `o patch_<k>` each with its own vertices, `vt` the flattened coordinates in
// the units of the mesh (the UV map is the blueprint), faces `f v/vt`.
std::string patches_obj(const StripSet& strips);
// The strips in 3D, coloured by strip.
std::string strips_preview_svg(const StripSet& strips, const PictureOptions& options = {});

struct FabricationSummary {
  LayoutSummary layout;
  StripChecks checks;
  SurfaceDistance distance;  // fractions of the diagonal
  double layout_emax = 0.0;  // the share of emax the layout's morph was held within
  std::size_t refinements = 0;
  std::size_t resumed = 0;   // layouts resumed with the patches that missed emax held tighter
  double tight_emax = 0.0;   // the tighter bound of the last of them (0: none)
  std::size_t pages = 0;
  double scale = 0.0;  // millimetres per mesh unit on the blueprint
};
// DIR/report.json of devfab run.
std::string fabrication_json(const FabricationSummary& summary, const Layout& layout, const StripSet& strips);

struct SweepRow {
  double emax = 0.0;
  std::size_t patches = 0;
  double hausdorff_max = 0.0, hausdorff_mean = 0.0;  // fractions of the diagonal
  double seam_length = 0.0;
  double seconds = 0.0;
  std::string status;  // "ok", or "refused: " and why
};
// emax,patches,hausdorff_max,hausdorff_mean,seam_length,seconds,status (refused rows leave
// the measures empty).
std::string sweep_csv(const std::vector<SweepRow>& rows);
// Two panels against the seconds: the Hausdorff distance (and emax) and the patch count.
std::string sweep_svg(const std::vector<SweepRow>& rows);

}  // namespace devfab
