#pragma once
//! \file intake.h
//! From polygons to the validated triangle mesh every stage uses; labels between polygons and
//! triangles.

#include "segtransfer/core/labels.h"
#include "segtransfer/core/mesh.h"
#include "segtransfer/core/report.h"

#include <nlohmann/json.hpp>

#include <vector>

namespace segtransfer {

struct IntakeOptions {
    double zero_area_tolerance = 1e-14;  //!< a face whose area / bbox diagonal^2 is below this is zero-area
    bool allow_non_manifold = false;  //!< accept non-manifold edges/vertices (warning) instead of refusing
    bool drop_zero_area = false;      //!< drop zero-area faces (warning) instead of refusing
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(IntakeOptions, zero_area_tolerance,
                                                allow_non_manifold, drop_zero_area)

//! Triangulates every polygon (n-gons of any size, non-convex ones correctly, by ear clipping
//! in the polygon's best-fit plane), keeps triangle -> polygon, validates and counts (stats).
//! Throws InputError naming the problem and the element: no faces; NaN/inf coordinates; index
//! out of range; repeated index in a polygon; polygon with < 3 corners; zero-area faces;
//! non-manifold edges and vertices (unless allowed by the options).
Mesh intake_polygons(const PolygonSoup& soup, const IntakeOptions& options, Report& report);

//! The warnings of an intake report followed by everything of `report` (its warnings,
//! seconds, counters, data): how a mesh's intake warnings (open_mesh, several_components, ...)
//! reach the report of its transfer in the CLI and the Python module.
Report with_intake_warnings(const Report& intake, const Report& report);

//! Checks a per-polygon label array against the mesh (length, values < names.size() when
//! named, values >= -1). Throws InputError naming the first bad entry.
void validate_labels(const Mesh& mesh, const Labels& labels);

//! Per-triangle labels from per-polygon ones.
std::vector<int> triangle_labels_from_polygons(const Mesh& mesh, const std::vector<int>& polygon_labels);

//! Per-polygon labels from per-triangle ones: where a polygon's triangles disagree the label
//! covering the largest area wins (ties: the smaller label value).
std::vector<int> polygon_labels_from_triangles(const Mesh& mesh, const std::vector<int>& triangle_labels);

//! Per vertex: 1 where at least one of its triangles has a label (>= 0). Labels beyond the
//! triangle count are ignored.
std::vector<char> labelled_vertices(const Mesh& mesh, const std::vector<int>& triangle_labels);

}  // namespace segtransfer
