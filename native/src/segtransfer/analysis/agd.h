#pragma once
//! \file agd.h
//! Average geodesic distance (used by the thesis' node cost, eq. 4.2). Geodesics are shortest
//! paths along mesh edges (Dijkstra); AGD(v) = sum_u A_u g(v, u) / sum_u A_u over v's component,
//! with A_u the vertex area.

#include "segtransfer/analysis/mesh_topology.h"
#include "segtransfer/core/mesh.h"
#include "segtransfer/core/progress.h"

#include <vector>

namespace segtransfer {

//! Shortest edge-path distances from `source` to every vertex (+inf where unreachable).
std::vector<double> edge_geodesic_distances(const Mesh& mesh, const MeshTopology& topo, int source);

//! Sampled AGD in mesh units: `samples` sources chosen by farthest-point sampling (from vertex 0,
//! then always the farthest from those chosen), each weighted by the area of its geodesic
//! Voronoi cell. Cost: `samples` Dijkstra runs, in parallel. samples <= 0 or >= the vertex count
//! gives the exact value.
std::vector<double> compute_agd(const Mesh& mesh, const MeshTopology& topo, int samples,
                                const Progress& progress);

//! Exact AGD in mesh units (one Dijkstra per vertex; for small meshes and tests).
std::vector<double> compute_agd_exact(const Mesh& mesh, const MeshTopology& topo,
                                      const Progress& progress);

//! (a - min) / (max - min) in place; all zeros when max == min.
void normalise_unit_range(std::vector<double>& values);

}  // namespace segtransfer
