#include "segtransfer/analysis/mesh_topology.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>

namespace segtransfer {

namespace {

int find_root(std::vector<int>& parent, int x) {
    while (parent[x] != x) {
        parent[x] = parent[parent[x]];
        x = parent[x];
    }
    return x;
}

}  // namespace

MeshTopology build_topology(const Mesh& mesh) {
    MeshTopology topo;
    const int nv = mesh.vertex_count();
    const int nt = mesh.triangle_count();
    topo.bbox_diagonal = bounding_box_diagonal(mesh);

    // Half-edge keys sorted by their undirected edge: equal keys are the triangles of one edge.
    struct Key {
        std::uint64_t edge;
        int corner;  // 3 * t + i
    };
    std::vector<Key> keys(static_cast<size_t>(nt) * 3);
    for (int t = 0; t < nt; ++t) {
        const auto& f = mesh.triangles[t];
        for (int i = 0; i < 3; ++i) {
            const int a = std::min(f[i], f[(i + 1) % 3]);
            const int b = std::max(f[i], f[(i + 1) % 3]);
            keys[3 * t + i] = {(static_cast<std::uint64_t>(a) << 32) | static_cast<std::uint32_t>(b),
                               3 * t + i};
        }
    }
    std::sort(keys.begin(), keys.end(), [](const Key& x, const Key& y) {
        return x.edge < y.edge || (x.edge == y.edge && x.corner < y.corner);
    });

    topo.triangle_neighbors.assign(nt, {-1, -1, -1});
    topo.triangle_neighbor_edge.assign(nt, {-1, -1, -1});
    topo.edges.reserve(keys.size() / 2 + 1);
    double edge_length_sum = 0.0;
    for (size_t i = 0; i < keys.size();) {
        size_t j = i;
        while (j < keys.size() && keys[j].edge == keys[i].edge) ++j;
        const int a = static_cast<int>(keys[i].edge >> 32);
        const int b = static_cast<int>(keys[i].edge & 0xffffffffu);
        topo.edges.push_back({a, b});
        edge_length_sum += (mesh.positions[a] - mesh.positions[b]).norm();
        const size_t count = j - i;
        if (count == 1) {
            ++topo.boundary_edge_count;
        } else if (count == 2) {
            const int c0 = keys[i].corner, c1 = keys[i + 1].corner;
            topo.triangle_neighbors[c0 / 3][c0 % 3] = c1 / 3;
            topo.triangle_neighbor_edge[c0 / 3][c0 % 3] = static_cast<signed char>(c1 % 3);
            topo.triangle_neighbors[c1 / 3][c1 % 3] = c0 / 3;
            topo.triangle_neighbor_edge[c1 / 3][c1 % 3] = static_cast<signed char>(c0 % 3);
        } else {
            ++topo.nonmanifold_edge_count;
        }
        i = j;
    }
    topo.mean_edge_length = topo.edges.empty() ? 0.0 : edge_length_sum / topo.edges.size();

    // Vertex rings from the unique edges.
    topo.vertex_neighbor_start.assign(nv + 1, 0);
    for (const auto& e : topo.edges) {
        ++topo.vertex_neighbor_start[e[0] + 1];
        ++topo.vertex_neighbor_start[e[1] + 1];
    }
    std::partial_sum(topo.vertex_neighbor_start.begin(), topo.vertex_neighbor_start.end(),
                     topo.vertex_neighbor_start.begin());
    topo.vertex_neighbors.resize(topo.vertex_neighbor_start[nv]);
    {
        std::vector<int> fill(topo.vertex_neighbor_start.begin(), topo.vertex_neighbor_start.end() - 1);
        for (const auto& e : topo.edges) {
            topo.vertex_neighbors[fill[e[0]]++] = e[1];
            topo.vertex_neighbors[fill[e[1]]++] = e[0];
        }
    }

    // Triangles around each vertex.
    topo.vertex_triangle_start.assign(nv + 1, 0);
    for (const auto& f : mesh.triangles)
        for (int v : f) ++topo.vertex_triangle_start[v + 1];
    std::partial_sum(topo.vertex_triangle_start.begin(), topo.vertex_triangle_start.end(),
                     topo.vertex_triangle_start.begin());
    topo.vertex_triangles.resize(topo.vertex_triangle_start[nv]);
    {
        std::vector<int> fill(topo.vertex_triangle_start.begin(), topo.vertex_triangle_start.end() - 1);
        for (int t = 0; t < nt; ++t)
            for (int v : mesh.triangles[t]) topo.vertex_triangles[fill[v]++] = t;
    }

    // Components (union-find over edges).
    std::vector<int> parent(nv);
    std::iota(parent.begin(), parent.end(), 0);
    for (const auto& e : topo.edges) {
        const int ra = find_root(parent, e[0]), rb = find_root(parent, e[1]);
        if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
    }
    topo.vertex_component.assign(nv, -1);
    std::vector<int> root_component(nv, -1);
    for (int v = 0; v < nv; ++v) {
        const int r = find_root(parent, v);
        if (root_component[r] < 0) root_component[r] = topo.component_count++;
        topo.vertex_component[v] = root_component[r];
    }

    // Angle-weighted normals and vertex areas; the signed volume of each component decides
    // whether its faces point outwards (a mesh wound the other way gets flipped normals, so
    // "inward" always means into the solid).
    topo.vertex_normals.assign(nv, Vec3::Zero());
    topo.vertex_areas.assign(nv, 0.0);
    std::vector<double> component_volume(topo.component_count, 0.0);
    for (int t = 0; t < nt; ++t) {
        const auto& f = mesh.triangles[t];
        const Vec3& p0 = mesh.positions[f[0]];
        const Vec3& p1 = mesh.positions[f[1]];
        const Vec3& p2 = mesh.positions[f[2]];
        const Vec3 n = (p1 - p0).cross(p2 - p0);
        const double twice_area = n.norm();
        component_volume[topo.vertex_component[f[0]]] += p0.dot(p1.cross(p2)) / 6.0;
        if (!(twice_area > 0.0)) continue;
        const Vec3 un = n / twice_area;
        for (int i = 0; i < 3; ++i) {
            const Vec3 e1 = mesh.positions[f[(i + 1) % 3]] - mesh.positions[f[i]];
            const Vec3 e2 = mesh.positions[f[(i + 2) % 3]] - mesh.positions[f[i]];
            const double denom = e1.norm() * e2.norm();
            if (!(denom > 0.0)) continue;
            const double angle = std::acos(std::clamp(e1.dot(e2) / denom, -1.0, 1.0));
            topo.vertex_normals[f[i]] += angle * un;
            topo.vertex_areas[f[i]] += twice_area / 6.0;
        }
    }
    for (int v = 0; v < nv; ++v) {
        Vec3& n = topo.vertex_normals[v];
        const double len = n.norm();
        n = len > 0.0 ? Vec3(n / len) : Vec3::Zero();
        if (component_volume[topo.vertex_component[v]] < 0.0) n = -n;
    }
    return topo;
}

}  // namespace segtransfer
