// rock/polygon_mesh.hpp — tessellation of a convex planar polygon whose edges are already
// segmented (thesis 3.3.1–3.3.4), in 2D. The boundary points are kept exactly as given, so two
// faces that share a segmented edge always fit (the thesis's reason to segment edges first).
//
// Methods:
//  - delaunay: a constrained Delaunay triangulation refined by inserting circumcentres of
//    triangles that are too large or too sharp (Chew 1989, Ruppert 1995), never splitting the
//    boundary. Well-shaped, near-equilateral triangles of about the unit size: the default.
//  - earclip: thesis 3.3.2, ears cut in order along the boundary; long thin triangles (fig. 18).
//  - sharpest: thesis 3.3.3, the sharpest ear first, with a vertex inserted in a new edge of
//    2·S_unit or more; converges to a circle in the middle (fig. 19).
// Every method returns only triangles of positive area, counter-clockwise like the boundary.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include "rock/params.hpp"

namespace rock {

struct Point2 {
  double x = 0, y = 0;
};

struct PolygonMesh {
  std::vector<Point2> points;  // the boundary points first, in their order, then interior points
  std::vector<std::array<std::uint32_t, 3>> triangles;
};

// `boundary`: a convex polygon, counter-clockwise, with collinear points along its sides allowed.
// `unit`: the desired edge length S_unit. For delaunay, `encroached` (if given) receives the
// boundary segments k (from boundary[k] to boundary[k+1]) that a sharp triangle's circumcentre
// encroached on: splitting them — in every face that shares them — lets refinement go on
// (Ruppert's segment splitting, done by the caller because the boundary is shared).
PolygonMesh tessellate_polygon(const std::vector<Point2>& boundary, double unit, Tessellation method,
                               std::vector<std::size_t>* encroached = nullptr);

}  // namespace rock
