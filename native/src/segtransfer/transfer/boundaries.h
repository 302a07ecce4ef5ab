#pragma once
//! \file boundaries.h
//! Source boundaries from per-triangle labels (thesis 5.1-5.2): every border between two
//! labelled regions as a closed loop of mesh edges, with its PCA fitting plane.

#include "segtransfer/analysis/mesh_topology.h"
#include "segtransfer/core/mesh.h"
#include "segtransfer/core/report.h"

#include <nlohmann/json.hpp>

#include <vector>

namespace segtransfer {

struct BoundaryOptions {
    int min_loop_edges = 3;            //!< loops with fewer edges are dropped (warning boundary_short_loop)
    bool include_unlabelled = false;   //!< also give borders against unlabelled (-1) regions
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(BoundaryOptions, min_loop_edges, include_unlabelled)

//! PCA fitting plane of a set of points [AFS06]: centroid and unit normal (smallest axis).
struct FittingPlane {
    Vec3 centroid = Vec3::Zero();
    Vec3 normal = Vec3::UnitZ();
    double radius = 0.0;  //!< largest in-plane distance of a point from the centroid, mesh units
    double extent = 0.0;  //!< largest distance of a point from the plane, mesh units
};

//! One border between two regions, as one closed loop of mesh edges.
//!
//! Where the border of the pair is a closed curve of its own, `loop` is that curve and every
//! edge is the pair's (`own_edge` all true). Where three or more regions meet, the pair's border
//! is an open path between two junction vertices; it is closed by the rest of the border of the
//! region (a or b) whose whole border is the shorter, so the loop still goes around a part (a
//! leg at the hip, an arm at the shoulder). `own_edge[i]` says whether edge loop[i] ->
//! loop[i + 1] (cyclically) lies between a and b.
struct Boundary {
    int region_a = -1;            //!< the smaller region id
    int region_b = -1;            //!< the larger region id
    int label_a = -1;             //!< label of region_a
    int label_b = -1;             //!< label of region_b
    std::vector<int> loop;        //!< vertex loop, closed implicitly (last -> first), no repeats of the start
    std::vector<char> own_edge;   //!< per loop edge: 1 when it separates a and b
    int closed_by = -1;           //!< -1: the pair's border is closed by itself; else the region whose border closes it
    std::vector<int> junctions;   //!< vertices of the loop where three or more regions meet
    FittingPlane plane;           //!< fitted to the loop (edge-length weighted); normal points from a to b
    double length = 0.0;          //!< total length of the loop, mesh units
    double own_length = 0.0;      //!< length of the edges between a and b, mesh units
};

//! Regions (connected triangles of one label) and the boundaries between them.
struct BoundarySet {
    std::vector<int> triangle_region;  //!< per triangle: region id
    std::vector<int> region_label;     //!< per region: its label (-1 for unlabelled regions)
    std::vector<double> region_area;   //!< per region: area, mesh units squared
    std::vector<Boundary> boundaries;

    int region_count() const { return static_cast<int>(region_label.size()); }
};

//! Regions: triangles of one label joined across manifold edges (a label covering two legs gives
//! two regions). Boundaries: one per connected border piece of each pair of regions, as above.
//! Labels are per triangle (`triangle_labels.size() == mesh.triangle_count()`, else
//! InputError). Report: seconds "transfer.boundaries"; counters boundaries.regions,
//! boundaries.count, boundaries.junction_closed; warnings boundary_short_loop (skipped),
//! boundary_unoriented (mesh orientation inconsistent at a border: that loop is skipped).
BoundarySet extract_boundaries(const Mesh& mesh, const MeshTopology& topology,
                               const std::vector<int>& triangle_labels,
                               const BoundaryOptions& options, Report& report);

//! Edge-length weighted PCA plane of a closed vertex loop (each edge counts by its length at its
//! midpoint, so the plane does not depend on the sampling). `radius` and `extent` over the
//! loop's vertices.
FittingPlane fit_loop_plane(const Mesh& mesh, const std::vector<int>& loop);
//! PCA plane of points with weights (all 1 when `weights` is empty).
FittingPlane fit_plane(const std::vector<Vec3>& points, const std::vector<double>& weights = {});

//! Length of a closed vertex loop.
double loop_length(const Mesh& mesh, const std::vector<int>& loop);

}  // namespace segtransfer
