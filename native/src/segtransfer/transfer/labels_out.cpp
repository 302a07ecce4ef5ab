#include "segtransfer/transfer/labels_out.h"

#include "segtransfer/core/errors.h"
#include "segtransfer/core/union_find.h"
#include "segtransfer/mesh/intake.h"

#include <algorithm>
#include <array>
#include <cstdint>
#include <limits>
#include <numeric>
#include <queue>
#include <string>
#include <unordered_map>
#include <unordered_set>

namespace segtransfer {

namespace {

uint64_t edge_key(int a, int b) {
    if (a > b) std::swap(a, b);
    return (static_cast<uint64_t>(static_cast<uint32_t>(a)) << 32) | static_cast<uint32_t>(b);
}

// Shortest edge paths between nearby vertices; the arrays are reset only where touched.
class EdgePaths {
public:
    EdgePaths(const Mesh& mesh, const MeshTopology& topo)
        : mesh_(mesh), topo_(topo), dist_(mesh.vertex_count(), kInf), prev_(mesh.vertex_count(), -1) {}

    // Vertices from a to b inclusive; empty when b cannot be reached.
    std::vector<int> path(int a, int b) {
        for (int v : touched_) dist_[v] = kInf, prev_[v] = -1;
        touched_.clear();
        using Item = std::pair<double, int>;
        std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
        dist_[a] = 0.0;
        touched_.push_back(a);
        queue.push({0.0, a});
        while (!queue.empty()) {
            const auto [d, v] = queue.top();
            queue.pop();
            if (d > dist_[v]) continue;
            if (v == b) break;
            for (int i = topo_.vertex_neighbor_start[v]; i < topo_.vertex_neighbor_start[v + 1]; ++i) {
                const int w = topo_.vertex_neighbors[i];
                const double nd = d + (mesh_.positions[w] - mesh_.positions[v]).norm();
                if (nd < dist_[w]) {
                    if (dist_[w] == kInf) touched_.push_back(w);
                    dist_[w] = nd;
                    prev_[w] = v;
                    queue.push({nd, w});
                }
            }
        }
        if (dist_[b] == kInf) return {};
        std::vector<int> out;
        for (int v = b; v != -1; v = prev_[v]) out.push_back(v);
        std::reverse(out.begin(), out.end());
        return out;
    }

private:
    static constexpr double kInf = std::numeric_limits<double>::infinity();
    const Mesh& mesh_;
    const MeshTopology& topo_;
    std::vector<double> dist_;
    std::vector<int> prev_;
    std::vector<int> touched_;
};

}  // namespace

std::vector<int> snap_loop(const Mesh& mesh, const MeshTopology& topo, const std::vector<int>& seeds,
                           int loop_id, Report& report) {
    std::vector<int> s;
    for (int v : seeds)
        if (v >= 0 && v < mesh.vertex_count() && (s.empty() || s.back() != v)) s.push_back(v);
    while (s.size() > 1 && s.front() == s.back()) s.pop_back();
    auto fail = [&](const std::string& why) {
        report.warn("labels_out_snap_failed", "boundary loop could not be snapped to mesh edges: " + why,
                    "loop " + std::to_string(loop_id));
        return std::vector<int>{};
    };
    if (s.size() < 2) return fail("fewer than two distinct seed vertices");
    EdgePaths paths(mesh, topo);
    std::vector<int> loop;
    for (size_t i = 0; i < s.size(); ++i) {
        const std::vector<int> p = paths.path(s[i], s[(i + 1) % s.size()]);
        if (p.empty()) return fail("seed vertices in different components");
        // Append without the end vertex (it starts the next piece); cancel immediate backtracks.
        for (size_t k = 0; k + 1 < p.size(); ++k) {
            const int v = p[k];
            if (loop.size() >= 2 && loop[loop.size() - 2] == v) loop.pop_back();
            else if (loop.empty() || loop.back() != v) loop.push_back(v);
        }
    }
    // Backtracks across the closing point, and vertices visited twice: keep the loop simple by
    // cutting out the part between two visits of one vertex when it is the shorter detour.
    bool changed = true;
    while (changed && loop.size() >= 3) {
        changed = false;
        if (loop[1] == loop.back()) {
            loop.erase(loop.begin());
            loop.pop_back();
            changed = true;
            continue;
        }
        if (loop.front() == loop[loop.size() - 2]) {
            loop.pop_back();
            loop.pop_back();
            changed = true;
            continue;
        }
        std::unordered_map<int, size_t> seen;
        for (size_t k = 0; k < loop.size(); ++k) {
            auto [it, fresh] = seen.emplace(loop[k], k);
            if (fresh) continue;
            // loop[it->second .. k) is a sub-loop; drop whichever side is shorter in vertices.
            const size_t a = it->second, b = k;
            if (b - a <= loop.size() - (b - a)) loop.erase(loop.begin() + a, loop.begin() + b);
            else loop = std::vector<int>(loop.begin() + a, loop.begin() + b);
            changed = true;
            break;
        }
    }
    if (loop.size() < 3) return fail("the loop collapsed to fewer than three vertices");
    return loop;
}

SurfaceCut cut_surface(const Mesh& mesh, const MeshTopology& topo,
                       const std::vector<std::vector<int>>& loops, const LabelsOutOptions& options,
                       Report& report) {
    StageTimer timer(report, "transfer.labels_out");
    const int nt = mesh.triangle_count();
    ST_ASSERT(static_cast<int>(topo.triangle_neighbors.size()) == nt, "topology built on another mesh");
    std::unordered_set<uint64_t> cut;
    std::unordered_set<uint64_t> mesh_edges;
    mesh_edges.reserve(topo.edges.size() * 2);
    for (const auto& e : topo.edges) mesh_edges.insert(edge_key(e[0], e[1]));
    int not_edges = 0;
    for (const auto& loop : loops)
        for (size_t i = 0; i < loop.size() && loop.size() >= 2; ++i) {
            const uint64_t k = edge_key(loop[i], loop[(i + 1) % loop.size()]);
            if (mesh_edges.count(k)) cut.insert(k);
            else ++not_edges;
        }
    if (not_edges > 0)
        report.warn("labels_out_not_an_edge",
                    std::to_string(not_edges) + " consecutive loop vertices share no mesh edge; "
                    "those steps do not cut", "transfer.labels_out");
    auto crosses = [&](int t, int k) {
        return cut.count(edge_key(mesh.triangles[t][k], mesh.triangles[t][(k + 1) % 3])) > 0;
    };

    // Flood fill.
    std::vector<int> piece(nt, -1);
    int count = 0;
    std::vector<int> stack;
    for (int seed = 0; seed < nt; ++seed) {
        if (piece[seed] >= 0) continue;
        piece[seed] = count;
        stack.assign(1, seed);
        while (!stack.empty()) {
            const int t = stack.back();
            stack.pop_back();
            for (int k = 0; k < 3; ++k) {
                const int u = topo.triangle_neighbors[t][k];
                if (u >= 0 && piece[u] < 0 && !crosses(t, k)) {
                    piece[u] = count;
                    stack.push_back(u);
                }
            }
        }
        ++count;
    }

    // Merge slivers into the neighbour sharing the longest cut, smallest first.
    std::vector<double> area(count, 0.0);
    for (int t = 0; t < nt; ++t) area[piece[t]] += triangle_area(mesh, t);
    const double total = std::accumulate(area.begin(), area.end(), 0.0);
    std::vector<int> parent(count);
    std::iota(parent.begin(), parent.end(), 0);
    std::vector<int> order(count);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](int a, int b) { return area[a] < area[b]; });
    int merged = 0;
    std::vector<double> merged_area = area;
    std::vector<std::vector<int>> members(count);
    for (int t = 0; t < nt; ++t) members[piece[t]].push_back(t);
    for (int r : order) {
        const int root = find_root(parent, r);
        if (merged_area[root] >= options.merge_area_ratio * total) continue;
        std::unordered_map<int, double> shared;
        for (int t : members[root]) {
            for (int k = 0; k < 3; ++k) {
                const int u = topo.triangle_neighbors[t][k];
                if (u < 0) continue;
                const int ru = find_root(parent, piece[u]);
                if (ru == root) continue;
                shared[ru] += (mesh.positions[mesh.triangles[t][k]] -
                               mesh.positions[mesh.triangles[t][(k + 1) % 3]]).norm();
            }
        }
        int best = -1;
        double best_len = 0.0;
        for (const auto& [ru, len] : shared)
            if (len > best_len || (len == best_len && ru < best)) best = ru, best_len = len;
        if (best < 0) continue;
        parent[root] = best;
        merged_area[best] += merged_area[root];
        members[best].insert(members[best].end(), members[root].begin(), members[root].end());
        members[root].clear();
        ++merged;
    }
    // Renumber pieces 0.. in order of first triangle.
    std::vector<int> id(count, -1);
    SurfaceCut out;
    out.triangle_region.resize(nt);
    int next = 0;
    for (int t = 0; t < nt; ++t) {
        const int root = find_root(parent, piece[t]);
        if (id[root] < 0) id[root] = next++;
        out.triangle_region[t] = id[root];
    }
    out.region_area.assign(next, 0.0);
    out.region_centroid.assign(next, Vec3::Zero());
    out.region_triangle_count.assign(next, 0);
    for (int t = 0; t < nt; ++t) {
        const int r = out.triangle_region[t];
        const double a = triangle_area(mesh, t);
        out.region_area[r] += a;
        out.region_centroid[r] += a * triangle_centroid(mesh, t);
        ++out.region_triangle_count[r];
    }
    for (int r = 0; r < next; ++r)
        if (out.region_area[r] > 0) out.region_centroid[r] /= out.region_area[r];

    // Loops that separate nothing.
    std::unordered_map<uint64_t, std::array<int, 2>> edge_sides;
    for (int t = 0; t < nt; ++t)
        for (int k = 0; k < 3; ++k) {
            const uint64_t key = edge_key(mesh.triangles[t][k], mesh.triangles[t][(k + 1) % 3]);
            if (!cut.count(key)) continue;
            auto [it, fresh] = edge_sides.emplace(key, std::array<int, 2>{out.triangle_region[t], -1});
            if (!fresh) it->second[1] = out.triangle_region[t];
        }
    for (size_t l = 0; l < loops.size(); ++l) {
        const auto& loop = loops[l];
        bool separates = false;
        for (size_t i = 0; i < loop.size() && !separates; ++i) {
            const auto it = edge_sides.find(edge_key(loop[i], loop[(i + 1) % loop.size()]));
            separates = it != edge_sides.end() && it->second[1] >= 0 && it->second[0] != it->second[1];
        }
        if (!separates)
            report.warn("labels_out_loop_not_separating",
                        "boundary loop separates no two pieces of the surface (it is open, or a "
                        "sliver next to it was merged)", "loop " + std::to_string(l));
    }
    report.add_counter("labels_out.merged", merged);
    report.set_counter("labels_out.regions", next);
    return out;
}

std::vector<int> label_cut_regions(const SurfaceCut& cut, const RegionLabelChooser& choose) {
    std::vector<int> region_labels(cut.region_count());
    for (int r = 0; r < cut.region_count(); ++r) region_labels[r] = choose(r, cut);
    return label_cut_regions(cut, region_labels);
}

std::vector<int> label_cut_regions(const SurfaceCut& cut, const std::vector<int>& region_labels) {
    ST_ASSERT(static_cast<int>(region_labels.size()) == cut.region_count(),
              "one label per cut region expected");
    std::vector<int> labels(cut.triangle_region.size());
    for (size_t t = 0; t < labels.size(); ++t) labels[t] = region_labels[cut.triangle_region[t]];
    return labels;
}

TargetLabels label_target(const Mesh& mesh, const MeshTopology& topo,
                          const std::vector<std::vector<int>>& seed_loops,
                          const RegionLabelChooser& choose, const LabelsOutOptions& options,
                          Report& report) {
    std::vector<std::vector<int>> loops;
    for (size_t i = 0; i < seed_loops.size(); ++i) {
        std::vector<int> loop = snap_loop(mesh, topo, seed_loops[i], static_cast<int>(i), report);
        if (!loop.empty()) loops.push_back(std::move(loop));
    }
    const SurfaceCut cut = cut_surface(mesh, topo, loops, options, report);
    TargetLabels out;
    out.triangle_labels = label_cut_regions(cut, choose);
    out.polygon_labels = polygon_labels_from_triangles(mesh, out.triangle_labels);
    return out;
}

}  // namespace segtransfer
