// The blueprint (thesis 5.2 and 7.3, figures 5.10 to 5.20): the flattened strips laid out
// without overlap on pages of a chosen size, to print or send to a cutting plotter.
//
// Each piece is turned to its smallest enclosing rectangle (CGAL::min_rectangle_2 on its
// convex hull) and the rectangles are packed on pages. One SVG holds every page side by side,
// each framed, in millimetres; Inkscape layers `cut` (outlines, and glue tabs when asked),
// `score` (ruling lines, dashed, to fold or to score) and `labels` (patch numbers, and beside
// every seam the label its twin on the neighbouring piece carries: what to glue to what).
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace devfab {

struct BlueprintSeam {
  // The seam runs along the outline from outline[first] to outline[last] (forwards, wrapping
  // around the end of the outline).
  std::size_t first = 0;
  std::size_t last = 0;
  std::string label;  // the same on both pieces that meet along this seam
  bool tab = false;   // this piece carries the glue tab of the seam (one of its two pieces)
};

// One flattened piece to cut out.
struct BlueprintPiece {
  std::size_t id = 0;  // the patch number printed on the piece
  // The outline, counter-clockwise and simple, in the units of the mesh.
  std::vector<Eigen::Vector2d> outline;
  // Ruling lines inside the outline (score lines), each a segment.
  std::vector<std::array<Eigen::Vector2d, 2>> scores;
  // Seams with another piece; outline edges in none of them are the surface's own boundary.
  std::vector<BlueprintSeam> seams;
};

struct PageSize {
  double width_mm = 210.0;
  double height_mm = 297.0;
};

// "A4", "A3", "letter" (either case) or "<W>x<H>mm", e.g. "600x400mm". Throws
// fabcore::InputError naming `option` and the accepted forms when the text is none of them.
PageSize parse_page_size(const std::string& text, const std::string& option = "--page");

struct BlueprintOptions {
  PageSize page;
  double margin_mm = 10.0;   // kept free at every page edge
  double spacing_mm = 4.0;   // between neighbouring pieces (tabs included)
  // Millimetres per unit of the mesh. 0: from size_mm and object_extent when both are given,
  // else the largest scale at which the largest piece fits on a page (printed in the SVG).
  double scale = 0.0;
  double size_mm = 0.0;        // the real object's largest extent
  double object_extent = 0.0;  // the object's largest extent in mesh units
  bool tabs = false;           // glue tabs on the seams whose `tab` is set
  double tab_mm = 6.0;         // depth of a glue tab
  double label_mm = 3.0;       // text height
};

struct Blueprint {
  std::string svg;                 // every page, side by side
  std::vector<std::string> pieces; // one SVG per piece, in the order given, at the same scale
  std::size_t pages = 0;
  double scale = 0.0;              // millimetres per mesh unit used
};

// Throws fabcore::InputError when a piece (tabs included) does not fit on one page at the
// scale asked for, naming the piece, its size in millimetres and the page, and the options
// that fix it (--page, --size, --scale).
Blueprint make_blueprint(const std::vector<BlueprintPiece>& pieces, const BlueprintOptions& options);

}  // namespace devfab
