// Diamonds of the field graph: the two faces on either side of the edge opposite a vertex.
// Their far corner is a step of the graph between the edge directions (field_graph.cpp),
// and the edge a diamond step crosses puts a point of the path on it (path_geometry.cpp).
#pragma once

#include "devfab/prepare.h"

namespace devfab::internal {

// The vertex of the face across edge (w, x) from face f, or invalid_index on the boundary.
Index diamond_corner(const TriangleSurface& surface, Index f, Index w, Index x);

// The edge of the diamond that a step between non-adjacent v and y crosses: the edge (w, x)
// opposite v in a face around v whose neighbour across it has y as third corner (the way
// the diamond arcs are made). Common neighbours of v and y alone can name a pair that is no
// edge, where a vertex has few neighbours. w and x come in the order of v's fan. Returns
// false when v and y are adjacent or no diamond joins them.
bool diamond_edge(const TriangleSurface& surface, Index v, Index y, Index& w, Index& x);

}  // namespace devfab::internal
