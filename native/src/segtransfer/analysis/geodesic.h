#pragma once
//! \file geodesic.h
//! Edge-path (Dijkstra) distances over a mesh's vertex graph, shared by the AGD and the
//! canonical numbering.

#include "segtransfer/analysis/mesh_topology.h"
#include "segtransfer/core/mesh.h"

#include <algorithm>
#include <limits>
#include <utility>
#include <vector>

namespace segtransfer {

//! Length of every directed vertex-graph edge, indexed like topo.vertex_neighbors.
inline std::vector<double> edge_lengths(const Mesh& mesh, const MeshTopology& topo) {
    std::vector<double> len(topo.vertex_neighbors.size());
    for (int v = 0; v < mesh.vertex_count(); ++v)
        for (int k = topo.vertex_neighbor_start[v]; k < topo.vertex_neighbor_start[v + 1]; ++k)
            len[k] = (mesh.positions[v] - mesh.positions[topo.vertex_neighbors[k]]).norm();
    return len;
}

//! The distance of a vertex not reached (yet).
inline constexpr double kInf = std::numeric_limits<double>::infinity();

using HeapItem = std::pair<double, int>;

//! Dijkstra from `source` over edge lengths `len`; only vertices whose distance improves on
//! dist[v] are settled, and dist is lowered (so calls with further sources give the distance to
//! the nearest of them: the incremental farthest-point-sampling update, or several sources).
//! visit(v, d) is called for each settled vertex. `heap` is scratch space.
template <class Visit>
void dijkstra(const MeshTopology& topo, const std::vector<double>& len, int source,
              std::vector<double>& dist, std::vector<HeapItem>& heap, Visit&& visit) {
    auto greater = [](const HeapItem& a, const HeapItem& b) { return a.first > b.first; };
    heap.clear();
    dist[source] = 0.0;
    heap.push_back({0.0, source});
    while (!heap.empty()) {
        std::pop_heap(heap.begin(), heap.end(), greater);
        const auto [d, v] = heap.back();
        heap.pop_back();
        if (d > dist[v]) continue;
        visit(v, d);
        for (int k = topo.vertex_neighbor_start[v]; k < topo.vertex_neighbor_start[v + 1]; ++k) {
            const int u = topo.vertex_neighbors[k];
            const double nd = d + len[k];
            if (nd < dist[u]) {
                dist[u] = nd;
                heap.push_back({nd, u});
                std::push_heap(heap.begin(), heap.end(), greater);
            }
        }
    }
}

}  // namespace segtransfer
