#pragma once
//! \file labels_out.h
//! Final target labels (thesis 5.1, end of chapter 5): snap each transferred boundary to mesh
//! edges, cut the target surface along them, label each piece, and carry the labels back to the
//! original polygons.

#include "segtransfer/analysis/mesh_topology.h"
#include "segtransfer/core/mesh.h"
#include "segtransfer/core/report.h"

#include <nlohmann/json.hpp>

#include <functional>
#include <vector>

namespace segtransfer {

struct LabelsOutOptions {
    double merge_area_ratio = 0.0005;  //!< a cut piece smaller than this fraction of the surface area is merged into the neighbour it shares the longest cut with (slivers between nearly coincident boundaries)
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(LabelsOutOptions, merge_area_ratio)

//! Closed loop of mesh edges through `seeds` (vertex ids, in order, the loop closes from the last
//! back to the first): consecutive seeds are joined by shortest edge paths, repeated vertices and
//! back-and-forth spikes are removed. Seeds are typically the nearest vertices of a snake's
//! snaxels. Empty when fewer than three distinct vertices remain or seeds lie in different
//! components (warning labels_out_snap_failed, `where` = "loop <loop_id>").
std::vector<int> snap_loop(const Mesh& mesh, const MeshTopology& topology,
                           const std::vector<int>& seeds, int loop_id, Report& report);

//! The target surface cut along closed edge loops: pieces of triangles joined across edges that
//! are on no loop.
struct SurfaceCut {
    std::vector<int> triangle_region;  //!< per triangle: piece id, 0 .. region_count() - 1
    std::vector<double> region_area;   //!< per piece: area, mesh units squared
    std::vector<Vec3> region_centroid; //!< per piece: area-weighted centroid of its triangles
    std::vector<int> region_triangle_count;

    int region_count() const { return static_cast<int>(region_area.size()); }
};

//! Cuts along `loops` (each a closed vertex loop whose consecutive vertices share an edge; a pair
//! that is no edge is ignored with warning labels_out_not_an_edge). Pieces below
//! `merge_area_ratio` are merged (counter labels_out.merged). A loop whose two sides end up in the
//! same piece (it does not separate anything) gives warning labels_out_loop_not_separating.
//! Report: seconds "transfer.labels_out"; counter labels_out.regions.
SurfaceCut cut_surface(const Mesh& mesh, const MeshTopology& topology,
                       const std::vector<std::vector<int>>& loops,
                       const LabelsOutOptions& options, Report& report);

//! Chooses the label of a piece (kUnassigned = -1 allowed).
using RegionLabelChooser = std::function<int(int region, const SurfaceCut& cut)>;

//! Per-triangle labels: each piece gets `choose(piece)`.
std::vector<int> label_cut_regions(const SurfaceCut& cut, const RegionLabelChooser& choose);
//! Per-triangle labels from one label per piece (`region_labels.size() == cut.region_count()`).
std::vector<int> label_cut_regions(const SurfaceCut& cut, const std::vector<int>& region_labels);

//! Labels of a target per triangle and per original polygon (area majority, mesh/intake.h).
struct TargetLabels {
    std::vector<int> triangle_labels;
    std::vector<int> polygon_labels;
};

//! Snaps each seed loop, cuts, labels the pieces by `choose` and returns both label arrays.
TargetLabels label_target(const Mesh& mesh, const MeshTopology& topology,
                          const std::vector<std::vector<int>>& seed_loops,
                          const RegionLabelChooser& choose, const LabelsOutOptions& options,
                          Report& report);

}  // namespace segtransfer
