#include "segtransfer/analysis/canonical_order.h"
#include "segtransfer/core/errors.h"
#include "segtransfer/skeleton/contraction.h"
#include "segtransfer/skeleton/skeleton.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <queue>
#include <string>

namespace segtransfer {

namespace {

// The curve graph while it is being cleaned: nodes can die (merged into another node).
struct Work {
    CurveGraph g;
    std::vector<char> alive;
    const std::vector<Vec3>* shrunk = nullptr;
    const SurfaceFunctions* f = nullptr;
    const Mesh* mesh = nullptr;
    //! Each node's vertices before SkeletonOptions::spread_ownership (empty without it).
    std::vector<std::vector<int>> collapsed;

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
    //! The vertices that collapsed into node a (its owned ones before any spread).
    const std::vector<int>& collapsed_of(int a) const {
        return a < static_cast<int>(collapsed.size()) ? collapsed[a] : g.owned[a];
    }
    //! Of `first` and `others`, the node nearest to point p (the first of equals; `first` when
    //! no other is strictly nearer).
    int nearest_node(const Vec3& p, int first, const std::vector<int>& others) const {
        int best = first;
        double best_d = (g.position[first] - p).squaredNorm();
        for (int x : others) {
            const double d = (g.position[x] - p).squaredNorm();
            if (d < best_d) best_d = d, best = x;
        }
        return best;
    }
    double radius(int a) const {
        double s = 0.0;
        for (int v : collapsed_of(a)) s += f->local_radius(v);
        return collapsed_of(a).empty() ? 0.0 : s / static_cast<double>(collapsed_of(a).size());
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

// Removes terminal branches whose surface does not reach out of their junction's ball (its
// MSP radius) by at least prune_protrusion x the branch's own radius: bumps, contraction forks
// at blunt ends. The reach is measured on the mesh vertices the branch owns (the farthest from
// the junction), so a round extremity (a head) is kept even when its skeleton is short. Returns
// branches removed; `unfinished` is set when the round limit stopped it.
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
            const Vec3& centre = w.g.position[junction];
            double r = 0.0, far = 0.0;
            size_t count = 0;
            for (int x : ch) {
                if (x == junction) continue;
                r += w.radius(x), ++count;
                for (int v : w.g.owned[x]) far = std::max(far, (w.mesh->positions[v] - centre).norm());
            }
            r /= std::max<size_t>(1, count);
            const double reach = far - w.radius(junction);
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

// True when chain `ch` lies on a cycle of the graph: its ends stay connected without it.
bool chain_on_cycle(const Work& w, const std::vector<int>& ch) {
    std::vector<char> seen(w.size(), 0);
    for (int x : ch) seen[x] = 1;  // the chain itself is not walked
    std::vector<int> stack{ch.front()};
    while (!stack.empty()) {
        const int a = stack.back();
        stack.pop_back();
        for (int b : w.g.adjacent[a]) {
            if (b == ch.back() && !(a == ch.front() && ch.size() == 2)) return true;
            if (!seen[b]) seen[b] = 1, stack.push_back(b);
        }
    }
    return false;
}

// Of `chains`, the one joining two distinct junctions that is shortest relative to the larger of
// their radii, if that ratio is below `factor` and the chain is on no cycle (a loop's shape is
// kept as the mesh's handle made it); -1 when there is none.
int closest_junction_chain(const Work& w, const std::vector<std::vector<int>>& chains, double factor) {
    double best = factor;
    int best_chain = -1;
    for (int c = 0; c < static_cast<int>(chains.size()); ++c) {
        const auto& ch = chains[c];
        const int a = ch.front(), b = ch.back();
        if (ch.size() < 2 || a == b || w.degree(a) < 3 || w.degree(b) < 3) continue;
        const double r = std::max(w.radius(a), w.radius(b));
        if (r <= 0.0) continue;
        double length = 0.0;
        for (size_t i = 1; i < ch.size(); ++i) length += (w.g.position[ch[i]] - w.g.position[ch[i - 1]]).norm();
        if (length / r < best && !chain_on_cycle(w, ch)) best = length / r, best_chain = c;
    }
    return best_chain;
}

// Merges two junctions joined by a chain shorter than `factor` x the larger of their radii into
// one node (with the chain's inner nodes), re-centred on all their vertices: the two stand for
// one branching point that the contraction split (the ears of a head leaving it a little apart,
// a hip). The shortest such chain (relative to the radius) goes first; at most `rounds` merges.
// Returns the number of merges; `unfinished` is set when the bound stopped it.
int merge_close_junctions(Work& w, double factor, int rounds, bool& unfinished) {
    unfinished = false;
    int merged = 0;
    for (;;) {
        const auto chains = build_chains(w);
        const int c = closest_junction_chain(w, chains, factor);
        if (c < 0) return merged;
        if (merged == rounds) {
            unfinished = true;
            return merged;
        }
        const auto& ch = chains[c];
        for (size_t i = 1; i < ch.size(); ++i)
            if (w.alive[ch[i]] && ch[i] != ch.front()) w.merge_into(ch[i], ch.front());
        w.recentre(ch.front());
        ++merged;
    }
}

// Prominent extremities of the surface: vertices whose AGD is the largest within geodesic
// distance `radius` (edge paths). Strict ring maxima are the candidates.
std::vector<int> agd_extremities(const Mesh& mesh, const SurfaceFunctions& f, double radius) {
    const MeshTopology& topo = f.topology;
    const int nv = mesh.vertex_count();
    std::vector<int> out;
    std::vector<double> dist(nv, std::numeric_limits<double>::infinity());
    std::vector<int> touched;
    for (int v = 0; v < nv; ++v) {
        bool ring_max = topo.vertex_degree(v) > 0;
        for (int k = topo.vertex_neighbor_start[v]; k < topo.vertex_neighbor_start[v + 1] && ring_max; ++k)
            ring_max = f.agd_raw[topo.vertex_neighbors[k]] < f.agd_raw[v];
        if (!ring_max) continue;
        // Bounded Dijkstra: any vertex within `radius` with a larger AGD rejects v.
        using Item = std::pair<double, int>;
        std::priority_queue<Item, std::vector<Item>, std::greater<Item>> heap;
        dist[v] = 0.0;
        touched.assign(1, v);
        heap.push({0.0, v});
        bool is_max = true;
        while (!heap.empty() && is_max) {
            const auto [d, a] = heap.top();
            heap.pop();
            if (d > dist[a]) continue;
            if (f.agd_raw[a] > f.agd_raw[v]) is_max = false;
            for (int k = topo.vertex_neighbor_start[a]; k < topo.vertex_neighbor_start[a + 1]; ++k) {
                const int b = topo.vertex_neighbors[k];
                const double nd = d + (mesh.positions[a] - mesh.positions[b]).norm();
                if (nd < dist[b] && nd <= radius) {
                    if (!std::isfinite(dist[b])) touched.push_back(b);
                    dist[b] = nd;
                    heap.push({nd, b});
                }
            }
        }
        for (int t : touched) dist[t] = std::numeric_limits<double>::infinity();
        if (is_max) out.push_back(v);
    }
    return out;
}

// True when a chain from node n (through nodes of degree 2) ends at a terminal within `reach` x
// its radius of `tip`: a terminal added there would only fork that branch's end in two (a blunt
// end whose extremity vertex the node before the tip owns).
bool terminal_near(const Work& w, int n, const Vec3& tip, double reach) {
    for (int next : w.g.adjacent[n]) {
        int prev = n, cur = next;
        while (w.degree(cur) == 2 && cur != n) {
            const auto& adj = w.g.adjacent[cur];
            const int after = adj[0] == prev ? adj[1] : adj[0];
            prev = cur, cur = after;
        }
        if (w.degree(cur) == 1 && (tip - w.g.position[cur]).norm() < reach * w.radius(cur))
            return true;
    }
    return false;
}

// Gives every prominent extremity a terminal: where the node owning the extremity vertex is not
// a terminal, the vertex lies farther than `reach` x the node's radius from it, and no branch
// through the node already ends within `reach` x its radius of the new tip (terminal_near), a
// terminal node is added inside the surface at the extremity (one local radius deep) and takes
// the node's vertices that are nearer to it. Returns the number of terminals added.
int complete_extremities(Work& w, const Mesh& mesh, const SurfaceFunctions& f, double reach) {
    double area = 0.0;
    for (double a : f.vertex_areas) area += a;
    const std::vector<int> tips = agd_extremities(mesh, f, 0.15 * std::sqrt(area));
    std::vector<int> owner(mesh.vertex_count(), -1);
    for (int a = 0; a < w.size(); ++a)
        if (w.alive[a])
            for (int v : w.g.owned[a]) owner[v] = a;
    int added = 0;
    for (int e : tips) {
        const int n = owner[e];
        if (n < 0 || w.degree(n) == 1) continue;
        const Vec3& pe = mesh.positions[e];
        const Vec3 d = pe - w.g.position[n];
        const double len = d.norm();
        const double rn = w.radius(n);
        if (!(len > reach * rn) || !(len > 0.0)) continue;
        const double depth = std::min(f.local_radius(e), 0.5 * len);
        const Vec3 tip = pe - depth * d / len;
        if (terminal_near(w, n, tip, reach)) continue;
        w.g.position.push_back(tip);
        w.g.owned.emplace_back();
        w.g.adjacent.emplace_back();
        w.alive.push_back(1);
        const int t = w.size() - 1;
        std::vector<int> keep;
        for (int v : w.g.owned[n]) {
            const Vec3& pv = mesh.positions[v];
            if ((pv - tip).squaredNorm() < (pv - w.g.position[n]).squaredNorm()) {
                w.g.owned[t].push_back(v);
                owner[v] = t;
            } else {
                keep.push_back(v);
            }
        }
        w.g.owned[n] = std::move(keep);
        if (w.g.owned[t].empty() || w.g.owned[n].empty()) {  // nothing to stand for: undo
            for (int v : w.g.owned[t]) w.g.owned[n].push_back(v), owner[v] = n;
            w.g.owned[t].clear();
            w.alive[t] = 0;
            continue;
        }
        w.link(n, t);
        ++added;
    }
    return added;
}

// Rebuilds every chain with nodes about `spacing` apart along its polyline (the ends stay) and
// gives each mesh vertex of the chain's inner nodes to the new node nearest to its shrunk point;
// the vertices of an end node may move to the nearest of the first nodes of its chains. This
// makes the node density independent of how the contraction happened to end.
void resample_chains(Work& w, double spacing, int hand_over, bool terminals_hand_over) {
    const auto chains = build_chains(w);
    const std::vector<Vec3>& q = *w.shrunk;
    std::vector<std::vector<int>> rebuilt;
    for (const auto& ch : chains) {
        if (ch.size() < 2) continue;
        std::vector<Vec3> poly;
        std::vector<double> arc{0.0};
        for (int x : ch) poly.push_back(w.g.position[x]);
        for (size_t i = 1; i < poly.size(); ++i) arc.push_back(arc.back() + (poly[i] - poly[i - 1]).norm());
        const double total = arc.back();
        const bool loop = ch.front() == ch.back();
        int pieces = std::max(1, static_cast<int>(std::lround(total / spacing)));
        if (loop) pieces = std::max(pieces, 3);
        std::vector<int> pool;
        for (size_t i = 1; i + 1 < ch.size(); ++i) {
            const int x = ch[i];
            pool.insert(pool.end(), w.g.owned[x].begin(), w.g.owned[x].end());
            w.g.owned[x].clear();
            const std::vector<int> nx = w.g.adjacent[x];
            for (int y : nx) w.unlink(x, y);
            w.alive[x] = 0;
        }
        if (ch.size() == 2) w.unlink(ch.front(), ch.back());
        std::vector<int> nodes{ch.front()};
        size_t seg = 0;
        for (int k = 1; k < pieces; ++k) {
            const double t = total * k / pieces;
            while (seg + 2 < arc.size() && arc[seg + 1] < t) ++seg;
            const double len = arc[seg + 1] - arc[seg];
            const double u = len > 0.0 ? (t - arc[seg]) / len : 0.0;
            w.g.position.push_back(poly[seg] + u * (poly[seg + 1] - poly[seg]));
            w.g.owned.emplace_back();
            w.g.adjacent.emplace_back();
            w.alive.push_back(1);
            nodes.push_back(w.size() - 1);
        }
        nodes.push_back(ch.back());
        for (size_t i = 1; i < nodes.size(); ++i) w.link(nodes[i - 1], nodes[i]);
        // Nearest node of the new chain for every pooled vertex.
        for (int v : pool) w.g.owned[w.nearest_node(q[v], nodes.front(), nodes)].push_back(v);
        rebuilt.push_back(std::move(nodes));
    }
    // End nodes may hand vertices to the first few nodes of their chains.
    std::vector<std::vector<int>> near(w.size());
    for (const auto& nodes : rebuilt) {
        // hand_over 0: every inner node of the chain (the other end keeps its own)
        const size_t whole = nodes.size() > 2 ? nodes.size() - 2 : nodes.size() - 1;
        const size_t reach = hand_over > 0 ? std::min<size_t>(hand_over, nodes.size() - 1) : whole;
        for (size_t i = 1; i <= reach; ++i) near[nodes.front()].push_back(nodes[i]);
        for (size_t i = 1; i <= reach; ++i) near[nodes.back()].push_back(nodes[nodes.size() - 1 - i]);
    }
    for (int e = 0; e < static_cast<int>(near.size()); ++e) {
        // Terminals keep theirs: the tip vertices are what a terminal stands for.
        if (near[e].empty() || !w.alive[e] || (w.degree(e) == 1 && !terminals_hand_over)) continue;
        std::vector<int> keep;
        for (int v : w.g.owned[e]) {
            const int best = w.nearest_node(q[v], e, near[e]);
            if (best == e) keep.push_back(v);
            else w.g.owned[best].push_back(v);
        }
        if (keep.empty() && !w.g.owned[e].empty()) {  // a junction keeps at least one vertex
            const int v = w.g.owned[e].front();
            for (int x : near[e]) {
                auto& o = w.g.owned[x];
                auto it = std::find(o.begin(), o.end(), v);
                if (it != o.end()) {
                    o.erase(it);
                    break;
                }
            }
            keep.push_back(v);
        }
        w.g.owned[e] = std::move(keep);
    }
}

// SkeletonOptions::spread_ownership: every vertex goes to the nearest (by shrunk point) of its
// node and the nodes of the links through that node, terminals excepted (a terminal takes no
// other node's vertices); a node that owned vertices keeps its nearest one. What the hand-over left is kept in w.collapsed, for the radii and
// Skeleton::collapsed.
void spread_ownership(Work& w) {
    const std::vector<Vec3>& q = *w.shrunk;
    w.collapsed = w.g.owned;
    std::vector<std::vector<int>> near(w.size());
    for (const auto& ch : build_chains(w))
        for (int x : ch)
            for (int y : ch)
                if (w.degree(y) != 1 || y == x) near[x].push_back(y);  // a terminal takes none
    std::vector<std::vector<int>> owned(w.size());
    for (int a = 0; a < w.size(); ++a) {
        if (!w.alive[a] || w.collapsed[a].empty()) continue;
        int kept = -1;  // the vertex nearest to a, which a keeps in any case
        double kept_d = std::numeric_limits<double>::infinity();
        for (int v : w.collapsed[a]) {
            const double da = (w.g.position[a] - q[v]).squaredNorm();
            if (da < kept_d) kept_d = da, kept = v;
        }
        for (int v : w.collapsed[a]) owned[v == kept ? a : w.nearest_node(q[v], a, near[a])].push_back(v);
    }
    w.g.owned = std::move(owned);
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
    // Radius: from the vertices that collapsed into the node; a node without any takes its
    // neighbours' mean.
    std::vector<double> radius(w.size(), -1.0);
    for (int a = 0; a < w.size(); ++a)
        if (w.alive[a] && !w.collapsed_of(a).empty()) radius[a] = w.radius(a);
    for (int pass = 0; pass < w.size(); ++pass) {
        bool missing = false;
        std::vector<double> next = radius;
        for (int a = 0; a < w.size(); ++a) {
            if (!w.alive[a] || radius[a] >= 0.0) continue;
            double sum = 0.0;
            int count = 0;
            for (int b : w.g.adjacent[a])
                if (radius[b] >= 0.0) sum += radius[b], ++count;
            if (count > 0) next[a] = sum / count;
            else missing = true;
        }
        radius.swap(next);
        if (!missing) break;
    }
    std::vector<int> index(w.size(), -1);
    for (int a = 0; a < w.size(); ++a)
        if (w.alive[a]) {
            index[a] = s.node_count();
            SkeletonNode node;
            node.position = w.g.position[a];
            node.radius = std::max(0.0, radius[a]);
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
    if (!w.collapsed.empty()) {
        s.collapse_node.assign(vertex_count, -1);
        for (int a = 0; a < w.size(); ++a)
            if (index[a] >= 0) {
                s.collapsed.push_back(w.collapsed[a]);
                std::sort(s.collapsed.back().begin(), s.collapsed.back().end());
                for (int v : w.collapsed[a]) s.collapse_node[v] = index[a];
            }
    }
    for (const auto& ch : build_chains(w)) {
        SkeletonLink link;
        for (int a : ch) link.nodes.push_back(index[a]);
        s.links.push_back(std::move(link));
    }
    return s;
}

// The skeleton of `mesh` as it is numbered (the contraction's order and its ties, the node
// numbering and every sum follow the vertex order).
// `contracted`: contract_surface(mesh, f, options) computed beforehand (else it is computed here).
Skeleton extract_in_order(const Mesh& mesh, const SurfaceFunctions& f, const SkeletonOptions& options,
                          const Progress& progress, Report& report, Contraction* contracted) {
    const int nv = mesh.vertex_count();
    Work w;
    Contraction computed;
    if (!contracted) {
        progress.report(0.2, "skeleton: contraction");
        computed = contract_surface(mesh, f, options, progress, report);
        contracted = &computed;
    }
    const std::vector<Vec3>& shrunk = contracted->shrunk;
    w.g = std::move(contracted->graph);
    progress.check();
    progress.report(0.7, "skeleton: links");
    Skeleton s;
    {
        StageTimer timer(report, "skeleton.links");
        w.alive.assign(w.size(), 1);
        w.shrunk = &shrunk;
        w.f = &f;
        w.mesh = &mesh;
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
        if (options.junction_merge > 0.0) {
            bool bound = false;
            const int merged = merge_close_junctions(w, options.junction_merge, options.junction_merge_rounds, bound);
            report.set_counter("skeleton.junctions_merged", merged);
            if (bound)
                report.warn("skeleton_merge_bound",
                            "merging close junctions stopped after " +
                                std::to_string(options.junction_merge_rounds) + " merges with close junctions left",
                            "skeleton");
        }
        if (options.extremity_reach > 0.0) {
            const int added = complete_extremities(w, mesh, f, options.extremity_reach);
            report.set_counter("skeleton.extremity_terminals_added", added);
        }
        resample_chains(w, options.node_spacing * f.topology.bbox_diagonal, options.hand_over,
                        options.terminals_hand_over);
        smooth_chains(w, options.link_smoothing_iterations);
        if (options.spread_ownership) spread_ownership(w);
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

void check_skeleton_options(const Mesh& mesh, const SkeletonOptions& options) {
    if (mesh.vertex_count() == 0 || mesh.triangle_count() == 0)
        throw InputError("skeleton: the mesh has no triangles");
    if (!(options.node_spacing > 0.0)) throw InputError("option 'skeleton.node_spacing' must be positive");
    if (!(options.junction_merge >= 0.0)) throw InputError("option 'skeleton.junction_merge' must not be negative");
    if (options.prune_rounds < 0 || options.link_smoothing_iterations < 0 ||
        options.shrink_smoothing_iterations < 0 || options.junction_merge_rounds < 0)
        throw InputError("skeleton: iteration counts must not be negative");
}

// extract_skeleton; `contracted` as for extract_in_order, of the mesh in the numbering the
// functions were computed in (the canonical one when f.canonical).
Skeleton extract(const Mesh& mesh, const SurfaceFunctions& f, const SkeletonOptions& options,
                 const Progress& progress, Report& report, Contraction* contracted) {
    const int nv = mesh.vertex_count();
    check_skeleton_options(mesh, options);
    if (static_cast<int>(f.msp.size()) != nv || static_cast<int>(f.normals.size()) != nv ||
        static_cast<int>(f.msp_inscribed.size()) != nv ||
        f.topology.vertex_component.size() != static_cast<size_t>(nv))
        throw InputError("skeleton: the surface functions were computed on another mesh (" +
                         std::to_string(f.msp.size()) + " values for " + std::to_string(nv) +
                         " vertices)");
    // With functions from the canonical numbering (AnalysisOptions::canonical_order) the
    // skeleton is extracted on it too, so the collapse order, its ties and the node numbering
    // follow the geometry; the nodes' vertices are then put back in the mesh's numbering.
    // The analysis keeps that numbering (f.working; null when it is the mesh's own).
    if (!f.working) return extract_in_order(mesh, f, options, progress, report, contracted);
    const CanonicalWorking& w = *f.working;
    const CanonicalOrder& order = w.order;
    const SurfaceFunctions g = renumber_functions(f, order, true, w.mesh, &w.topology);
    Skeleton s = extract_in_order(w.mesh, g, options, progress, report, contracted);
    auto to_mesh_numbers = [&](std::vector<int>& vertices) {
        for (int& v : vertices) v = order.vertex[v];
        std::sort(vertices.begin(), vertices.end());
    };
    for (SkeletonNode& node : s.nodes) to_mesh_numbers(node.vertices);
    for (std::vector<int>& c : s.collapsed) to_mesh_numbers(c);
    s.vertex_node = to_mesh_order(s.vertex_node, order);
    if (!s.collapse_node.empty()) s.collapse_node = to_mesh_order(s.collapse_node, order);
    return s;
}

}  // namespace

Skeleton extract_skeleton(const Mesh& mesh, const SurfaceFunctions& f, const SkeletonOptions& options,
                          const Progress& progress, Report& report) {
    return extract(mesh, f, options, progress, report, nullptr);
}

SurfaceSkeleton analyse_and_extract(const Mesh& mesh, const AnalysisOptions& analysis,
                                    const SkeletonOptions& options, const Progress& progress,
                                    Report& report, const SurfaceFunctions* earlier) {
    StageTimer total(report, "analysis_and_skeleton");
    check_skeleton_options(mesh, options);
    // The contraction, on the mesh in the analysis' numbering, while the analysis goes on; its
    // report is kept apart (a Report is not thread-safe) and merged afterwards.
    Report contraction_report;
    Contraction contraction;
    bool contracted = false;
    SurfaceSkeleton out;
    out.functions = analyse_surface(
        mesh, analysis, progress, report, earlier,
        [&](const Mesh& working, const SurfaceFunctions& so_far) {
            contraction = contract_surface(working, so_far, options, progress, contraction_report);
            contracted = true;
        });
    report.merge(contraction_report);
    progress.check();
    out.skeleton = extract(mesh, out.functions, options, progress, report,
                           contracted ? &contraction : nullptr);
    return out;
}

}  // namespace segtransfer
