// The outputs of `devfab field`: the cross-field and singularities as CSV, traced paths
// as OBJ polylines and an SVG picture (orthographic view, shaded faces, field crosses,
// singularity dots, paths). Text is built here; the command writes it atomically.
#pragma once

#include "devfab/field.h"
#include "devfab/paths.h"
#include "devfab/prepare.h"

#include <Eigen/Core>
#include <string>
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

}  // namespace devfab
