#include "segtransfer/transfer/anchored.h"

#include "segtransfer/align/nearest.h"
#include "segtransfer/core/errors.h"
#include "segtransfer/core/rotation.h"
#include "segtransfer/mesh/intake.h"

#include <Eigen/Eigenvalues>
#include <nanoflann.hpp>

#include <algorithm>
#include <array>
#include <cstdint>
#include <cmath>
#include <deque>
#include <limits>
#include <string>

namespace segtransfer {

namespace {

// Nodes at most `hops` skeleton edges from `start` (breadth first, `start` first).
std::vector<int> nodes_within(const Skeleton& s, int start, int hops, std::vector<int>& mark,
                              int stamp) {
    std::vector<int> out{start};
    mark[start] = stamp;
    std::vector<int> depth{0};
    for (size_t i = 0; i < out.size(); ++i) {
        if (depth[i] >= hops) continue;
        for (int m : s.node_neighbors[out[i]]) {
            if (mark[m] == stamp) continue;
            mark[m] = stamp;
            out.push_back(m);
            depth.push_back(depth[i] + 1);
        }
    }
    return out;
}

// Source vertices for nanoflann, with the vertex index and owning node of each point.
struct VertexCloud {
    std::vector<Vec3> points;
    std::vector<int> vertex, node;
    std::size_t kdtree_get_point_count() const { return points.size(); }
    double kdtree_get_pt(std::size_t i, std::size_t d) const { return points[i][d]; }
    template <class Box>
    bool kdtree_get_bbox(Box&) const {
        return false;
    }
};
using VertexTree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, VertexCloud>,
                                                       VertexCloud, 3, std::uint32_t>;

// A nanoflann result set keeping the nearest point whose node is allowed (the first found of
// equally near ones); its shrinking radius prunes the search like a 1-nearest search.
struct NearestAllowed {
    NearestAllowed(const std::vector<char>& allowed_nodes, const std::vector<int>& point_nodes)
        : allowed(allowed_nodes), node(point_nodes) {}
    const std::vector<char>& allowed;
    const std::vector<int>& node;
    double best = std::numeric_limits<double>::max();
    long index = -1;
    bool addPoint(double d2, std::uint32_t i) {
        if (d2 < best && allowed[node[i]]) best = d2, index = i;
        return true;
    }
    double worstDist() const { return best; }
    bool full() const { return index >= 0; }
};

// x_source = anchor + scale * rotation * (x_target - origin).
struct LocalMotion {
    Vec3 origin = Vec3::Zero();
    Vec3 anchor = Vec3::Zero();
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
    double scale = 1.0;
    int source_node = -1;
    Vec3 apply(const Vec3& x) const { return anchor + scale * (rotation * (x - origin)); }
};

// Rotation taking the target positions of `pairs` onto their source positions, with
// `prior_weight` x (their spread) of `prior` added to the cross-covariance.
Eigen::Matrix3d fit_pairs(const Skeleton& ss, const Skeleton& ts,
                          const std::vector<std::array<int, 2>>& pairs,
                          const Eigen::Matrix3d& prior, double prior_weight) {
    if (pairs.empty()) return prior;
    Vec3 ms = Vec3::Zero(), mt = Vec3::Zero();
    for (const auto& [s, t] : pairs) {
        ms += ss.nodes[s].position;
        mt += ts.nodes[t].position;
    }
    ms /= static_cast<double>(pairs.size());
    mt /= static_cast<double>(pairs.size());
    Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
    double spread = 0.0;
    for (const auto& [s, t] : pairs) {
        const Vec3 a = ss.nodes[s].position - ms, b = ts.nodes[t].position - mt;
        h += a * b.transpose();
        spread += a.norm() * b.norm();
    }
    if (!(spread > 0.0)) return prior;
    return nearest_proper_rotation(h + prior_weight * spread * prior);
}

// The fit nodes' second principal spread / their first (the square roots of the two largest
// eigenvalues of their target positions' scatter); 0 when they are fewer than two or coincide.
double second_spread_ratio(const Skeleton& ts, const std::vector<std::array<int, 2>>& pairs) {
    if (pairs.size() < 2) return 0.0;
    Vec3 mean = Vec3::Zero();
    for (const auto& pair : pairs) mean += ts.nodes[pair[1]].position;
    mean /= static_cast<double>(pairs.size());
    Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
    for (const auto& pair : pairs) {
        const Vec3 d = ts.nodes[pair[1]].position - mean;
        scatter += d * d.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eigen(scatter, Eigen::EigenvaluesOnly);
    const Vec3 values = eigen.eigenvalues().cwiseMax(0.0);  // ascending
    return values[2] > 0.0 ? std::sqrt(values[1] / values[2]) : 0.0;
}

// RMS distance of the surface (vertex areas as weights) to its area centroid.
double rms_radius(const Mesh& mesh, const MeshTopology& topo) {
    Vec3 centroid = Vec3::Zero();
    double area = 0.0;
    for (int v = 0; v < mesh.vertex_count() && v < static_cast<int>(topo.vertex_areas.size()); ++v) {
        centroid += topo.vertex_areas[v] * mesh.positions[v];
        area += topo.vertex_areas[v];
    }
    if (!(area > 0.0)) return 0.0;
    centroid /= area;
    double sum = 0.0;
    for (int v = 0; v < mesh.vertex_count() && v < static_cast<int>(topo.vertex_areas.size()); ++v)
        sum += topo.vertex_areas[v] * (mesh.positions[v] - centroid).squaredNorm();
    return std::sqrt(sum / area);
}

// The motion of every matched target node (`all`: its (source, target) node pairs), and per
// target node the matched node whose motion it follows (itself, the nearest matched node by
// skeleton edges, or -1 in a component with none). Returns how many fits were widened
// (`min_fit_spread`).
template <class MatchOf>
int node_motions(const Skeleton& ss, const Skeleton& ts, const std::vector<std::array<int, 2>>& all,
                 const MatchOf& match_of, const AnchoredOptions& o, std::vector<int>& mark,
                 int& stamp, std::vector<LocalMotion>& motion, std::vector<int>& anchor) {
    const Eigen::Matrix3d global =
        all.size() >= 3 ? fit_pairs(ss, ts, all, Eigen::Matrix3d::Identity(), 0.0)
                        : Eigen::Matrix3d::Identity();
    motion.assign(ts.node_count(), LocalMotion{});
    anchor.assign(ts.node_count(), -1);
    std::deque<int> queue;
    int widened = 0;
    for (const auto& [s, j] : all) {
        std::vector<std::array<int, 2>> near;
        // Widen while the fit's nodes lie nearly on a line (their twist is free) and the last
        // widening reached more nodes.
        size_t reached = 0;
        for (int hops = o.fit_hops;; hops *= 2) {
            const std::vector<int> within = nodes_within(ts, j, hops, mark, stamp++);
            if (hops > o.fit_hops && within.size() == reached) break;  // the component is exhausted
            reached = within.size();
            near.clear();
            for (int k : within)
                if (match_of(k) >= 0) near.push_back({match_of(k), k});
            if (!(o.min_fit_spread > 0.0) || hops <= 0 || second_spread_ratio(ts, near) >= o.min_fit_spread)
                break;
            if (hops == o.fit_hops) ++widened;
        }
        LocalMotion& m = motion[j];
        m.origin = ts.nodes[j].position;
        m.anchor = ss.nodes[s].position;
        m.rotation = fit_pairs(ss, ts, near, global, o.prior_weight);
        const double rs = ss.nodes[s].radius, rt = ts.nodes[j].radius;
        m.scale = rs > 0.0 && rt > 0.0 ? std::clamp(rs / rt, 1.0 / o.max_scale, o.max_scale) : 1.0;
        m.source_node = s;
        anchor[j] = j;
        queue.push_back(j);
    }
    // Unmatched nodes follow the nearest matched node (by skeleton edges).
    while (!queue.empty()) {
        const int n = queue.front();
        queue.pop_front();
        for (int m : ts.node_neighbors[n])
            if (anchor[m] < 0) {
                anchor[m] = anchor[n];
                queue.push_back(m);
            }
    }
    return widened;
}

}  // namespace

AnchoredLabels anchored_labels(const Mesh& source, const MeshTopology& stopo,
                              const Skeleton& ss, const std::vector<int>& source_triangle_labels,
                              const Mesh& target, const Skeleton& ts, const Correspondence& c,
                              const AnchoredOptions& o, Report& report) {
    if (o.fit_hops < 0 || o.search_hops < 0)
        throw InputError("anchored.fit_hops and anchored.search_hops must be >= 0");
    if (!(o.prior_weight >= 0.0)) throw InputError("anchored.prior_weight must be >= 0");
    if (!(o.max_scale >= 1.0)) throw InputError("anchored.max_scale must be >= 1");
    if (!(o.min_fit_spread >= 0.0 && o.min_fit_spread <= 1.0))
        throw InputError("anchored.min_fit_spread must be in [0, 1]");
    if (static_cast<int>(source_triangle_labels.size()) != source.triangle_count())
        throw InputError("anchored labels need one label per source triangle");
    const int nt = ts.node_count(), ns = ss.node_count();
    auto match_of = [&](int j) {
        const int s = j < static_cast<int>(c.target_node_match.size()) ? c.target_node_match[j] : -1;
        return s >= 0 && s < ns ? s : -1;
    };
    std::vector<std::array<int, 2>> all;
    for (int j = 0; j < nt; ++j)
        if (match_of(j) >= 0) all.push_back({match_of(j), j});
    AnchoredLabels result;
    result.residual = std::numeric_limits<double>::quiet_NaN();
    std::vector<int>& out = result.triangle_labels;
    out.assign(target.triangle_count(), -1);
    if (all.empty()) return result;
    std::vector<int> mark(std::max(nt, ns), -1);
    int stamp = 0;
    std::vector<LocalMotion> motion;
    std::vector<int> anchor;
    const int widened = node_motions(ss, ts, all, match_of, o, mark, stamp, motion, anchor);
    // Source vertices on a labelled triangle. Only those of nodes with a counterpart are
    // candidates: a source part the target lacks (a tail) has none, and the target must not get it.
    const std::vector<char> labelled_vertex = labelled_vertices(source, source_triangle_labels);
    // Allowed source nodes per anchor source node (matched, within search_hops), as a mask over
    // the source nodes; and a kd-tree over the eligible vertices (labelled, owned by a matched
    // node), searched for the nearest vertex of an allowed node (NearestAllowed).
    std::vector<std::vector<char>> allowed(ns);
    auto allowed_of = [&](int s) -> const std::vector<char>& {
        if (allowed[s].empty()) {
            allowed[s].assign(ns, 0);
            for (int k : nodes_within(ss, s, o.search_hops, mark, stamp++))
                if (k < static_cast<int>(c.source_node_match.size()) && c.source_node_match[k] >= 0)
                    allowed[s][k] = 1;
        }
        return allowed[s];
    };
    VertexCloud cloud;
    for (int k = 0; k < ns; ++k)
        if (k < static_cast<int>(c.source_node_match.size()) && c.source_node_match[k] >= 0)
            for (int v : ss.collapsed_of(k))
                if (v >= 0 && v < source.vertex_count() && labelled_vertex[v]) {
                    cloud.points.push_back(source.positions[v]);
                    cloud.vertex.push_back(v);
                    cloud.node.push_back(k);
                }
    if (cloud.points.empty()) return result;
    const VertexTree tree(3, cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10));
    // The answer at each target vertex's last triangle: an allowed point near the next one's
    // query, whose distance bounds the search from the start (the nearest is found all the same).
    std::vector<long> seed(target.vertex_count(), -1);
    auto nearest_allowed = [&](int s, const Vec3& q, const std::array<int, 3>& corners) {
        NearestAllowed found(allowed_of(s), cloud.node);
        for (int v : corners)
            if (const long i = seed[v]; i >= 0 && found.allowed[cloud.node[i]]) {
                const double d2 = (cloud.points[i] - q).squaredNorm();
                if (d2 < found.best) found.best = d2, found.index = i;
            }
        tree.findNeighbors(found, q.data(), nanoflann::SearchParams());
        if (found.index < 0) return -1;
        for (int v : corners) seed[v] = found.index;
        return cloud.vertex[found.index];
    };
    // Each target vertex carried by the motion of its node's anchor (-1: a node with none).
    std::vector<int> anchor_of(target.vertex_count(), -1);
    std::vector<Vec3> carried_at(target.vertex_count());
    for (int v = 0; v < target.vertex_count(); ++v) {
        const int n = ts.collapsed_into(v);
        anchor_of[v] = n >= 0 && n < nt ? anchor[n] : -1;
        if (anchor_of[v] >= 0) carried_at[v] = motion[anchor_of[v]].apply(target.positions[v]);
    }
    const auto areas = triangle_areas(target);
    int carried = 0, extrapolated = 0;
    double distance_sum = 0.0, area_sum = 0.0;
    for (int t = 0; t < target.triangle_count(); ++t) {
        // The centroid of the corners, each carried by the motion of its own node.
        const auto& f = target.triangles[t];
        Vec3 q = Vec3::Zero();
        int first = -1, count = 0;
        bool own_motion = false;  // the first carried corner's node matched itself
        for (int v : f) {
            const int a = anchor_of[v];
            if (a < 0) continue;
            q += carried_at[v];
            if (first < 0) {
                first = a;
                own_motion = a == ts.collapsed_into(v);
            }
            ++count;
        }
        if (count == 0) continue;
        q /= count;
        // The nearest candidate vertex, then the closest of its labelled triangles.
        const int nearest = nearest_allowed(motion[first].source_node, q, f);
        if (nearest < 0) continue;
        double best = std::numeric_limits<double>::infinity();
        for (int k = stopo.vertex_triangle_start[nearest]; k < stopo.vertex_triangle_start[nearest + 1]; ++k) {
            const int u = stopo.vertex_triangles[k];
            if (source_triangle_labels[u] < 0) continue;
            const auto& g = source.triangles[u];
            const double d = (closest_point_on_triangle(q, source.positions[g[0]], source.positions[g[1]],
                                                        source.positions[g[2]]) - q).squaredNorm();
            if (d < best) best = d, out[t] = source_triangle_labels[u];
        }
        (own_motion ? carried : extrapolated) += 1;
        distance_sum += areas[t] * std::sqrt(best);
        area_sum += areas[t];
    }
    const double radius = rms_radius(source, stopo);
    if (area_sum > 0.0 && radius > 0.0) result.residual = distance_sum / area_sum / radius;
    report.set_counter("anchored.carried", carried);
    report.set_counter("anchored.extrapolated", extrapolated);
    report.set_counter("anchored.widened_fits", widened);
    return result;
}

}  // namespace segtransfer
