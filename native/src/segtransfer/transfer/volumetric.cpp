#include "segtransfer/transfer/volumetric.h"

#include "segtransfer/core/errors.h"
#include "segtransfer/transfer/association.h"
#include "segtransfer/transfer/min_cut.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <string>

namespace segtransfer {

LinkProfile msp_gradient_profile(const Skeleton& skeleton, const std::vector<double>& gradient, int link,
                                 const VolumetricOptions& options) {
    LinkProfile p;
    const auto& nodes = skeleton.links[link].nodes;
    const int n = static_cast<int>(nodes.size());
    const std::vector<double> s = link_arc_lengths(skeleton, link);
    const double length = s.back();
    p.ratio.resize(n);
    p.value.assign(n, std::numeric_limits<double>::quiet_NaN());
    for (int i = 0; i < n; ++i) {
        p.ratio[i] = length > 0 ? s[i] / length : 0.0;
        const auto& owned = skeleton.collapsed_of(nodes[i]);
        if (owned.empty()) continue;
        double sum = 0.0;
        for (int v : owned) sum += gradient[v];
        p.value[i] = sum / owned.size();
    }
    // Nodes owning no vertex: linear between the nearest nodes that do.
    for (int i = 0; i < n; ++i) {
        if (!std::isnan(p.value[i])) continue;
        int a = i - 1, b = i + 1;
        while (a >= 0 && std::isnan(p.value[a])) --a;
        while (b < n && std::isnan(p.value[b])) ++b;
        if (a < 0 && b >= n) p.value[i] = 0.0;
        else if (a < 0) p.value[i] = p.value[b];
        else if (b >= n) p.value[i] = p.value[a];
        else {
            const double span = s[b] - s[a];
            const double t = span > 0 ? (s[i] - s[a]) / span : 0.5;
            p.value[i] = (1 - t) * p.value[a] + t * p.value[b];
        }
    }
    // Gaussian smoothing in arc length (truncated at 3 sigma, weights renormalised at the ends).
    const double sigma = options.smoothing_sigma * length;
    p.smoothed = p.value;
    if (sigma > 0)
        for (int i = 0; i < n; ++i) {
            double sum = 0.0, wsum = 0.0;
            for (int j = 0; j < n; ++j) {
                const double d = s[j] - s[i];
                if (std::abs(d) > 3 * sigma) continue;
                const double w = std::exp(-0.5 * d * d / (sigma * sigma));
                sum += w * p.value[j];
                wsum += w;
            }
            p.smoothed[i] = sum / wsum;
        }
    if (n == 0) return p;
    const auto [lo_it, hi_it] = std::minmax_element(p.smoothed.begin(), p.smoothed.end());
    const double range = *hi_it - *lo_it;
    for (int i = 1; i + 1 < n; ++i) {
        if (!(p.smoothed[i] > p.smoothed[i - 1] && p.smoothed[i] >= p.smoothed[i + 1])) continue;
        if (p.ratio[i] < options.end_margin || p.ratio[i] > 1.0 - options.end_margin) continue;
        // Prominence: the deepest dip on each side before higher ground (or the link end).
        double left = p.smoothed[i], right = p.smoothed[i];
        for (int j = i - 1; j >= 0 && p.smoothed[j] <= p.smoothed[i]; --j) left = std::min(left, p.smoothed[j]);
        for (int j = i + 1; j < n && p.smoothed[j] <= p.smoothed[i]; ++j) right = std::min(right, p.smoothed[j]);
        if (range <= 0 || p.smoothed[i] - std::max(left, right) < options.min_prominence * range) continue;
        p.maxima.push_back(i);
    }
    return p;
}

namespace {

// Components of the triangles not in `fuzzy` (across manifold edges); -1 for fuzzy triangles.
std::vector<int> outside_components(const MeshTopology& topo, const std::vector<char>& fuzzy) {
    const int nt = static_cast<int>(fuzzy.size());
    std::vector<int> comp(nt, -1);
    std::vector<int> stack;
    int count = 0;
    for (int s = 0; s < nt; ++s) {
        if (fuzzy[s] || comp[s] >= 0) continue;
        comp[s] = count;
        stack.assign(1, s);
        while (!stack.empty()) {
            const int t = stack.back();
            stack.pop_back();
            for (int k = 0; k < 3; ++k) {
                const int u = topo.triangle_neighbors[t][k];
                if (u >= 0 && !fuzzy[u] && comp[u] < 0) comp[u] = count, stack.push_back(u);
            }
        }
        ++count;
    }
    return comp;
}

}  // namespace

std::vector<MspBoundary> find_msp_boundaries(const Mesh& mesh, const MeshTopology& topo,
                                             const std::vector<double>& gradient, const Skeleton& skeleton,
                                             int link, const VolumetricOptions& options, Report& report) {
    StageTimer timer(report, "transfer.volumetric");
    ST_ASSERT(static_cast<int>(gradient.size()) == mesh.vertex_count(), "one MSP gradient per vertex");
    const LinkProfile profile = msp_gradient_profile(skeleton, gradient, link, options);
    const auto& nodes = skeleton.links[link].nodes;
    const int n = static_cast<int>(nodes.size());
    const int nt = mesh.triangle_count();
    std::vector<MspBoundary> out;

    auto mark_triangles = [&](int from, int to, std::vector<char>& mark) {
        for (int i = std::max(0, from); i <= std::min(n - 1, to); ++i)
            for (int v : skeleton.collapsed_of(nodes[i]))
                for (int k = topo.vertex_triangle_start[v]; k < topo.vertex_triangle_start[v + 1]; ++k)
                    mark[topo.vertex_triangles[k]] = 1;
    };

    for (int peak : profile.maxima) {
        const std::string where = "link " + std::to_string(link) + " node " + std::to_string(peak);
        // Grow the fuzzy region until it separates the two sides of the link.
        std::vector<char> fuzzy, below, above;
        std::vector<int> comp;
        std::set<int> comp_below, comp_above;
        bool ring = false;
        for (int grow = 0; grow <= options.max_fuzzy_nodes && !ring; ++grow) {
            const int lo = peak - grow, hi = peak + grow;
            if (lo < 1 || hi > n - 2) break;
            fuzzy.assign(nt, 0);
            below.assign(nt, 0);
            above.assign(nt, 0);
            mark_triangles(lo, hi, fuzzy);
            mark_triangles(0, lo - 1, below);
            mark_triangles(hi + 1, n - 1, above);
            comp = outside_components(topo, fuzzy);
            comp_below.clear();
            comp_above.clear();
            for (int t = 0; t < nt; ++t) {
                if (fuzzy[t]) continue;
                if (below[t]) comp_below.insert(comp[t]);
                if (above[t]) comp_above.insert(comp[t]);
            }
            if (comp_below.empty() || comp_above.empty()) continue;
            ring = std::none_of(comp_below.begin(), comp_below.end(),
                                [&](int c) { return comp_above.count(c) > 0; });
        }
        if (!ring) {
            report.warn("volumetric_no_ring",
                        "the fuzzy region of an MSP-gradient maximum does not become a ring around "
                        "the link; that maximum gives no boundary", where);
            continue;
        }
        // Dual graph of the fuzzy region, capacities of eq. 5.1; sides tied to the terminals.
        std::vector<int> index(nt, -1);
        int m = 0;
        for (int t = 0; t < nt; ++t)
            if (fuzzy[t]) index[t] = m++;
        CutGraph g;
        g.node_count = m;
        auto edge_cap = [&](int a, int b) {
            const double grad = 0.5 * (gradient[a] + gradient[b]);
            return (1.0 / (std::max(grad, 0.0) + options.epsilon)) * (mesh.positions[a] - mesh.positions[b]).norm();
        };
        double total = 0.0;
        std::vector<int> side(nt, 0);  // outside triangles: 1 below, 2 above, 0 neither
        for (int t = 0; t < nt; ++t)
            if (!fuzzy[t]) side[t] = comp_below.count(comp[t]) ? 1 : (comp_above.count(comp[t]) ? 2 : 0);
        std::vector<std::array<char, 2>> tied(m, {0, 0});
        for (int t = 0; t < nt; ++t) {
            if (!fuzzy[t]) continue;
            for (int k = 0; k < 3; ++k) {
                const int u = topo.triangle_neighbors[t][k];
                if (u < 0) continue;
                if (fuzzy[u]) {
                    if (u < t) continue;  // each dual arc once, both directions
                    const double c = edge_cap(mesh.triangles[t][k], mesh.triangles[t][(k + 1) % 3]);
                    g.links.push_back({index[t], index[u]});
                    g.capacities.push_back(c);
                    total += c;
                } else if (side[u] == 1) {
                    tied[index[t]][0] = 1;
                } else if (side[u] == 2) {
                    tied[index[t]][1] = 1;
                }
            }
        }
        const double infinite = 10.0 * total + 1.0;
        g.to_source.assign(m, 0.0);
        g.to_sink.assign(m, 0.0);
        for (int i = 0; i < m; ++i) {
            if (tied[i][0]) g.to_source[i] = infinite;
            else if (tied[i][1]) g.to_sink[i] = infinite;
        }
        const std::vector<bool> below_side = min_cut_source_side(g);
        auto source_side = [&](int t) {
            if (fuzzy[t]) return below_side[index[t]] ? 1 : 2;
            return side[t];
        };
        // Cut edges: between the source and the sink side.
        std::vector<std::pair<int, int>> cut;
        for (int t = 0; t < nt; ++t) {
            if (!fuzzy[t]) continue;
            for (int k = 0; k < 3; ++k) {
                const int u = topo.triangle_neighbors[t][k];
                if (u < 0 || (fuzzy[u] && u < t)) continue;
                const int a = source_side(t), b = source_side(u);
                if (a == 0 || b == 0 || a == b) continue;
                cut.emplace_back(mesh.triangles[t][k], mesh.triangles[t][(k + 1) % 3]);
            }
        }
        if (cut.empty()) continue;
        MspBoundary b;
        b.link = link;
        b.peak = peak;
        std::vector<Vec3> mids;
        std::vector<double> lengths;
        std::map<int, std::vector<int>> adj;
        for (const auto& [x, y] : cut) {
            mids.push_back(0.5 * (mesh.positions[x] + mesh.positions[y]));
            lengths.push_back((mesh.positions[x] - mesh.positions[y]).norm());
            adj[x].push_back(y);
            adj[y].push_back(x);
        }
        b.plane = fit_plane(mids, lengths);
        // Order the cut into a loop when it is one simple cycle.
        b.simple_loop = std::all_of(adj.begin(), adj.end(), [](const auto& kv) { return kv.second.size() == 2; });
        if (b.simple_loop) {
            int prev = -1, cur = adj.begin()->first;
            do {
                b.loop.push_back(cur);
                const auto& nb = adj[cur];
                const int next = nb[0] != prev ? nb[0] : nb[1];
                prev = cur;
                cur = next;
            } while (cur != b.loop.front() && b.loop.size() <= adj.size());
            b.simple_loop = b.loop.size() == adj.size();
        }
        if (!b.simple_loop) {
            b.loop.clear();
            for (const auto& kv : adj) b.loop.push_back(kv.first);
        }
        double sum = 0.0;
        for (const auto& kv : adj) sum += gradient[kv.first];
        b.msp_gradient = sum / adj.size();
        b.ratio = locate_on_link(b.plane, skeleton, link).point.ratio;
        out.push_back(std::move(b));
    }
    std::sort(out.begin(), out.end(), [](const MspBoundary& a, const MspBoundary& b) { return a.ratio < b.ratio; });
    report.add_counter("volumetric.boundaries", static_cast<double>(out.size()));
    return out;
}

double boundary_pair_cost(const MspBoundary& s, const MspBoundary& t, const VolumetricOptions& options) {
    // Eq. 5.2.
    const double dr = s.ratio - t.ratio, dg = s.msp_gradient - t.msp_gradient;
    return options.alpha * dr * dr + options.beta * dg * dg;
}

std::vector<std::pair<int, int>> match_msp_boundaries(const std::vector<MspBoundary>& source,
                                                      const std::vector<MspBoundary>& target,
                                                      const VolumetricOptions& options) {
    const int ns = static_cast<int>(source.size()), nt = static_cast<int>(target.size());
    // D[i][j]: best cost of the first i sources against the first j targets.
    std::vector<std::vector<double>> D(ns + 1, std::vector<double>(nt + 1, 0.0));
    std::vector<std::vector<char>> step(ns + 1, std::vector<char>(nt + 1, 0));  // 0 match, 1 skip s, 2 skip t
    for (int i = 1; i <= ns; ++i) D[i][0] = i * options.skip_cost, step[i][0] = 1;
    for (int j = 1; j <= nt; ++j) D[0][j] = j * options.skip_cost, step[0][j] = 2;
    for (int i = 1; i <= ns; ++i)
        for (int j = 1; j <= nt; ++j) {
            double best = D[i - 1][j - 1] + boundary_pair_cost(source[i - 1], target[j - 1], options);
            char how = 0;
            if (D[i - 1][j] + options.skip_cost < best) best = D[i - 1][j] + options.skip_cost, how = 1;
            if (D[i][j - 1] + options.skip_cost < best) best = D[i][j - 1] + options.skip_cost, how = 2;
            D[i][j] = best;
            step[i][j] = how;
        }
    std::vector<std::pair<int, int>> pairs;
    for (int i = ns, j = nt; i > 0 || j > 0;) {
        const char how = step[i][j];
        if (i > 0 && j > 0 && how == 0) pairs.emplace_back(--i, --j);
        else if (i > 0 && (how == 1 || j == 0)) --i;
        else --j;
    }
    std::reverse(pairs.begin(), pairs.end());
    return pairs;
}

double infer_target_ratio(double r, const std::vector<MspBoundary>& source,
                          const std::vector<MspBoundary>& target,
                          const std::vector<std::pair<int, int>>& matches) {
    double s_lo = 0.0, t_lo = 0.0, s_hi = 1.0, t_hi = 1.0;
    for (const auto& [i, j] : matches) {
        const double s = source[i].ratio, t = target[j].ratio;
        if (s <= r && s >= s_lo) s_lo = s, t_lo = t;
        if (s > r && s <= s_hi) s_hi = s, t_hi = t;
    }
    if (s_hi - s_lo <= 1e-12) return std::clamp(t_lo, 0.0, 1.0);
    return std::clamp(t_lo + (r - s_lo) / (s_hi - s_lo) * (t_hi - t_lo), 0.0, 1.0);
}

}  // namespace segtransfer
