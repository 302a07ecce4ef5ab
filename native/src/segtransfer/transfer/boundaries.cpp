#include "segtransfer/transfer/boundaries.h"

#include "segtransfer/core/errors.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <limits>
#include <map>
#include <string>
#include <tuple>

namespace segtransfer {

FittingPlane fit_plane(const std::vector<Vec3>& points, const std::vector<double>& weights) {
    FittingPlane plane;
    if (points.empty()) return plane;
    double total = 0.0;
    Vec3 c = Vec3::Zero();
    for (size_t i = 0; i < points.size(); ++i) {
        const double w = weights.empty() ? 1.0 : weights[i];
        c += w * points[i];
        total += w;
    }
    if (total <= 0.0) {
        // Every weight zero (degenerate loop): fall back to plain averages.
        c = Vec3::Zero();
        for (const Vec3& p : points) c += p;
        total = static_cast<double>(points.size());
        plane.centroid = c / total;
        return plane;
    }
    c /= total;
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (size_t i = 0; i < points.size(); ++i) {
        const double w = weights.empty() ? 1.0 : weights[i];
        const Vec3 d = points[i] - c;
        cov += w * d * d.transpose();
    }
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
    plane.centroid = c;
    plane.normal = eig.eigenvectors().col(0).normalized();
    for (const Vec3& p : points) {
        const double h = (p - c).dot(plane.normal);
        plane.extent = std::max(plane.extent, std::abs(h));
        plane.radius = std::max(plane.radius, (p - c - h * plane.normal).norm());
    }
    return plane;
}

FittingPlane fit_loop_plane(const Mesh& mesh, const std::vector<int>& loop) {
    const size_t n = loop.size();
    std::vector<Vec3> mids;
    std::vector<double> weights;
    mids.reserve(n);
    weights.reserve(n);
    for (size_t i = 0; i < n; ++i) {
        const Vec3& a = mesh.positions[loop[i]];
        const Vec3& b = mesh.positions[loop[(i + 1) % n]];
        mids.push_back(0.5 * (a + b));
        weights.push_back((b - a).norm());
    }
    FittingPlane plane = fit_plane(mids, weights);
    // Radius and extent over the vertices themselves.
    plane.radius = plane.extent = 0.0;
    for (int v : loop) {
        const Vec3 d = mesh.positions[v] - plane.centroid;
        const double h = d.dot(plane.normal);
        plane.extent = std::max(plane.extent, std::abs(h));
        plane.radius = std::max(plane.radius, (d - h * plane.normal).norm());
    }
    return plane;
}

double loop_length(const Mesh& mesh, const std::vector<int>& loop) {
    double length = 0.0;
    for (size_t i = 0; i < loop.size(); ++i)
        length += (mesh.positions[loop[(i + 1) % loop.size()]] - mesh.positions[loop[i]]).norm();
    return length;
}

namespace {

// One closed cycle of border halfedges of one region (halfedge h = 3 * triangle + edge).
struct Cycle {
    int region = -1;
    std::vector<int> halfedges;
    double length = 0.0;
};

// A run of consecutive halfedges of one cycle whose other side is one region.
struct Candidate {
    int cycle = -1;
    double length = std::numeric_limits<double>::infinity();
    int region = std::numeric_limits<int>::max();
};

}  // namespace

BoundarySet extract_boundaries(const Mesh& mesh, const MeshTopology& topo,
                               const std::vector<int>& triangle_labels,
                               const BoundaryOptions& options, Report& report) {
    StageTimer timer(report, "transfer.boundaries");
    const int nt = mesh.triangle_count();
    if (static_cast<int>(triangle_labels.size()) != nt)
        throw InputError("boundaries: " + std::to_string(triangle_labels.size()) +
                         " labels for " + std::to_string(nt) + " triangles");
    ST_ASSERT(static_cast<int>(topo.triangle_neighbors.size()) == nt,
              "topology built on another mesh");

    BoundarySet out;
    // Regions: flood fill across manifold edges between triangles of one label.
    out.triangle_region.assign(nt, -1);
    std::vector<int> stack;
    for (int seed = 0; seed < nt; ++seed) {
        if (out.triangle_region[seed] >= 0) continue;
        const int id = out.region_count();
        out.region_label.push_back(triangle_labels[seed]);
        out.region_area.push_back(0.0);
        out.triangle_region[seed] = id;
        stack.assign(1, seed);
        while (!stack.empty()) {
            const int t = stack.back();
            stack.pop_back();
            out.region_area[id] += triangle_area(mesh, t);
            for (int k = 0; k < 3; ++k) {
                const int u = topo.triangle_neighbors[t][k];
                if (u >= 0 && out.triangle_region[u] < 0 && triangle_labels[u] == triangle_labels[t]) {
                    out.triangle_region[u] = id;
                    stack.push_back(u);
                }
            }
        }
    }
    const std::vector<int>& region = out.triangle_region;
    report.set_counter("boundaries.regions", out.region_count());

    auto other_side = [&](int h) {
        const int u = topo.triangle_neighbors[h / 3][h % 3];
        return u < 0 ? -2 : region[u];
    };
    auto is_border = [&](int h) { return other_side(h) != region[h / 3]; };
    auto source = [&](int h) { return mesh.triangles[h / 3][h % 3]; };
    auto target = [&](int h) { return mesh.triangles[h / 3][(h % 3 + 1) % 3]; };
    auto edge_length = [&](int h) {
        return (mesh.positions[target(h)] - mesh.positions[source(h)]).norm();
    };
    // The border halfedge after h in its region's border: rotate about h's end vertex through
    // the region's triangles until an edge out of it is a border edge. -1 where the orientation
    // is inconsistent.
    auto next_border = [&](int h) {
        const int v = target(h);
        int t = h / 3, e = (h % 3 + 1) % 3;
        const int fan = topo.vertex_triangle_start[v + 1] - topo.vertex_triangle_start[v];
        for (int guard = 0; guard <= fan; ++guard) {
            if (is_border(3 * t + e)) return 3 * t + e;
            const int u = topo.triangle_neighbors[t][e];
            const int ue = topo.triangle_neighbor_edge[t][e];
            if (mesh.triangles[u][(ue + 1) % 3] != v) return -1;
            t = u;
            e = (ue + 1) % 3;
        }
        return -1;
    };

    // Border cycles of every region.
    std::vector<int> halfedge_cycle(3 * static_cast<size_t>(nt), -1);
    std::vector<Cycle> cycles;
    int unoriented = 0;
    for (int h0 = 0; h0 < 3 * nt; ++h0) {
        if (halfedge_cycle[h0] != -1 || !is_border(h0)) continue;
        Cycle c;
        c.region = region[h0 / 3];
        const int id = static_cast<int>(cycles.size());
        int h = h0;
        bool ok = true;
        while (true) {
            if (halfedge_cycle[h] != -1) {
                ok = false;
                break;
            }
            halfedge_cycle[h] = id;
            c.halfedges.push_back(h);
            c.length += edge_length(h);
            h = next_border(h);
            if (h < 0) {
                ok = false;
                break;
            }
            if (h == h0) break;
        }
        if (!ok) {
            ++unoriented;
            for (int x : c.halfedges) halfedge_cycle[x] = -2;  // never a boundary
            cycles.push_back(Cycle{});
            continue;
        }
        cycles.push_back(std::move(c));
    }
    if (unoriented > 0)
        report.warn("boundary_unoriented",
                    std::to_string(unoriented) +
                        " region border(s) could not be followed (inconsistent triangle "
                        "orientation or a pinched region); their boundaries are skipped",
                    "transfer.boundaries");

    // Runs: maximal stretches of a cycle against one other region. Each run between regions a
    // and b is seen from both sides; it keeps the side whose whole cycle is shorter.
    auto wanted = [&](int a, int b) {
        if (a < 0 || b < 0) return false;
        if (options.include_unlabelled) return true;
        return out.region_label[a] >= 0 && out.region_label[b] >= 0;
    };
    auto undirected_key = [&](int h) {
        const int a = source(h), b = target(h);
        return std::make_pair(std::min(a, b), std::max(a, b));
    };
    std::map<std::tuple<int, int, int, int>, Candidate> runs;  // (a, b, key edge) -> best side
    for (int ci = 0; ci < static_cast<int>(cycles.size()); ++ci) {
        const Cycle& c = cycles[ci];
        const int n = static_cast<int>(c.halfedges.size());
        if (n == 0) continue;
        // Start at a change of the other side so runs do not wrap around.
        int start = 0;
        for (int k = 0; k < n; ++k)
            if (other_side(c.halfedges[k]) != other_side(c.halfedges[(k + n - 1) % n])) {
                start = k;
                break;
            }
        for (int k = 0; k < n;) {
            const int other = other_side(c.halfedges[(start + k) % n]);
            std::pair<int, int> key{std::numeric_limits<int>::max(), 0};
            int len = 0;
            while (k + len < n && other_side(c.halfedges[(start + k + len) % n]) == other) {
                key = std::min(key, undirected_key(c.halfedges[(start + k + len) % n]));
                ++len;
            }
            k += len;
            if (!wanted(c.region, other)) continue;
            const int a = std::min(c.region, other), b = std::max(c.region, other);
            Candidate& best = runs[{a, b, key.first, key.second}];
            if (c.length < best.length - 1e-12 ||
                (std::abs(c.length - best.length) <= 1e-12 && c.region < best.region))
                best = Candidate{ci, c.length, c.region};
        }
    }

    // One boundary per (pair, chosen cycle): runs of one pair that chose the same cycle share it.
    std::map<std::tuple<int, int, int>, int> made;
    int junction_closed = 0;
    for (const auto& [run_key, cand] : runs) {
        const int a = std::get<0>(run_key), b = std::get<1>(run_key);
        if (made.count({a, b, cand.cycle})) continue;
        made[{a, b, cand.cycle}] = 1;
        const Cycle& c = cycles[cand.cycle];
        const int other = c.region == a ? b : a;
        Boundary bd;
        bd.region_a = a;
        bd.region_b = b;
        bd.label_a = out.region_label[a];
        bd.label_b = out.region_label[b];
        bool all_own = true;
        double toward_b = 0.0;
        for (int h : c.halfedges) {
            bd.loop.push_back(source(h));
            const bool own = other_side(h) == other;
            bd.own_edge.push_back(own ? 1 : 0);
            all_own = all_own && own;
            bd.length += edge_length(h);
            if (own) bd.own_length += edge_length(h);
        }
        if (static_cast<int>(bd.loop.size()) < options.min_loop_edges) {
            report.skip("boundary_short_loop",
                        "border between regions " + std::to_string(a) + " and " +
                            std::to_string(b) + " has only " + std::to_string(bd.loop.size()) +
                            " edges",
                        "regions " + std::to_string(a) + "/" + std::to_string(b));
            continue;
        }
        bd.closed_by = all_own ? -1 : c.region;
        if (!all_own) ++junction_closed;
        bd.plane = fit_loop_plane(mesh, bd.loop);
        // Orient the normal from a to b: the cycle's own triangles lie on its region's side.
        for (size_t k = 0; k < c.halfedges.size(); ++k) {
            if (!bd.own_edge[k]) continue;
            const double side =
                (triangle_centroid(mesh, c.halfedges[k] / 3) - bd.plane.centroid).dot(bd.plane.normal);
            toward_b += (c.region == b ? side : -side) * edge_length(c.halfedges[k]);
        }
        if (toward_b < 0.0) bd.plane.normal = -bd.plane.normal;
        for (int v : bd.loop) {
            int distinct[3] = {-1, -1, -1};
            int count = 0;
            for (int i = topo.vertex_triangle_start[v]; i < topo.vertex_triangle_start[v + 1] && count < 3; ++i) {
                const int r = region[topo.vertex_triangles[i]];
                if (std::find(distinct, distinct + count, r) == distinct + count) distinct[count++] = r;
            }
            if (count >= 3) bd.junctions.push_back(v);
        }
        out.boundaries.push_back(std::move(bd));
    }
    report.set_counter("boundaries.count", static_cast<double>(out.boundaries.size()));
    report.set_counter("boundaries.junction_closed", junction_closed);
    return out;
}

}  // namespace segtransfer
