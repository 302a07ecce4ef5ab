#pragma once
//! \file triangulate.h
//! Triangulation of one polygon: a triangle/quad fast path and ear clipping in the polygon's
//! best-fit (Newell) plane for everything else.

#include "segtransfer/core/mesh.h"

#include <array>
#include <vector>

namespace segtransfer {

//! Newell normal of the polygon with vertex indices corners[0..n): not normalised, its length
//! is twice the (projected) area, its direction follows the winding (right-hand rule).
Vec3 polygon_normal(const std::vector<Vec3>& positions, const int* corners, int n);

//! Appends n - 2 triangles (vertex indices) covering the polygon corners[0..n), each wound like
//! the polygon. Collinear corners are kept (no T-junctions) but never made the tip of a
//! zero-area ear while a proper ear exists. Returns false when the polygon is not simple in its
//! best-fit plane (self-intersecting, or too far from planar) and a fallback was used: the
//! triangles still use every corner and number n - 2, but some may overlap. Work is about
//! linear in n: ear tests look only at nearby non-convex corners (a 2-d tree), and the check
//! for crossing edges stops after a budget linear in n; when it did (only star-like polygons of
//! thousands of corners), `*crossing_unchecked` is set and a polygon that is not simple may
//! return true.
bool triangulate_polygon(const std::vector<Vec3>& positions, const int* corners, int n,
                         std::vector<std::array<int, 3>>& out,
                         bool* crossing_unchecked = nullptr);

}  // namespace segtransfer
