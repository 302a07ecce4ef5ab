#include "segtransfer/analysis/vertex_sampling.h"

namespace segtransfer {

std::vector<char> spaced_vertices(const MeshTopology& topo, int nv, int hops) {
    std::vector<char> chosen(nv, 1);
    if (hops <= 0) return chosen;
    std::fill(chosen.begin(), chosen.end(), 0);
    std::vector<int> blocked(nv, 0);  // 1 + hop distance to the nearest chosen vertex, 0 = none
    std::vector<int> frontier, next;
    for (int v = 0; v < nv; ++v) {
        if (blocked[v]) continue;
        chosen[v] = 1;
        blocked[v] = 1;
        frontier.assign(1, v);
        for (int h = 1; h <= hops && !frontier.empty(); ++h) {
            next.clear();
            for (int a : frontier)
                for (int k = topo.vertex_neighbor_start[a]; k < topo.vertex_neighbor_start[a + 1]; ++k) {
                    const int b = topo.vertex_neighbors[k];
                    if (blocked[b] == 0 || blocked[b] > h + 1) {
                        blocked[b] = h + 1;
                        next.push_back(b);
                    }
                }
            frontier.swap(next);
        }
    }
    return chosen;
}

}  // namespace segtransfer
