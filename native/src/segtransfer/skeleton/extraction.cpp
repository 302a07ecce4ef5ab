#include "segtransfer/core/errors.h"
#include "segtransfer/skeleton/contraction.h"
#include "segtransfer/skeleton/skeleton.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <string>

namespace segtransfer {

namespace {

// The curve graph while it is being cleaned: nodes can die (merged into another node).
struct Work {
    CurveGraph g;
    std::vector<char> alive;
    const std::vector<Vec3>* shrunk = nullptr;
    const SurfaceFunctions* f = nullptr;

    int size() const { return static_cast<int>(g.position.size()); }
    int degree(int a) const { return static_cast<int>(g.adjacent[a].size()); }

    void unlink(int a, int b) {
        auto& na = g.adjacent[a];
        na.erase(std::remove(na.begin(), na.end(), b), na.end());
        auto& nb = g.adjacent[b];
        nb.erase(std::remove(nb.begin(), nb.end(), a), nb.end());
    }
    void link(int a, int b) {
        if (a == b) return;
        auto& na = g.adjacent[a];
        if (std::find(na.begin(), na.end(), b) != na.end()) return;
        na.push_back(b);
        g.adjacent[b].push_back(a);
    }
    // a's vertices go to b; a's edges are re-pointed to b; a dies.
    void merge_into(int a, int b) {
        ST_ASSERT(a != b && alive[a] && alive[b], "merge of two distinct live nodes");
        auto& ob = g.owned[b];
        ob.insert(ob.end(), g.owned[a].begin(), g.owned[a].end());
        g.owned[a].clear();
        const std::vector<int> na = g.adjacent[a];
        for (int c : na) {
            unlink(a, c);
            if (c != b) link(b, c);
        }
        alive[a] = 0;
    }
    void recentre(int a) {
        Vec3 s = Vec3::Zero();
        for (int v : g.owned[a]) s += (*shrunk)[v];
        if (!g.owned[a].empty()) g.position[a] = s / static_cast<double>(g.owned[a].size());
    }
    double radius(int a) const {
        double s = 0.0;
        for (int v : g.owned[a]) s += f->local_radius(v);
        return g.owned[a].empty() ? 0.0 : s / static_cast<double>(g.owned[a].size());
    }
};

// Chains between nodes of degree != 2 (and whole cycles of degree-2 nodes). Each edge is in
// exactly one chain; a node without edges is a chain of one node.
std::vector<std::vector<int>> build_chains(const Work& w) {
    const int n = w.size();
    std::vector<std::vector<int>> chains;
    // Edge use marks per (node, slot).
    std::vector<std::vector<char>> used(n);
    for (int a = 0; a < n; ++a) used[a].assign(w.g.adjacent[a].size(), 0);
    auto slot = [&](int a, int b) {
        const auto& na = w.g.adjacent[a];
        return static_cast<int>(std::find(na.begin(), na.end(), b) - na.begin());
    };
    auto walk = [&](int start, int first_slot) {
        std::vector<int> chain{start};
        int prev = start, cur = w.g.adjacent[start][first_slot];
        used[start][first_slot] = 1;
        used[cur][slot(cur, prev)] = 1;
        chain.push_back(cur);
        while (w.degree(cur) == 2 && cur != start) {
            const int s = w.g.adjacent[cur][0] == prev ? 1 : 0;
            if (used[cur][s]) break;
            const int next = w.g.adjacent[cur][s];
            used[cur][s] = 1;
            used[next][slot(next, cur)] = 1;
            prev = cur;
            cur = next;
            chain.push_back(cur);
        }
        return chain;
    };
    for (int a = 0; a < n; ++a) {
        if (!w.alive[a] || w.degree(a) == 2) continue;
        if (w.degree(a) == 0) {
            chains.push_back({a});
            continue;
        }
        for (int s = 0; s < w.degree(a); ++s)
            if (!used[a][s]) chains.push_back(walk(a, s));
    }
    for (int a = 0; a < n; ++a)  // cycles with no end: start anywhere
        if (w.alive[a] && w.degree(a) == 2 && !used[a][0]) chains.push_back(walk(a, 0));
    return chains;
}

double chain_length(const Work& w, const std::vector<int>& c) {
    double s = 0.0;
    for (size_t i = 1; i < c.size(); ++i) s += (w.g.position[c[i]] - w.g.position[c[i - 1]]).norm();
    return s;
}

// Genus of each mesh component, (2 - chi - boundary loops) / 2.
std::vector<int> component_genus(const Mesh& mesh, const MeshTopology& topo) {
    const int nc = topo.component_count;
    std::vector<long> v(nc, 0), e(nc, 0), f(nc, 0);
    for (int x = 0; x < mesh.vertex_count(); ++x) ++v[topo.vertex_component[x]];
    for (const auto& ed : topo.edges) ++e[topo.vertex_component[ed[0]]];
    for (const auto& t : mesh.triangles) ++f[topo.vertex_component[t[0]]];
    // Boundary loops: components of the graph of boundary edges.
    std::vector<int> parent(mesh.vertex_count());
    std::iota(parent.begin(), parent.end(), 0);
    auto find = [&](int x) {
        while (parent[x] != x) x = parent[x] = parent[parent[x]];
        return x;
    };
    std::vector<char> on_boundary(mesh.vertex_count(), 0);
    for (int t = 0; t < mesh.triangle_count(); ++t)
        for (int i = 0; i < 3; ++i)
            if (topo.triangle_neighbors[t][i] < 0) {
                const int a = mesh.triangles[t][i], b = mesh.triangles[t][(i + 1) % 3];
                on_boundary[a] = on_boundary[b] = 1;
                parent[find(a)] = find(b);
            }
    std::vector<long> loops(nc, 0);
    for (int x = 0; x < mesh.vertex_count(); ++x)
        if (on_boundary[x] && find(x) == x) ++loops[topo.vertex_component[x]];
    std::vector<int> genus(nc, 0);
    for (int c = 0; c < nc; ++c) {
        const long chi = v[c] - e[c] + f[c];
        genus[c] = static_cast<int>(std::max(0L, (2 - chi - loops[c]) / 2));
    }
    return genus;
}

// Cuts the cycles of the graph that are not handles of the mesh: per component, keeps at most
// `genus` independent cycles, the longest ones, and only those longer than min_perimeter x 2 pi
// x their median radius. Returns the number of edges cut.
int cut_contraction_loops(Work& w, const Mesh& mesh, const MeshTopology& topo,
                          double min_perimeter) {
    const int n = w.size();
    const std::vector<int> genus = component_genus(mesh, topo);
    // Minimum spanning forest by edge length (Kruskal); the other edges close cycles.
    struct Edge {
        double len;
        int a, b;
    };
    std::vector<Edge> edges;
    for (int a = 0; a < n; ++a)
        if (w.alive[a])
            for (int b : w.g.adjacent[a])
                if (a < b) edges.push_back({(w.g.position[a] - w.g.position[b]).norm(), a, b});
    std::sort(edges.begin(), edges.end(), [](const Edge& x, const Edge& y) {
        return x.len < y.len || (x.len == y.len && (x.a < y.a || (x.a == y.a && x.b < y.b)));
    });
    std::vector<int> uf(n);
    std::iota(uf.begin(), uf.end(), 0);
    auto find = [&](int x) {
        while (uf[x] != x) x = uf[x] = uf[uf[x]];
        return x;
    };
    std::vector<std::vector<std::pair<int, double>>> tree(n);
    std::vector<Edge> extra;
    for (const Edge& e : edges) {
        const int ra = find(e.a), rb = find(e.b);
        if (ra != rb) {
            uf[ra] = rb;
            tree[e.a].push_back({e.b, e.len});
            tree[e.b].push_back({e.a, e.len});
        } else {
            extra.push_back(e);
        }
    }
    if (extra.empty()) return 0;
    // Rooted forest: parent, depth, distance from the root.
    std::vector<int> parent(n, -1), depth(n, 0), root_of(n, -1);
    std::vector<double> dist(n, 0.0);
    for (int r = 0; r < n; ++r) {
        if (!w.alive[r] || root_of[r] >= 0) continue;
        std::vector<int> stack{r};
        root_of[r] = r;
        while (!stack.empty()) {
            const int a = stack.back();
            stack.pop_back();
            for (auto [b, len] : tree[a])
                if (root_of[b] < 0) {
                    root_of[b] = r, parent[b] = a, depth[b] = depth[a] + 1, dist[b] = dist[a] + len;
                    stack.push_back(b);
                }
        }
    }
    struct Cycle {
        double length, radius;
        int a, b, component;
    };
    std::vector<Cycle> cycles;
    for (const Edge& e : extra) {
        int x = e.a, y = e.b;
        std::vector<double> radii{w.radius(x), w.radius(y)};
        while (x != y) {
            if (depth[x] < depth[y]) std::swap(x, y);
            x = parent[x];
            radii.push_back(w.radius(x));
        }
        const double length = dist[e.a] + dist[e.b] - 2.0 * dist[x] + e.len;
        std::nth_element(radii.begin(), radii.begin() + radii.size() / 2, radii.end());
        const int component = topo.vertex_component[w.g.owned[e.a].front()];
        cycles.push_back({length, radii[radii.size() / 2], e.a, e.b, component});
    }
    std::sort(cycles.begin(), cycles.end(),
              [](const Cycle& x, const Cycle& y) { return x.length > y.length; });
    std::vector<int> kept(genus.size(), 0);
    int cut = 0;
    for (const Cycle& c : cycles) {
        const bool handle = c.length >= min_perimeter * 2.0 * M_PI * c.radius;
        if (handle && kept[c.component] < genus[c.component]) {
            ++kept[c.component];
            continue;
        }
        w.unlink(c.a, c.b);
        ++cut;
    }
    return cut;
}

// Removes terminal branches that do not reach out of their junction's MSP radius by at least
// prune_protrusion x their own radius (surface detail, contraction forks). Returns branches
// removed; `unfinished` is set when the round limit stopped it.
int prune_branches(Work& w, double protrusion, int rounds, bool& unfinished) {
    int removed = 0;
    unfinished = false;
    for (int round = 0; round < rounds; ++round) {
        const auto chains = build_chains(w);
        // Best candidate per junction: the branch reaching out least (relative to its radius).
        std::vector<std::pair<double, int>> best(w.size(), {std::numeric_limits<double>::infinity(), -1});
        for (int c = 0; c < static_cast<int>(chains.size()); ++c) {
            const auto& ch = chains[c];
            if (ch.size() < 2) continue;
            const int a = ch.front(), b = ch.back();
            int junction;
            if (w.degree(a) == 1 && w.degree(b) >= 3) junction = b;
            else if (w.degree(b) == 1 && w.degree(a) >= 3) junction = a;
            else continue;
            double r = 0.0;
            size_t count = 0;
            for (int x : ch)
                if (x != junction) r += w.radius(x), ++count;
            r /= std::max<size_t>(1, count);
            const double reach = chain_length(w, ch) - w.radius(junction);
            const double score = reach / std::max(r, 1e-300);
            if (score < protrusion && score < best[junction].first) best[junction] = {score, c};
        }
        int this_round = 0;
        for (int j = 0; j < w.size(); ++j) {
            if (best[j].second < 0) continue;
            const auto& ch = chains[best[j].second];
            for (int x : ch)
                if (x != j && w.alive[x]) w.merge_into(x, j);
            ++this_round;
        }
        removed += this_round;
        if (this_round == 0) return removed;
        if (round + 1 == rounds) unfinished = true;
    }
    return removed;
}

// Merges the inner nodes of every chain into groups spanning about `spacing` of arc length.
void resample_chains(Work& w, double spacing) {
    const auto chains = build_chains(w);
    for (const auto& ch : chains) {
        if (ch.size() < 3) continue;
        const bool loop = ch.front() == ch.back();
        const size_t inner_end = ch.size() - 1;  // ch[1 .. inner_end) are the inner nodes
        // Groups of consecutive inner nodes spanning at most `step` of arc length; a loop keeps
        // at least three groups so that it stays a loop.
        auto group = [&](double step) {
            std::vector<std::pair<size_t, size_t>> groups;
            size_t i = 1;
            while (i < inner_end) {
                double arc = 0.0;
                size_t k = i + 1;
                while (k < inner_end) {
                    arc += (w.g.position[ch[k]] - w.g.position[ch[k - 1]]).norm();
                    if (arc > step) break;
                    ++k;
                }
                groups.push_back({i, k});
                i = k;
            }
            return groups;
        };
        auto groups = group(spacing);
        if (loop && groups.size() < 3) {
            if (inner_end - 1 < 3) continue;
            groups = group(chain_length(w, ch) / 4.0);
            if (groups.size() < 3) continue;
        }
        std::vector<int> kept{ch.front()};
        for (const auto& [i, k] : groups) {
            for (size_t m = i + 1; m < k; ++m) w.merge_into(ch[m], ch[i]);
            kept.push_back(ch[i]);
        }
        kept.push_back(ch.back());
        // The merges re-pointed edges onto the group heads; make the chain a clean path.
        for (size_t m = 1; m + 1 < kept.size(); ++m) {
            const int x = kept[m];
            const std::vector<int> nx = w.g.adjacent[x];
            for (int y : nx) w.unlink(x, y);
        }
        for (size_t m = 1; m < kept.size(); ++m) w.link(kept[m - 1], kept[m]);
        for (size_t m = 1; m + 1 < kept.size(); ++m) w.recentre(kept[m]);
    }
}

void smooth_chains(Work& w, int iterations) {
    if (iterations <= 0) return;
    const auto chains = build_chains(w);
    for (const auto& ch : chains) {
        if (ch.size() < 3) continue;
        std::vector<Vec3> p(ch.size());
        for (int it = 0; it < iterations; ++it) {
            for (size_t i = 0; i < ch.size(); ++i) p[i] = w.g.position[ch[i]];
            for (size_t i = 1; i + 1 < ch.size(); ++i)
                w.g.position[ch[i]] = 0.5 * p[i] + 0.25 * (p[i - 1] + p[i + 1]);
        }
    }
}

Skeleton finish(const Work& w, int vertex_count) {
    Skeleton s;
    std::vector<int> index(w.size(), -1);
    for (int a = 0; a < w.size(); ++a)
        if (w.alive[a]) {
            index[a] = s.node_count();
            SkeletonNode node;
            node.position = w.g.position[a];
            node.radius = w.radius(a);
            node.vertices = w.g.owned[a];
            std::sort(node.vertices.begin(), node.vertices.end());
            s.nodes.push_back(std::move(node));
        }
    s.node_neighbors.resize(s.nodes.size());
    for (int a = 0; a < w.size(); ++a)
        if (w.alive[a]) {
            auto& nb = s.node_neighbors[index[a]];
            for (int b : w.g.adjacent[a]) nb.push_back(index[b]);
            std::sort(nb.begin(), nb.end());
        }
    s.vertex_node.assign(vertex_count, -1);
    for (int n = 0; n < s.node_count(); ++n)
        for (int v : s.nodes[n].vertices) s.vertex_node[v] = n;
    for (const auto& ch : build_chains(w)) {
        SkeletonLink link;
        for (int a : ch) link.nodes.push_back(index[a]);
        s.links.push_back(std::move(link));
    }
    return s;
}

}  // namespace

Skeleton extract_skeleton(const Mesh& mesh, const SurfaceFunctions& f, const SkeletonOptions& options,
                          const Progress& progress, Report& report) {
    const int nv = mesh.vertex_count();
    if (nv == 0 || mesh.triangle_count() == 0) throw InputError("skeleton: the mesh has no triangles");
    if (static_cast<int>(f.msp.size()) != nv || static_cast<int>(f.normals.size()) != nv ||
        static_cast<int>(f.msp_inscribed.size()) != nv ||
        f.topology.vertex_component.size() != static_cast<size_t>(nv))
        throw InputError("skeleton: the surface functions were computed on another mesh (" +
                         std::to_string(f.msp.size()) + " values for " + std::to_string(nv) +
                         " vertices)");
    if (!(options.node_spacing > 0.0)) throw InputError("option 'skeleton.node_spacing' must be positive");
    if (options.prune_rounds < 0 || options.link_smoothing_iterations < 0 ||
        options.shrink_smoothing_iterations < 0)
        throw InputError("skeleton: iteration counts must not be negative");

    Work w;
    std::vector<Vec3> shrunk;
    {
        StageTimer timer(report, "skeleton.shrink");
        shrunk = shrink_by_msp(mesh, f, options.shrink_smoothing_iterations);
    }
    progress.report(0.2, "skeleton: contraction");
    {
        StageTimer timer(report, "skeleton.contract");
        w.g = contract_to_curve(mesh, shrunk, options.shape_weight, options.sampling_weight, progress, report);
    }
    progress.check();
    progress.report(0.7, "skeleton: links");
    Skeleton s;
    {
        StageTimer timer(report, "skeleton.links");
        w.alive.assign(w.size(), 1);
        w.shrunk = &shrunk;
        w.f = &f;
        for (int a = 0; a < w.size(); ++a) w.recentre(a);
        const int cut = cut_contraction_loops(w, mesh, f.topology, options.loop_min_perimeter);
        report.set_counter("skeleton.loops_cut", cut);
        // Spacing first at the contraction's own density, then pruning, then the final spacing.
        bool unfinished = false;
        const int pruned = prune_branches(w, options.prune_protrusion, options.prune_rounds, unfinished);
        report.set_counter("skeleton.branches_pruned", pruned);
        if (unfinished)
            report.warn("skeleton_prune_bound",
                        "pruning stopped after " + std::to_string(options.prune_rounds) +
                            " rounds with short branches left",
                        "skeleton");
        resample_chains(w, options.node_spacing * f.topology.bbox_diagonal);
        smooth_chains(w, options.link_smoothing_iterations);
        s = finish(w, nv);
    }
    int junctions = 0, terminals = 0;
    for (int n = 0; n < s.node_count(); ++n) {
        junctions += s.is_junction(n);
        terminals += s.is_terminal(n);
    }
    report.set_counter("skeleton.nodes", s.node_count());
    report.set_counter("skeleton.links", static_cast<double>(s.links.size()));
    report.set_counter("skeleton.junctions", junctions);
    report.set_counter("skeleton.terminals", terminals);
    report.set_counter("skeleton.loops", s.loop_count());
    const int pieces = s.component_count();
    if (pieces != f.topology.component_count)
        report.warn("skeleton_components",
                    "the skeleton has " + std::to_string(pieces) + " pieces for " +
                        std::to_string(f.topology.component_count) + " mesh components",
                    "skeleton");
    progress.report(1.0, "skeleton done");
    return s;
}

}  // namespace segtransfer
