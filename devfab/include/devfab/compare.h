// The baseline of thesis figures 7.6 and 7.7, run beside devfab: CGAL's Variational Shape
// Approximation (Cohen-Steiner, Alliez and Desbrun 2004; CGAL's Surface_mesh_approximation)
// with as many proxies as devfab has patches. Its regions are flattened as they are (least-
// squares conformal, then as-rigid-as-possible, as devfab's patches are parametrised), which
// measures what cutting the surface along them costs in distortion; its approximating
// mesh (anchors and triangles) measures its error.
#pragma once

#include "devfab/fabrication.h"
#include "devfab/prepare.h"

#include <cstddef>
#include <vector>

namespace devfab {

struct VsaRegion {
  std::vector<Index> faces;    // of the surface
  bool disk = false;           // one boundary loop, Euler characteristic 1
  bool simple = false;         // a disk whose flattening's outline is simple
  double strain_max = 0.0;     // largest relative change of an edge's length when flattened
  double strain_mean = 0.0;    // length-weighted mean of it
};

struct VsaResult {
  TriangleSoup approximation;     // VSA's mesh over its anchors
  std::vector<VsaRegion> regions;
  double seconds = 0.0;           // of the approximation and the flattening
};

// Throws fabcore::NumericalError when CGAL's approximation fails.
VsaResult approximate_vsa(const TriangleSurface& surface, std::size_t proxies);

}  // namespace devfab
