#include "segtransfer/analysis/agd.h"

#include "segtransfer/analysis/geodesic.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace segtransfer {

std::vector<double> edge_geodesic_distances(const Mesh& mesh, const MeshTopology& topo, int source) {
    const auto len = edge_lengths(mesh, topo);
    std::vector<double> dist(mesh.vertex_count(), kInf);
    std::vector<HeapItem> heap;
    dijkstra(topo, len, source, dist, heap, [](int, double) {});
    return dist;
}

void normalise_unit_range(std::vector<double>& values) {
    if (values.empty()) return;
    double lo = kInf, hi = -kInf;
    for (double x : values)
        if (std::isfinite(x)) lo = std::min(lo, x), hi = std::max(hi, x);
    const double span = hi - lo;
    for (double& x : values) x = (span > 0.0 && std::isfinite(x)) ? (x - lo) / span : 0.0;
}

std::vector<double> compute_agd(const Mesh& mesh, const MeshTopology& topo, int samples,
                                const Progress& progress) {
    const int nv = mesh.vertex_count();
    if (nv == 0) return {};
    if (samples <= 0 || samples >= nv) return compute_agd_exact(mesh, topo, progress);
    const auto len = edge_lengths(mesh, topo);

    // Farthest-point sampling with truncated Dijkstra updates (each new source only re-settles
    // the vertices it is nearer to), which also yields the geodesic Voronoi cells.
    std::vector<double> nearest(nv, kInf);
    std::vector<int> cell(nv, -1);
    std::vector<int> sources;
    std::vector<HeapItem> heap;
    int next = 0;
    for (int s = 0; s < samples; ++s) {
        progress.check();
        sources.push_back(next);
        dijkstra(topo, len, next, nearest, heap, [&](int v, double) { cell[v] = s; });
        double far = -1.0;
        for (int v = 0; v < nv; ++v) {
            const double d = std::isfinite(nearest[v]) ? nearest[v] : std::numeric_limits<double>::max();
            if (d > far) far = d, next = v;
        }
        if (far <= 0.0) break;  // every vertex is a source already
    }
    const int ns = static_cast<int>(sources.size());
    std::vector<double> weight(ns, 0.0);
    for (int v = 0; v < nv; ++v)
        if (cell[v] >= 0) weight[cell[v]] += topo.vertex_areas[v];

    // Full distance fields from every source, in parallel; accumulated per component.
    std::vector<double> agd(nv, 0.0), wsum(nv, 0.0);
    std::vector<std::vector<float>> fields(ns);
    tbb::parallel_for(tbb::blocked_range<int>(0, ns, 1), [&](const tbb::blocked_range<int>& r) {
        std::vector<double> dist(nv);
        std::vector<HeapItem> local_heap;
        for (int s = r.begin(); s < r.end(); ++s) {
            if (progress.cancelled()) return;
            std::fill(dist.begin(), dist.end(), kInf);
            dijkstra(topo, len, sources[s], dist, local_heap, [](int, double) {});
            fields[s].assign(dist.begin(), dist.end());
        }
    });
    progress.check();
    for (int s = 0; s < ns; ++s) {
        const auto& f = fields[s];
        for (int v = 0; v < nv; ++v)
            if (std::isfinite(f[v])) {
                agd[v] += weight[s] * f[v];
                wsum[v] += weight[s];
            }
    }
    for (int v = 0; v < nv; ++v) agd[v] = wsum[v] > 0.0 ? agd[v] / wsum[v] : 0.0;
    return agd;
}

std::vector<double> compute_agd_exact(const Mesh& mesh, const MeshTopology& topo,
                                      const Progress& progress) {
    const int nv = mesh.vertex_count();
    const auto len = edge_lengths(mesh, topo);
    std::vector<double> agd(nv, 0.0);
    tbb::parallel_for(tbb::blocked_range<int>(0, nv, 16), [&](const tbb::blocked_range<int>& r) {
        std::vector<double> dist(nv);
        std::vector<HeapItem> heap;
        for (int v = r.begin(); v < r.end(); ++v) {
            if (progress.cancelled()) return;
            std::fill(dist.begin(), dist.end(), kInf);
            dijkstra(topo, len, v, dist, heap, [](int, double) {});
            double sum = 0.0, area = 0.0;
            for (int u = 0; u < nv; ++u)
                if (std::isfinite(dist[u])) {
                    sum += topo.vertex_areas[u] * dist[u];
                    area += topo.vertex_areas[u];
                }
            agd[v] = area > 0.0 ? sum / area : 0.0;
        }
    });
    progress.check();
    return agd;
}

}  // namespace segtransfer
