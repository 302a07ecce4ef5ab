#pragma once
// Helpers of the transfer tests: loop checks and hand-built skeletons, so the blocks of chapter 5
// are tested without the skeleton extraction or the correspondence.

#include "segtransfer/analysis/mesh_topology.h"
#include "segtransfer/core/mesh.h"
#include "segtransfer/skeleton/skeleton.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace segtransfer::test {

// True when consecutive loop vertices (cyclically) are joined by mesh edges.
inline bool is_edge_loop(const MeshTopology& topo, const std::vector<int>& loop) {
    if (loop.size() < 3) return false;
    for (size_t i = 0; i < loop.size(); ++i) {
        const int a = loop[i], b = loop[(i + 1) % loop.size()];
        const auto first = topo.vertex_neighbors.begin() + topo.vertex_neighbor_start[a];
        const auto last = topo.vertex_neighbors.begin() + topo.vertex_neighbor_start[a + 1];
        if (std::find(first, last, b) == last) return false;
    }
    return true;
}

// A skeleton of straight links: `chains` are polylines of node positions; a position repeated
// (exactly) in two chains is one shared node. Every mesh vertex is owned by its nearest node.
inline Skeleton polyline_skeleton(const Mesh& mesh, const std::vector<std::vector<Vec3>>& chains,
                                  double spacing) {
    Skeleton s;
    auto node_at = [&](const Vec3& p) {
        for (int i = 0; i < s.node_count(); ++i)
            if ((s.nodes[i].position - p).squaredNorm() < 1e-20) return i;
        SkeletonNode n;
        n.position = p;
        s.nodes.push_back(n);
        return s.node_count() - 1;
    };
    for (const auto& chain : chains) {
        SkeletonLink link;
        for (size_t k = 0; k + 1 < chain.size(); ++k) {
            const int steps = std::max(1, static_cast<int>(std::ceil((chain[k + 1] - chain[k]).norm() / spacing)));
            for (int i = 0; i < steps; ++i) {
                const Vec3 p = chain[k] + (chain[k + 1] - chain[k]) * (double(i) / steps);
                link.nodes.push_back(i == 0 ? node_at(p) : [&] {
                    SkeletonNode n;
                    n.position = p;
                    s.nodes.push_back(n);
                    return s.node_count() - 1;
                }());
            }
        }
        link.nodes.push_back(node_at(chain.back()));
        s.links.push_back(link);
    }
    s.node_neighbors.assign(s.node_count(), {});
    for (const auto& l : s.links)
        for (size_t i = 0; i + 1 < l.nodes.size(); ++i) {
            s.node_neighbors[l.nodes[i]].push_back(l.nodes[i + 1]);
            s.node_neighbors[l.nodes[i + 1]].push_back(l.nodes[i]);
        }
    for (auto& nb : s.node_neighbors) {
        std::sort(nb.begin(), nb.end());
        nb.erase(std::unique(nb.begin(), nb.end()), nb.end());
    }
    s.vertex_node.assign(mesh.vertex_count(), 0);
    for (int v = 0; v < mesh.vertex_count(); ++v) {
        double best = 1e300;
        for (int i = 0; i < s.node_count(); ++i) {
            const double d = (s.nodes[i].position - mesh.positions[v]).squaredNorm();
            if (d < best) best = d, s.vertex_node[v] = i;
        }
        s.nodes[s.vertex_node[v]].vertices.push_back(v);
    }
    for (auto& n : s.nodes) {
        double r = 0.0;
        for (int v : n.vertices) r += (mesh.positions[v] - n.position).norm();
        n.radius = n.vertices.empty() ? 0.0 : r / n.vertices.size();
    }
    return s;
}

}  // namespace segtransfer::test

namespace segtransfer::test {

// The ring of a surface of revolution (about z) whose height is nearest to z, sorted by angle.
inline std::vector<int> ring_near(const Mesh& m, double z) {
    double best = 1e300;
    for (const Vec3& p : m.positions) best = std::min(best, std::abs(p.z() - z));
    std::vector<int> ring;
    for (int v = 0; v < m.vertex_count(); ++v)
        if (std::abs(std::abs(m.positions[v].z() - z) - best) < 1e-9 &&
            std::hypot(m.positions[v].x(), m.positions[v].y()) > 1e-9)
            ring.push_back(v);
    // Only one side of z (the nearest ring may have a mirror at the same distance).
    const double zr = m.positions[ring.front()].z();
    ring.erase(std::remove_if(ring.begin(), ring.end(),
                              [&](int v) { return std::abs(m.positions[v].z() - zr) > 1e-9; }),
               ring.end());
    std::sort(ring.begin(), ring.end(), [&](int a, int b) {
        return std::atan2(m.positions[a].y(), m.positions[a].x()) <
               std::atan2(m.positions[b].y(), m.positions[b].x());
    });
    return ring;
}

}  // namespace segtransfer::test
