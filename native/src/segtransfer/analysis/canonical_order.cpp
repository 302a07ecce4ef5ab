#include "segtransfer/analysis/canonical_order.h"

#include "segtransfer/analysis/geodesic.h"
#include "segtransfer/analysis/mesh_topology.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <random>
#include <utility>

namespace segtransfer {

namespace {

// Position order z, then x, then y (intake refuses non-finite positions): the last tie-break.
bool position_less(const Vec3& p, const Vec3& q) {
    if (p.z() != q.z()) return p.z() < q.z();
    if (p.x() != q.x()) return p.x() < q.x();
    return p.y() < q.y();
}

// Triangle t's corners in canonical indices, rotated to start at the smallest (orientation kept).
std::array<int, 3> canonical_corners(const Mesh& mesh, int t, const std::vector<int>& rank) {
    std::array<int, 3> k;
    for (int c = 0; c < 3; ++c) k[c] = rank[mesh.triangles[t][c]];
    std::rotate(k.begin(), std::min_element(k.begin(), k.end()), k.end());
    return k;
}

}  // namespace

CanonicalOrder canonical_order(const Mesh& mesh, int start_kind) {
    CanonicalOrder order;
    const int nv = mesh.vertex_count();
    const int nt = mesh.triangle_count();
    // Vertices by edge-path distance from a start vertex of their piece: the vertex farthest
    // from the area-weighted centroid. So the numbering runs from an extremity along the
    // surface (as a mesh built ring by ring is numbered), whatever the pose; the distances are
    // compared on a grid of 1e-9 of the bounding-box diagonal, so that two paths of equal
    // length summed in another order do not swap vertices, and then by position.
    const MeshTopology topo = build_topology(mesh);
    Vec3 centroid = Vec3::Zero();
    double area = 0.0;
    for (int v = 0; v < nv; ++v) {
        centroid += topo.vertex_areas[v] * mesh.positions[v];
        area += topo.vertex_areas[v];
    }
    if (area > 0.0) centroid /= area;
    // The centroid is summed in the mesh's order, so its last bits depend on it: distances from
    // it are compared on the same grid (two tips of a mirror-symmetric shape tie, and the
    // position decides).
    const double grid = 1e-9 * std::max(topo.bbox_diagonal, 1e-300);
    std::vector<int> start(topo.component_count, -1);
    std::vector<long long> far(topo.component_count, -1);
    for (int v = 0; v < nv; ++v) {
        const int c = topo.vertex_component[v];
        const long long d = std::llround((mesh.positions[v] - centroid).norm() / grid);
        if (d > far[c] || (d == far[c] && position_less(mesh.positions[v], mesh.positions[start[c]])))
            far[c] = d, start[c] = v;
    }
    std::vector<double> dist(nv, std::numeric_limits<double>::infinity());
    const std::vector<double> len = edge_lengths(mesh, topo);
    std::vector<HeapItem> heap;
    for (int s : start)
        if (s >= 0) dijkstra(topo, len, s, dist, heap, [](int, double) {});
    std::vector<long long> step(nv);
    auto to_steps = [&] {
        for (int v = 0; v < nv; ++v)
            step[v] = std::isfinite(dist[v]) ? std::llround(dist[v] / grid)
                                             : std::numeric_limits<long long>::max();
    };
    to_steps();
    if (start_kind == 1) {
        // The other end: the vertex of each piece farthest by edge paths from the first start
        // (compared on the same grid, ties by position), and the distances from it.
        std::vector<long long> farthest(topo.component_count, -1);
        for (int v = 0; v < nv; ++v) {
            const int c = topo.vertex_component[v];
            if (step[v] > farthest[c] ||
                (step[v] == farthest[c] && position_less(mesh.positions[v], mesh.positions[start[c]])))
                farthest[c] = step[v], start[c] = v;
        }
        std::fill(dist.begin(), dist.end(), std::numeric_limits<double>::infinity());
        for (int s : start)
            if (s >= 0) dijkstra(topo, len, s, dist, heap, [](int, double) {});
        to_steps();
    }
    order.vertex.resize(nv);
    std::iota(order.vertex.begin(), order.vertex.end(), 0);
    // Coincident vertices at the same distance keep their relative order.
    std::stable_sort(order.vertex.begin(), order.vertex.end(), [&](int a, int b) {
        if (step[a] != step[b]) return step[a] < step[b];
        return position_less(mesh.positions[a], mesh.positions[b]);
    });
    if (start_kind == 2) {
        // Start 0's order shuffled by a fixed permutation of the ranks (Fisher-Yates on
        // mt19937_64 with an exact bounded draw, the same on every platform): as little tied
        // to the file as the canonical order, as unstructured as a random renumbering.
        std::mt19937_64 rng(0x5e67a2f5ULL);
        for (int i = nv - 1; i > 0; --i) {
            const auto bound = static_cast<std::uint64_t>(i) + 1;
            const std::uint64_t limit = std::numeric_limits<std::uint64_t>::max() -
                                        std::numeric_limits<std::uint64_t>::max() % bound;
            std::uint64_t x = rng();
            while (x >= limit) x = rng();
            std::swap(order.vertex[i], order.vertex[static_cast<int>(x % bound)]);
        }
    }
    order.vertex_rank.resize(nv);
    for (int i = 0; i < nv; ++i) order.vertex_rank[order.vertex[i]] = i;

    // Each triangle's corners in new indices, rotated to start at the smallest.
    std::vector<std::array<int, 3>> key(nt);
    for (int t = 0; t < nt; ++t) key[t] = canonical_corners(mesh, t, order.vertex_rank);
    order.triangle.resize(nt);
    std::iota(order.triangle.begin(), order.triangle.end(), 0);
    std::stable_sort(order.triangle.begin(), order.triangle.end(),
                     [&](int a, int b) { return key[a] < key[b]; });

    for (int i = 0; i < nv && order.identity; ++i) order.identity = order.vertex[i] == i;
    for (int t = 0; t < nt && order.identity; ++t)
        order.identity = order.triangle[t] == t && key[t] == mesh.triangles[t];
    return order;
}

Mesh renumber_mesh(const Mesh& mesh, const CanonicalOrder& order) {
    Mesh out;
    out.polygon_count = mesh.polygon_count;
    out.stats = mesh.stats;
    out.positions.resize(mesh.positions.size());
    for (size_t i = 0; i < order.vertex.size(); ++i) out.positions[i] = mesh.positions[order.vertex[i]];
    out.triangles.resize(mesh.triangles.size());
    out.triangle_polygon.resize(mesh.triangle_polygon.size());
    for (size_t i = 0; i < order.triangle.size(); ++i) {
        const int t = order.triangle[i];
        out.triangles[i] = canonical_corners(mesh, t, order.vertex_rank);
        if (t < static_cast<int>(mesh.triangle_polygon.size())) out.triangle_polygon[i] = mesh.triangle_polygon[t];
    }
    return out;
}

}  // namespace segtransfer
