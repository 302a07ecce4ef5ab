#pragma once
//! \file contraction.h
//! Steps of the skeleton extraction, exposed for tests: shrinking the mesh by its MSP and
//! contracting the shrunk mesh to a curve graph.

#include "segtransfer/analysis/surface_functions.h"
#include "segtransfer/core/mesh.h"
#include "segtransfer/core/progress.h"
#include "segtransfer/core/report.h"
#include "segtransfer/skeleton/skeleton.h"

#include <vector>

namespace segtransfer {

//! Vertex positions moved inwards along the normal by their local radius (the MSP radius, capped
//! by the inscribed disc of the minimum slice), then smoothed by `smoothing_iterations`
//! Laplacian passes (weight 1/2).
std::vector<Vec3> shrink_by_msp(const Mesh& mesh, const SurfaceFunctions& functions,
                                int smoothing_iterations);

//! A curve graph whose nodes own mesh vertices (the state between the skeleton steps).
struct CurveGraph {
    std::vector<Vec3> position;
    std::vector<std::vector<int>> owned;     //!< mesh vertices of each node
    std::vector<std::vector<int>> adjacent;  //!< neighbours of each node (no duplicates)
};

//! Collapses edges of the shrunk mesh (halfedge collapse i -> j, cheapest first, cost
//! w_a * p_j^T (Q_i + Q_j) p_j + w_b * |p_i - p_j| * sum_k |p_i - p_k|, Au et al. 2008 eqs. 4-6)
//! while any edge has a triangle; a collapsed vertex hands its owned vertices to the survivor.
//! The result has one node per surviving vertex, joined by the remaining (triangle-free) edges.
CurveGraph contract_to_curve(const Mesh& mesh, const std::vector<Vec3>& shrunk, double shape_weight,
                             double sampling_weight, const Progress& progress, Report& report);

//! The first two steps of extract_skeleton: the shrunk points and their contraction. They need
//! only the topology, normals and MSP values of `functions`. Report: seconds under
//! "skeleton.shrink" and "skeleton.contract". Checks for cancellation but reports no progress.
struct Contraction {
    std::vector<Vec3> shrunk;
    CurveGraph graph;
};
Contraction contract_surface(const Mesh& mesh, const SurfaceFunctions& functions,
                             const SkeletonOptions& options, const Progress& progress, Report& report);

}  // namespace segtransfer
