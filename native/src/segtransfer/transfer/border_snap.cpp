#include "segtransfer/transfer/border_snap.h"

#include "segtransfer/core/errors.h"
#include "segtransfer/core/union_find.h"
#include "segtransfer/transfer/min_cut.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <queue>
#include <set>
#include <string>
#include <utility>

namespace segtransfer {

namespace {

constexpr double kPi = 3.14159265358979323846;

}  // namespace

void check_border_snap_options(const BorderSnapOptions& o) {
    if (!(std::isfinite(o.band) && o.band > 0.0))
        throw InputError("option 'border_snap.band' must be a finite number > 0");
    if (!(std::isfinite(o.convex_factor) && o.convex_factor >= 0.0 && o.convex_factor <= 1.0))
        throw InputError("option 'border_snap.convex_factor' must be in [0, 1]");
    if (!(std::isfinite(o.stay_weight) && o.stay_weight >= 0.0))
        throw InputError("option 'border_snap.stay_weight' must be a finite number >= 0");
    if (!(std::isfinite(o.source_tolerance) && o.source_tolerance >= 0.0))
        throw InputError("option 'border_snap.source_tolerance' must be a finite number >= 0");
}

namespace {

// Length of edge k of triangle t (corners k and k + 1).
double edge_length(const Mesh& mesh, int t, int k) {
    return (mesh.positions[mesh.triangles[t][k]] - mesh.positions[mesh.triangles[t][(k + 1) % 3]])
        .norm();
}

// Per triangle edge (t, k): the cut's capacity across it, the edge's length / (1 + its angular
// distance / the mean angular distance), concave edges at their full angular distance and convex
// ones at convex_factor of it (Katz and Tal); 0 where there is no neighbour.
std::vector<std::array<double, 3>> crossing_capacities(const Mesh& mesh, const MeshTopology& topo,
                                                       const std::vector<Vec3>& centroid,
                                                       double convex_factor) {
    const int nt = static_cast<int>(mesh.triangles.size());
    std::vector<Vec3> normal(nt);
    for (int t = 0; t < nt; ++t) normal[t] = triangle_normal(mesh, t);
    std::vector<std::array<double, 3>> angular(nt, {0.0, 0.0, 0.0});
    double sum = 0.0;
    int count = 0;
    for (int t = 0; t < nt; ++t)
        for (int k = 0; k < 3; ++k) {
            const int u = topo.triangle_neighbors[t][k];
            if (u < 0) continue;
            const double d = 1.0 - std::clamp(normal[t].dot(normal[u]), -1.0, 1.0);
            const bool concave = (centroid[u] - centroid[t]).dot(normal[t]) > 0.0;
            angular[t][k] = concave ? d : convex_factor * d;
            sum += angular[t][k];
            ++count;
        }
    const double mean = count > 0 ? sum / count : 0.0;
    std::vector<std::array<double, 3>> capacity(nt, {0.0, 0.0, 0.0});
    for (int t = 0; t < nt; ++t)
        for (int k = 0; k < 3; ++k) {
            if (topo.triangle_neighbors[t][k] < 0) continue;
            capacity[t][k] =
                edge_length(mesh, t, k) / (1.0 + (mean > 0 ? angular[t][k] / mean : 0.0));
        }
    return capacity;
}

}  // namespace

std::vector<int> snap_borders(const Mesh& mesh, const MeshTopology& topology,
                              std::vector<int> labels, const BorderSnapOptions& options,
                              Report& report, const std::set<LabelPair>* only,
                              std::map<LabelPair, double>* moved_by_pair) {
    check_border_snap_options(options);
    const int nt = static_cast<int>(mesh.triangles.size());
    if (static_cast<int>(labels.size()) != nt)
        throw InputError("border snapping needs one label per triangle (" +
                         std::to_string(labels.size()) + " for " + std::to_string(nt) + ")");
    const auto& nb = topology.triangle_neighbors;
    const std::vector<double> area = triangle_areas(mesh);
    std::vector<Vec3> centroid(nt);
    for (int t = 0; t < nt; ++t) centroid[t] = triangle_centroid(mesh, t);
    const std::vector<std::array<double, 3>> capacity =
        crossing_capacities(mesh, topology, centroid, options.convex_factor);
    double whole = 0.0;
    for (const double a : area) whole += a;
    std::set<LabelPair> pairs;
    for (int t = 0; t < nt; ++t)
        for (int k = 0; k < 3; ++k)
            if (const int u = nb[t][k]; u >= 0 && labels[t] >= 0 && labels[u] >= 0 &&
                                        labels[t] != labels[u])
                pairs.insert({std::min(labels[t], labels[u]), std::max(labels[t], labels[u])});
    const std::vector<int> before = labels;
    int snapped = 0;
    std::vector<int> parent(mesh.positions.size());
    // per triangle, reset after each pair on the triangles of its band (the only ones it set)
    std::vector<double> dist(nt, -1.0), limit(nt);
    std::vector<char> done(nt, 0);
    std::vector<int> index(nt, -1);
    std::vector<int> band;
    for (const auto& [a, b] : pairs) {
        if (only && !only->count({a, b})) continue;
        for (const int t : band) dist[t] = -1.0, done[t] = 0, index[t] = -1;
        band.clear();
        // The pair's border edges on the current labels, in connected pieces (by their vertices).
        std::vector<std::pair<int, int>> border;  // (triangle, edge)
        double area_a = 0.0, area_b = 0.0;
        for (int t = 0; t < nt; ++t) {
            if (labels[t] == a) area_a += area[t];
            if (labels[t] == b) area_b += area[t];
            if (labels[t] != a) continue;
            for (int k = 0; k < 3; ++k)
                if (nb[t][k] >= 0 && labels[nb[t][k]] == b) border.emplace_back(t, k);
        }
        if (border.empty()) continue;
        for (const auto& [t, k] : border)
            for (int v : {mesh.triangles[t][k], mesh.triangles[t][(k + 1) % 3]}) parent[v] = v;
        for (const auto& [t, k] : border) {
            const int x = find_root(parent, mesh.triangles[t][k]);
            const int y = find_root(parent, mesh.triangles[t][(k + 1) % 3]);
            if (x != y) parent[x] = y;
        }
        std::map<int, double> piece_length;
        for (const auto& [t, k] : border)
            piece_length[find_root(parent, mesh.triangles[t][k])] += edge_length(mesh, t, k);
        const double cap = std::sqrt(std::min(area_a, area_b) / kPi);
        // The band: triangles of a or b within their nearest border piece's half-width.
        using Item = std::pair<double, int>;
        std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
        for (const auto& [t, k] : border) {
            const double w = options.band *
                             std::min(piece_length[find_root(parent, mesh.triangles[t][k])] /
                                          (2.0 * kPi), cap);
            for (const int s : {t, nb[t][k]}) {
                if (dist[s] == 0.0) {  // a seed already: the wider of its pieces' half-widths
                    limit[s] = std::max(limit[s], w);
                    continue;
                }
                dist[s] = 0.0;
                limit[s] = w;
                queue.push({0.0, s});
            }
        }
        while (!queue.empty()) {
            const auto [d, t] = queue.top();
            queue.pop();
            if (done[t] || d > dist[t]) continue;
            done[t] = 1;
            band.push_back(t);
            for (int k = 0; k < 3; ++k) {
                const int u = nb[t][k];
                if (u < 0 || done[u] || (labels[u] != a && labels[u] != b)) continue;
                const double du = d + (centroid[u] - centroid[t]).norm();
                if (du > limit[t] || (dist[u] >= 0 && du >= dist[u])) continue;
                dist[u] = du;
                limit[u] = limit[t];
                queue.push({du, u});
            }
        }
        // The cut: band triangles tied to their part where the band meets its part outside.
        for (size_t i = 0; i < band.size(); ++i) index[band[i]] = static_cast<int>(i);
        CutGraph g;
        g.node_count = static_cast<int>(band.size());
        g.to_source.assign(band.size(), 0.0);
        g.to_sink.assign(band.size(), 0.0);
        double total = 0.0;
        std::vector<char> tied(band.size(), 0);
        for (const int t : band)
            for (int k = 0; k < 3; ++k) {
                const int u = nb[t][k];
                if (u < 0) {  // a hole's rim (or a non-manifold edge): a cut could end there for
                    tied[index[t]] = 1;  // free, so the triangles along it keep their part
                    continue;
                }
                if (index[u] >= 0) {
                    if (u < t) continue;
                    g.links.push_back({index[t], index[u]});
                    g.capacities.push_back(capacity[t][k]);
                    total += capacity[t][k];
                } else if (labels[u] == labels[t]) {
                    tied[index[t]] = 1;
                }
            }
        bool tied_a = false, tied_b = false;
        const double infinite = 10.0 * total + 1.0;
        for (size_t i = 0; i < band.size(); ++i) {
            const int t = band[i];
            const double w = limit[t] > 0 ? limit[t] : 1.0;
            const double stay = tied[i] ? infinite
                                        : options.stay_weight * area[t] * dist[t] / (w * w);
            (labels[t] == a ? g.to_source : g.to_sink)[i] = stay;
            if (tied[i]) (labels[t] == a ? tied_a : tied_b) = true;
        }
        if (!tied_a || !tied_b) continue;  // the band covers a part: leave it
        const std::vector<bool> side = min_cut_source_side(g);
        double switched = 0.0;
        for (size_t i = 0; i < band.size(); ++i) {
            const int now = side[i] ? a : b;
            if (now != labels[band[i]]) switched += area[band[i]];
            labels[band[i]] = now;
        }
        if (moved_by_pair) {
            const double smaller = std::min(area_a, area_b);
            (*moved_by_pair)[{a, b}] = smaller > 0 ? switched / smaller : 0.0;
        }
        ++snapped;
    }
    double moved = 0.0;
    for (int t = 0; t < nt; ++t)
        if (labels[t] != before[t]) moved += area[t];
    report.add_counter("border_snap.pairs", snapped);
    report.add_counter("border_snap.moved_area_share", whole > 0 ? moved / whole : 0.0);
    return labels;
}

std::set<LabelPair> source_snap_pairs(const Mesh& source, const std::vector<int>& triangle_labels,
                                      const std::vector<std::string>& names,
                                      const BorderSnapOptions& options, Report& report) {
    std::map<LabelPair, double> moved;
    Report scratch;  // the source's counters are not a target's
    snap_borders(source, build_topology(source), triangle_labels, options, scratch, nullptr,
                 &moved);
    auto name = [&](int v) {
        return v >= 0 && v < static_cast<int>(names.size()) && !names[v].empty()
                   ? names[v]
                   : std::to_string(v);
    };
    std::set<LabelPair> kept;
    nlohmann::json record = nlohmann::json::object();
    for (const auto& [pair, share] : moved) {
        const bool snapped = share <= options.source_tolerance;
        if (snapped) kept.insert(pair);
        record[name(pair.first) + " / " + name(pair.second)] = {{"moved_share", share},
                                                                 {"snapped", snapped}};
    }
    report.data()["border_snap_source"] = record;
    report.set_counter("border_snap.source_pairs", static_cast<double>(moved.size()));
    report.set_counter("border_snap.source_pairs_snapped", static_cast<double>(kept.size()));
    return kept;
}

}  // namespace segtransfer
