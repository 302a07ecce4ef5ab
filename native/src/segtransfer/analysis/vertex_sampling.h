#pragma once
//! \file vertex_sampling.h
//! Evaluating a per-vertex function at a spaced subset of the vertices and filling the others
//! in from their neighbours (used by the MSP and its gradient on large meshes).

#include "segtransfer/analysis/mesh_topology.h"

#include <algorithm>
#include <queue>
#include <vector>

namespace segtransfer {

//! All vertices (hops <= 0), or a maximal set of vertices more than `hops` edges apart chosen
//! greedily in index order (deterministic, and unchanged by rigid motions): about 1/4 of them
//! for hops = 1, 1/10 for hops = 2. 1 marks a chosen vertex.
std::vector<char> spaced_vertices(const MeshTopology& topo, int vertex_count, int hops);

//! Gives every vertex without a value (known[v] == 0) one from its ring neighbours that have
//! one, in breadth-first order from the known vertices: calls fill(v, neighbours) with the
//! known ring neighbours of v in ring order (never empty), then marks v known. Returns how many
//! stay unknown (pieces of the mesh without any known vertex).
template <class Fill>
int fill_breadth_first(const MeshTopology& topo, std::vector<char>& known, Fill fill) {
    const int nv = static_cast<int>(known.size());
    std::queue<int> queue;
    std::vector<char> queued(nv, 0);
    for (int v = 0; v < nv; ++v) {
        if (known[v]) continue;
        for (int k = topo.vertex_neighbor_start[v]; k < topo.vertex_neighbor_start[v + 1]; ++k)
            if (known[topo.vertex_neighbors[k]]) {
                queue.push(v);
                queued[v] = 1;
                break;
            }
    }
    std::vector<int> neighbours;
    while (!queue.empty()) {
        const int v = queue.front();
        queue.pop();
        neighbours.clear();
        for (int k = topo.vertex_neighbor_start[v]; k < topo.vertex_neighbor_start[v + 1]; ++k) {
            const int nb = topo.vertex_neighbors[k];
            if (known[nb]) {
                neighbours.push_back(nb);
            } else if (!queued[nb]) {
                queued[nb] = 1;
                queue.push(nb);
            }
        }
        if (neighbours.empty()) continue;  // cannot happen: it was queued from a known neighbour
        fill(v, neighbours);
        known[v] = 1;
    }
    return static_cast<int>(std::count(known.begin(), known.end(), 0));
}

}  // namespace segtransfer
