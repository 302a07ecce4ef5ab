// The skeleton as a graph of key nodes, sub-skeletons, node clustering and the node-pair cost
// (thesis 4.2, eqs. 4.1-4.3).

#include "segtransfer/correspond/internal.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>

namespace segtransfer::correspond_detail {

namespace {

// A sum that does not depend on the order of its terms (so not on the mesh's vertex numbering)
// and needs no sort: each term rounded to a whole number of `unit`s, the units summed as integers.
struct FixedPointSum {
    double unit;
    long long units = 0;
    void add(double x) { units += std::llround(x / unit); }
    double value() const { return static_cast<double>(units) * unit; }
};

}  // namespace

std::vector<int> SkeletonGraph::chain(const HalfLink& h) const {
    std::vector<int> c = s->links[h.link].nodes;
    if (!h.forward) std::reverse(c.begin(), c.end());
    return c;
}

SkeletonGraph build_graph(const Skeleton& s, const SurfaceFunctions& f) {
    SkeletonGraph g;
    g.s = &s;
    const int n = s.node_count();
    const int vertex_count = static_cast<int>(f.agd.size());
    g.node_agd.assign(n, 0.0);
    g.node_msp.assign(n, 0.0);
    std::vector<char> known(n, 0);
    // The means are summed in fixed point (AGD in units of 2^-32, MSP in 2^-32 of the bounding-box
    // diagonal): a renumbered mesh gives the same skeleton, and then the same costs. MSP values
    // beyond 16 diagonals (none on a valid slice) are clamped, which keeps the sums far from
    // overflow.
    const double agd_unit = std::ldexp(1.0, -32);
    const double diagonal = f.topology.bbox_diagonal > 0.0 ? f.topology.bbox_diagonal : 1.0;
    const double msp_unit = std::ldexp(diagonal, -32);
    for (int i = 0; i < n; ++i) {
        FixedPointSum agd{agd_unit}, msp{msp_unit};
        int count = 0;
        for (int v : s.collapsed_of(i)) {
            if (v < 0 || v >= vertex_count || !std::isfinite(f.agd[v])) continue;
            agd.add(std::clamp(f.agd[v], 0.0, 1.0));
            msp.add(std::isfinite(f.msp[v]) ? std::clamp(f.msp[v], 0.0, 16.0 * diagonal) : 0.0);
            ++count;
        }
        if (count > 0) {
            g.node_agd[i] = agd.value() / count;
            g.node_msp[i] = msp.value() / count;
            known[i] = 1;
        }
    }
    // Nodes that own no vertex take the mean of their known neighbours, spreading outwards.
    for (bool changed = true; changed;) {
        changed = false;
        for (int i = 0; i < n; ++i) {
            if (known[i]) continue;
            double agd = 0.0, msp = 0.0;
            int count = 0;
            for (int j : s.node_neighbors[i])
                if (known[j] == 1) agd += g.node_agd[j], msp += g.node_msp[j], ++count;
            if (count > 0) {
                g.node_agd[i] = agd / count;
                g.node_msp[i] = msp / count;
                known[i] = 2;
                changed = true;
            }
        }
        for (auto& k : known)
            if (k == 2) k = 1;
    }

    g.leaving.assign(n, {});
    g.link_length.resize(s.links.size());
    for (int l = 0; l < static_cast<int>(s.links.size()); ++l) {
        g.link_length[l] = s.link_length(l);
        g.total_length += g.link_length[l];
        const auto& nodes = s.links[l].nodes;
        if (nodes.empty()) continue;
        const int a = nodes.front(), b = nodes.back();
        if (nodes.size() < 2) continue;  // an isolated node: a key node with no way out
        g.leaving[a].push_back({l, true, a, b});
        g.leaving[b].push_back({l, false, b, a});
    }
    if (!(g.total_length > 0.0)) g.total_length = 1.0;
    // Mean MSP along the links, to compare volume descriptors of differently sized meshes.
    double msp_sum = 0.0, msp_len = 0.0;
    for (int l = 0; l < static_cast<int>(s.links.size()); ++l) {
        const auto& nodes = s.links[l].nodes;
        for (size_t i = 1; i < nodes.size(); ++i) {
            const double len = (s.nodes[nodes[i]].position - s.nodes[nodes[i - 1]].position).norm();
            msp_sum += 0.5 * len * (g.node_msp[nodes[i]] + g.node_msp[nodes[i - 1]]);
            msp_len += len;
        }
    }
    g.mean_msp = msp_len > 0.0 && msp_sum > 0.0 ? msp_sum / msp_len : 1.0;
    std::vector<char> is_end(n, 0);
    for (const auto& l : s.links)
        if (!l.nodes.empty()) is_end[l.nodes.front()] = is_end[l.nodes.back()] = 1;
    for (int i = 0; i < n; ++i) {
        if (!is_end[i]) continue;
        g.key_nodes.push_back(i);
        if (g.leaving[i].size() >= 3) g.junctions.push_back(i);
    }

    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (const auto& node : s.nodes) {
        lo = lo.cwiseMin(node.position - Vec3::Constant(node.radius));
        hi = hi.cwiseMax(node.position + Vec3::Constant(node.radius));
    }
    g.diagonal = f.topology.bbox_diagonal > 0.0 ? f.topology.bbox_diagonal
                 : n > 0                        ? (hi - lo).norm()
                                                : 1.0;
    if (!(g.diagonal > 0.0)) g.diagonal = 1.0;
    // The area in fixed point too (units of diagonal^2 / 2^40): a renumbered mesh gives the same
    // scale.
    FixedPointSum area_sum{std::ldexp(g.diagonal * g.diagonal, -40)};
    for (double a : f.vertex_areas)
        if (a > 0.0 && a < 1024.0 * g.diagonal * g.diagonal) area_sum.add(a);
    const double area = area_sum.value();
    g.scale = area > 0.0 && std::isfinite(area) ? std::sqrt(area) : g.diagonal;
    return g;
}

namespace {

// The half-links leaving members of `cluster` that `keep(h, member, far end in the cluster)`.
template <class Keep>
std::vector<HalfLink> cluster_links(const SkeletonGraph& g, const std::vector<int>& cluster, Keep keep) {
    std::vector<HalfLink> out;
    for (int c : cluster)
        for (const HalfLink& h : g.leaving[c])
            if (keep(h, c, std::find(cluster.begin(), cluster.end(), h.far) != cluster.end())) out.push_back(h);
    return out;
}

}  // namespace

std::vector<HalfLink> external_links(const SkeletonGraph& g, const std::vector<int>& cluster) {
    return cluster_links(g, cluster, [](const HalfLink& h, int c, bool in) { return !(in && h.far != c); });
}

std::vector<HalfLink> internal_links(const SkeletonGraph& g, const std::vector<int>& cluster) {
    return cluster_links(g, cluster, [](const HalfLink& h, int c, bool in) { return h.forward && in && h.far != c; });
}

namespace {

// Links reachable from h without entering the cluster (h itself included), and the cluster
// half-links found on the way (the loops that share this sub-skeleton).
void sweep(const SkeletonGraph& g, const std::vector<char>& in_cluster, const HalfLink& h,
           std::vector<char>& link_seen, std::vector<int>& links, std::vector<char>& node_seen) {
    links.clear();
    std::vector<int> stack;
    link_seen[h.link] = 1;
    links.push_back(h.link);
    if (!in_cluster[h.far]) {
        node_seen[h.far] = 1;
        stack.push_back(h.far);
    }
    while (!stack.empty()) {
        const int a = stack.back();
        stack.pop_back();
        for (const HalfLink& e : g.leaving[a]) {
            if (!link_seen[e.link]) {
                link_seen[e.link] = 1;
                links.push_back(e.link);
            }
            if (!in_cluster[e.far] && !node_seen[e.far]) {
                node_seen[e.far] = 1;
                stack.push_back(e.far);
            }
        }
    }
}

}  // namespace

std::vector<double> subskeleton_sizes(const SkeletonGraph& g, const std::vector<int>& cluster,
                                      const std::vector<HalfLink>& links) {
    const int n = g.node_count();
    std::vector<char> in_cluster(n, 0);
    for (int c : cluster) in_cluster[c] = 1;
    std::vector<double> sizes(links.size(), 0.0);
    std::vector<int> group(links.size(), -1);
    std::vector<double> group_size;
    std::vector<int> group_members;
    std::vector<int> reached;
    for (size_t i = 0; i < links.size(); ++i) {
        if (group[i] >= 0) continue;
        std::vector<char> link_seen(g.link_length.size(), 0), node_seen(n, 0);
        sweep(g, in_cluster, links[i], link_seen, reached, node_seen);
        double length = 0.0;
        for (int l : reached) length += g.link_length[l];
        const int id = static_cast<int>(group_size.size());
        group_size.push_back(length / g.total_length);
        group_members.push_back(0);
        // Every half-link of the cluster whose link was reached shares this sub-skeleton.
        for (size_t j = i; j < links.size(); ++j)
            if (group[j] < 0 && link_seen[links[j].link]) group[j] = id, ++group_members[id];
    }
    for (size_t i = 0; i < links.size(); ++i)
        sizes[i] = group_size[group[i]] / std::max(1, group_members[group[i]]);
    return sizes;
}

std::vector<HalfLink> Reach::path_to(int n) const {
    std::vector<HalfLink> path;
    while (n >= 0 && via[n].link >= 0) {
        path.push_back(via[n]);
        n = via[n].from;  // distances fall towards the start; cluster nodes have no `via`
    }
    std::reverse(path.begin(), path.end());
    return path;
}

Reach reach_through(const SkeletonGraph& g, const std::vector<int>& cluster, const HalfLink& h,
                    const std::vector<char>& blocked) {
    const int n = g.node_count();
    Reach r;
    r.distance.assign(n, std::numeric_limits<double>::infinity());
    r.via.assign(n, HalfLink{});
    std::vector<char> in_cluster(n, 0);
    for (int c : cluster) in_cluster[c] = 1;
    if (in_cluster[h.far] || blocked[h.far]) return r;
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
    r.distance[h.far] = g.link_length[h.link];
    r.via[h.far] = h;
    queue.push({r.distance[h.far], h.far});
    std::vector<char> done(n, 0);
    while (!queue.empty()) {
        const auto [d, a] = queue.top();
        queue.pop();
        if (done[a]) continue;
        done[a] = 1;
        r.order.push_back(a);
        for (const HalfLink& e : g.leaving[a]) {
            if (in_cluster[e.far] || blocked[e.far]) continue;
            const double nd = d + g.link_length[e.link];
            if (nd < r.distance[e.far]) {
                r.distance[e.far] = nd;
                r.via[e.far] = e;
                queue.push({nd, e.far});
            }
        }
    }
    return r;
}

double struct_cost(std::vector<double> a, std::vector<double> b, double epsilon) {
    if (a.size() < b.size()) std::swap(a, b);  // eq. 4.3 assumes n >= m
    double c = epsilon;
    for (size_t i = 0; i < a.size(); ++i) {
        const double d = i < b.size() ? a[i] - b[i] : a[i];
        c += d * d;
    }
    return c;
}

namespace {

double cluster_agd(const SkeletonGraph& g, const std::vector<int>& cluster) {
    double sum = 0.0, weight = 0.0;
    for (int c : cluster) {
        const double w = std::max<size_t>(1, g.s->collapsed_of(c).size());
        sum += w * g.node_agd[c];
        weight += w;
    }
    return weight > 0.0 ? sum / weight : 0.0;
}

std::vector<double> sorted_sizes(const SkeletonGraph& g, const std::vector<int>& cluster) {
    std::vector<double> sizes = subskeleton_sizes(g, cluster, external_links(g, cluster));
    std::sort(sizes.begin(), sizes.end(), std::greater<>());
    return sizes;
}

}  // namespace

double node_cost(const SkeletonGraph& gs, const std::vector<int>& cs, const SkeletonGraph& gt,
                 const std::vector<int>& ct, double epsilon) {
    const double center = std::abs(cluster_agd(gs, cs) - cluster_agd(gt, ct));  // eq. 4.2
    return center * struct_cost(sorted_sizes(gs, cs), sorted_sizes(gt, ct), epsilon);  // eq. 4.1
}

std::vector<int> cluster_around(const SkeletonGraph& g, int seed, double radius,
                                double radius_factor, const std::vector<char>& blocked) {
    std::vector<int> cluster{seed};
    if (!g.is_junction(seed)) return cluster;
    radius = std::max(radius, radius_factor * g.s->nodes[seed].radius);
    const Vec3& centre = g.s->nodes[seed].position;
    std::vector<char> in(g.node_count(), 0);
    in[seed] = 1;
    for (size_t i = 0; i < cluster.size(); ++i) {
        for (const HalfLink& h : g.leaving[cluster[i]]) {
            const int b = h.far;
            if (in[b] || blocked[b] || !g.is_junction(b)) continue;
            if ((g.s->nodes[b].position - centre).norm() >= radius) continue;
            in[b] = 1;
            cluster.push_back(b);
        }
    }
    return cluster;
}

}  // namespace segtransfer::correspond_detail
