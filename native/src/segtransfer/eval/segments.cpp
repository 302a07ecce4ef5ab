// Mesh topology for the metrics: the edge table, connected segments, cut vertices, Dijkstra
// along edges and the Cut Discrepancy (Chen et al. 2009, section 4.1).

#include "segtransfer/core/errors.h"
#include "segtransfer/core/union_find.h"
#include "segtransfer/eval/metrics.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <numeric>
#include <queue>
#include <string>
#include <utility>

namespace segtransfer {

MeshEdges build_mesh_edges(const Mesh& mesh) {
    // Every triangle side as (vertex pair key, triangle); sorting groups the sides of one edge.
    const int nt = mesh.triangle_count();
    const auto nv = static_cast<std::uint64_t>(mesh.vertex_count());
    std::vector<std::pair<std::uint64_t, int>> sides;
    sides.reserve(static_cast<size_t>(nt) * 3);
    for (int t = 0; t < nt; ++t) {
        const auto& tri = mesh.triangles[t];
        for (int k = 0; k < 3; ++k) {
            const auto a = static_cast<std::uint64_t>(tri[k]);
            const auto b = static_cast<std::uint64_t>(tri[(k + 1) % 3]);
            sides.emplace_back(std::min(a, b) * nv + std::max(a, b), t);
        }
    }
    std::sort(sides.begin(), sides.end());

    MeshEdges edges;
    edges.face_offsets.push_back(0);
    edges.faces.reserve(sides.size());
    for (size_t i = 0; i < sides.size();) {
        size_t j = i;
        while (j < sides.size() && sides[j].first == sides[i].first) {
            // A degenerate input may repeat a triangle on one edge; keep each triangle once.
            if (j == i || sides[j].second != sides[j - 1].second)
                edges.faces.push_back(sides[j].second);
            ++j;
        }
        const int a = static_cast<int>(sides[i].first / nv);
        const int b = static_cast<int>(sides[i].first % nv);
        edges.vertices.push_back({a, b});
        edges.lengths.push_back((mesh.positions[a] - mesh.positions[b]).norm());
        edges.face_offsets.push_back(static_cast<int>(edges.faces.size()));
        i = j;
    }

    // Edges at each vertex (CSR), for Dijkstra.
    edges.vertex_offsets.assign(mesh.vertex_count() + 1, 0);
    for (const auto& e : edges.vertices) {
        ++edges.vertex_offsets[e[0] + 1];
        ++edges.vertex_offsets[e[1] + 1];
    }
    std::partial_sum(edges.vertex_offsets.begin(), edges.vertex_offsets.end(),
                     edges.vertex_offsets.begin());
    edges.vertex_edges.resize(edges.vertex_offsets.back());
    std::vector<int> fill(edges.vertex_offsets.begin(), edges.vertex_offsets.end() - 1);
    for (int e = 0; e < edges.edge_count(); ++e) {
        edges.vertex_edges[fill[edges.vertices[e][0]]++] = e;
        edges.vertex_edges[fill[edges.vertices[e][1]]++] = e;
    }
    return edges;
}

namespace {

void check_per_triangle(const Mesh& mesh, const std::vector<int>& labels, const char* what) {
    if (static_cast<int>(labels.size()) != mesh.triangle_count())
        throw InputError(std::string(what) + " has " + std::to_string(labels.size()) +
                         " labels but the mesh has " + std::to_string(mesh.triangle_count()) +
                         " triangles");
}

}  // namespace

std::vector<int> connected_segments(const Mesh& mesh, const MeshEdges& edges,
                                    const std::vector<int>& labels) {
    check_per_triangle(mesh, labels, "segmentation");
    const int nt = mesh.triangle_count();
    std::vector<int> parent(nt);
    std::iota(parent.begin(), parent.end(), 0);
    for (int e = 0; e < edges.edge_count(); ++e) {
        const int first = edges.faces[edges.face_offsets[e]];
        for (int k = edges.face_offsets[e] + 1; k < edges.face_offsets[e + 1]; ++k) {
            const int other = edges.faces[k];
            if (labels[other] != labels[first]) continue;
            const int ra = find_root(parent, first);
            const int rb = find_root(parent, other);
            if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);  // deterministic roots
        }
    }
    // Number the components in the order of their first triangle.
    std::vector<int> segment(nt, -1);
    std::vector<int> root_segment(nt, -1);
    int count = 0;
    for (int t = 0; t < nt; ++t) {
        const int r = find_root(parent, t);
        if (root_segment[r] < 0) root_segment[r] = count++;
        segment[t] = root_segment[r];
    }
    return segment;
}

std::vector<char> cut_vertices(const Mesh& mesh, const MeshEdges& edges,
                               const std::vector<int>& segments) {
    check_per_triangle(mesh, segments, "segmentation");
    std::vector<char> cut(mesh.vertex_count(), 0);
    for (int e = 0; e < edges.edge_count(); ++e) {
        const int first = edges.faces[edges.face_offsets[e]];
        for (int k = edges.face_offsets[e] + 1; k < edges.face_offsets[e + 1]; ++k) {
            if (segments[edges.faces[k]] != segments[first]) {
                cut[edges.vertices[e][0]] = 1;
                cut[edges.vertices[e][1]] = 1;
                break;
            }
        }
    }
    return cut;
}

std::vector<double> edge_distances_from(const Mesh& mesh, const MeshEdges& edges,
                                        const std::vector<char>& sources) {
    ST_ASSERT(static_cast<int>(sources.size()) == mesh.vertex_count(),
              "one source flag per vertex");
    const double inf = std::numeric_limits<double>::infinity();
    std::vector<double> dist(mesh.vertex_count(), inf);
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
    for (int v = 0; v < mesh.vertex_count(); ++v) {
        if (sources[v]) {
            dist[v] = 0;
            heap.emplace(0.0, v);
        }
    }
    // Lazy deletion: a popped entry older than the vertex's best distance is skipped.
    while (!heap.empty()) {
        const auto [d, v] = heap.top();
        heap.pop();
        if (d > dist[v]) continue;
        for (int k = edges.vertex_offsets[v]; k < edges.vertex_offsets[v + 1]; ++k) {
            const int e = edges.vertex_edges[k];
            const int w = edges.vertices[e][0] == v ? edges.vertices[e][1] : edges.vertices[e][0];
            const double nd = d + edges.lengths[e];
            if (nd < dist[w]) {
                dist[w] = nd;
                heap.emplace(nd, w);
            }
        }
    }
    return dist;
}

double mean_centroid_radius(const Mesh& mesh) {
    double area = 0;
    Vec3 centroid = Vec3::Zero();
    for (int t = 0; t < mesh.triangle_count(); ++t) {
        const double a = triangle_area(mesh, t);
        centroid += a * triangle_centroid(mesh, t);
        area += a;
    }
    if (area <= 0) return 0;
    centroid /= area;
    double distance = 0;
    for (int t = 0; t < mesh.triangle_count(); ++t)
        distance += triangle_area(mesh, t) * (triangle_centroid(mesh, t) - centroid).norm();
    return distance / area;
}

namespace detail {

// CD from precomputed cut flags and distances, so a candidate's Dijkstra is reused across
// truths. The benchmark (EvaluateCutDiscrepancy) sums, over the cut vertices of each side, the
// distance to the other side's cuts, and divides the pooled sum by the pooled count.
double cut_discrepancy_from(const std::vector<char>& cut_a, const std::vector<double>& dist_to_a,
                            const std::vector<char>& cut_b, const std::vector<double>& dist_to_b,
                            double radius) {
    const bool any_a = std::find(cut_a.begin(), cut_a.end(), 1) != cut_a.end();
    const bool any_b = std::find(cut_b.begin(), cut_b.end(), 1) != cut_b.end();
    if (!any_a && !any_b) return 0.0;
    if (!any_a || !any_b) return std::numeric_limits<double>::quiet_NaN();
    double sum = 0;
    double count = 0;
    for (size_t v = 0; v < cut_a.size(); ++v) {
        // A cut vertex in another connected component than every cut of the other side has no
        // finite distance; it is left out (the benchmark would add FLT_MAX).
        if (cut_a[v] && std::isfinite(dist_to_b[v])) {
            sum += dist_to_b[v];
            count += 1;
        }
        if (cut_b[v] && std::isfinite(dist_to_a[v])) {
            sum += dist_to_a[v];
            count += 1;
        }
    }
    if (count == 0 || radius <= 0) return std::numeric_limits<double>::quiet_NaN();
    return sum / count / radius;
}

}  // namespace detail

double cut_discrepancy(const Mesh& mesh, const MeshEdges& edges, const std::vector<int>& a,
                       const std::vector<int>& b) {
    check_per_triangle(mesh, a, "candidate");
    check_per_triangle(mesh, b, "truth");
    const auto cut_a = cut_vertices(mesh, edges, a);
    const auto cut_b = cut_vertices(mesh, edges, b);
    return detail::cut_discrepancy_from(cut_a, edge_distances_from(mesh, edges, cut_a), cut_b,
                                        edge_distances_from(mesh, edges, cut_b),
                                        mean_centroid_radius(mesh));
}

}  // namespace segtransfer
