#include "segtransfer/transfer/cylinder_param.h"

#include "segtransfer/core/union_find.h"

#include <Eigen/Geometry>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <queue>
#include <string>
#include <unordered_map>

namespace segtransfer {

int CylinderParam::local_index(int mesh_vertex) const {
    if (mesh_vertex < 0 || mesh_vertex >= static_cast<int>(local_.size())) return -1;
    return local_[mesh_vertex];
}

namespace {

uint64_t key_of(int a, int b) {
    if (a > b) std::swap(a, b);
    return (static_cast<uint64_t>(static_cast<uint32_t>(a)) << 32) | static_cast<uint32_t>(b);
}

double wrap01(double x) {
    x -= std::floor(x);
    return x >= 1.0 ? 0.0 : x;
}

// Half the cotangent of the angle at corner c of triangle (a, b, c) opposite edge a-b.
double half_cot(const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 e0 = a - c, e1 = b - c;
    const double cross = e0.cross(e1).norm();
    if (cross <= 1e-300) return 0.0;
    return std::clamp(0.5 * e0.dot(e1) / cross, -1e6, 1e6);
}

}  // namespace

CylinderParam parameterize_cylinder(const Mesh& mesh, const std::vector<int>& band, int start_vertex,
                                    const CylinderOptions& options, Report& report) {
    StageTimer timer(report, "transfer.cylinder_param");
    CylinderParam out;
    auto fail = [&](const std::string& code, const std::string& why) {
        report.warn(code, why, "cutting region");
        CylinderParam empty;
        empty.triangles = band;
        return empty;
    };
    const int nt = static_cast<int>(band.size());
    if (nt == 0) return fail("cylinder_not_a_band", "the cutting region has no triangles");
    std::vector<int> local(mesh.vertex_count(), -1);
    std::vector<int> verts;
    std::vector<std::array<int, 3>> tri(nt);
    for (int t = 0; t < nt; ++t)
        for (int k = 0; k < 3; ++k) {
            const int v = mesh.triangles[band[t]][k];
            if (local[v] < 0) {
                local[v] = static_cast<int>(verts.size());
                verts.push_back(v);
            }
            tri[t][k] = local[v];
        }
    const int n = static_cast<int>(verts.size());

    // Edges: the band triangles on each.
    std::unordered_map<uint64_t, std::array<int, 2>> edge_tris;
    edge_tris.reserve(3 * static_cast<size_t>(nt));
    for (int t = 0; t < nt; ++t)
        for (int k = 0; k < 3; ++k) {
            const uint64_t key = key_of(tri[t][k], tri[t][(k + 1) % 3]);
            auto [it, fresh] = edge_tris.emplace(key, std::array<int, 2>{t, -1});
            if (fresh) continue;
            if (it->second[1] >= 0)
                return fail("cylinder_not_a_band", "the cutting region has a non-manifold edge");
            it->second[1] = t;
        }
    // Boundary loops by chaining boundary halfedges (interior on their left).
    std::vector<int> boundary_next(n, -1);
    int boundary_edges = 0;
    for (int t = 0; t < nt; ++t)
        for (int k = 0; k < 3; ++k) {
            const int a = tri[t][k], b = tri[t][(k + 1) % 3];
            if (edge_tris.at(key_of(a, b))[1] >= 0) continue;
            if (boundary_next[a] >= 0)
                return fail("cylinder_not_a_band", "the cutting region's boundary is pinched at a vertex");
            boundary_next[a] = b;
            ++boundary_edges;
        }
    std::vector<std::vector<int>> loops;
    std::vector<int> loop_of(n, -1);
    for (int s = 0; s < n; ++s) {
        if (boundary_next[s] < 0 || loop_of[s] >= 0) continue;
        std::vector<int> loop;
        int x = s;
        while (loop_of[x] < 0 && x >= 0) {
            loop_of[x] = static_cast<int>(loops.size());
            loop.push_back(x);
            x = boundary_next[x];
        }
        if (x != s) return fail("cylinder_not_a_band", "the cutting region's boundary is not closed");
        loops.push_back(std::move(loop));
    }
    const int euler = n - static_cast<int>(edge_tris.size()) + nt;
    if (loops.size() != 2 || euler != 0)
        return fail("cylinder_not_a_band",
                    "the cutting region must be a band with two boundary loops (found " +
                        std::to_string(loops.size()) + " loops, Euler characteristic " +
                        std::to_string(euler) + ")");
    // One piece: union-find over edges.
    {
        std::vector<int> p(n);
        std::iota(p.begin(), p.end(), 0);
        for (const auto& [key, ts] : edge_tris)
            p[find_root(p, static_cast<int>(key >> 32))] = find_root(p, static_cast<int>(key & 0xffffffffu));
        for (int i = 1; i < n; ++i)
            if (find_root(p, i) != find_root(p, 0))
                return fail("cylinder_not_a_band", "the cutting region is not one piece");
    }
    int start = start_vertex >= 0 && start_vertex < mesh.vertex_count() ? local[start_vertex] : -1;
    if (start_vertex >= 0 && (start < 0 || loop_of[start] < 0))
        return fail("cylinder_bad_start", "the start vertex is on no boundary loop of the cutting region");
    if (start < 0) start = loops[0][0];
    const int l0 = loop_of[start], l1 = 1 - l0;

    // Laplacian.
    std::vector<Eigen::Triplet<double>> trip;
    std::vector<std::array<double, 3>> weight(nt);  // weight of edge k (corners k, k+1)
    for (int t = 0; t < nt; ++t)
        for (int k = 0; k < 3; ++k) {
            const int a = tri[t][k], b = tri[t][(k + 1) % 3], c = tri[t][(k + 2) % 3];
            weight[t][k] = options.cotan_weights
                               ? half_cot(mesh.positions[verts[a]], mesh.positions[verts[b]], mesh.positions[verts[c]])
                               : 0.5;
        }
    auto solve = [&](const std::vector<char>& fixed, const std::vector<double>& fixed_value,
                     const std::vector<double>& rhs_extra, std::vector<double>& x) {
        std::vector<int> index(n, -1);
        int m = 0;
        for (int i = 0; i < n; ++i)
            if (!fixed[i]) index[i] = m++;
        trip.clear();
        Eigen::VectorXd rhs = Eigen::VectorXd::Zero(m);
        for (int i = 0; i < n; ++i)
            if (!fixed[i]) rhs[index[i]] += rhs_extra[i];
        for (int t = 0; t < nt; ++t)
            for (int k = 0; k < 3; ++k) {
                const int a = tri[t][k], b = tri[t][(k + 1) % 3];
                const double w = weight[t][k];
                for (int side = 0; side < 2; ++side) {
                    const int i = side ? b : a, j = side ? a : b;
                    if (fixed[i]) continue;
                    trip.emplace_back(index[i], index[i], w);
                    if (fixed[j]) rhs[index[i]] += w * fixed_value[j];
                    else trip.emplace_back(index[i], index[j], -w);
                }
            }
        Eigen::SparseMatrix<double> A(m, m);
        A.setFromTriplets(trip.begin(), trip.end());
        Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
        if (ldlt.info() != Eigen::Success) return false;
        const Eigen::VectorXd sol = ldlt.solve(rhs);
        if (ldlt.info() != Eigen::Success || !sol.allFinite()) return false;
        x.assign(n, 0.0);
        for (int i = 0; i < n; ++i) x[i] = fixed[i] ? fixed_value[i] : sol[index[i]];
        return true;
    };

    // v: 0 on loop l0, 1 on loop l1.
    std::vector<char> fixed(n, 0);
    std::vector<double> fixed_value(n, 0.0);
    for (int i : loops[l0]) fixed[i] = 1;
    for (int i : loops[l1]) fixed[i] = 1, fixed_value[i] = 1.0;
    std::vector<double> v;
    if (!solve(fixed, fixed_value, std::vector<double>(n, 0.0), v))
        return fail("cylinder_solve_failed", "the harmonic v could not be solved");

    // Seam: shortest edge path from the start vertex to loop l1, through interior vertices where
    // possible (a path along a boundary loop would not cut the band).
    std::vector<std::vector<int>> ring(n);
    for (const auto& [key, ts] : edge_tris) {
        const int a = static_cast<int>(key >> 32), b = static_cast<int>(key & 0xffffffffu);
        ring[a].push_back(b);
        ring[b].push_back(a);
    }
    auto seam_path = [&](bool interior_only) {
        std::vector<double> dist(n, std::numeric_limits<double>::infinity());
        std::vector<int> prev(n, -1);
        using Item = std::pair<double, int>;
        std::priority_queue<Item, std::vector<Item>, std::greater<>> q;
        dist[start] = 0.0;
        q.push({0.0, start});
        int reached = -1;
        while (!q.empty()) {
            const auto [d, x] = q.top();
            q.pop();
            if (d > dist[x]) continue;
            if (loop_of[x] == l1) {
                reached = x;
                break;
            }
            for (int y : ring[x]) {
                if (interior_only && loop_of[y] == l0) continue;
                // Never walk along a boundary edge.
                if (edge_tris.at(key_of(x, y))[1] < 0) continue;
                const double nd = d + (mesh.positions[verts[x]] - mesh.positions[verts[y]]).norm();
                if (nd < dist[y]) dist[y] = nd, prev[y] = x, q.push({nd, y});
            }
        }
        std::vector<int> path;
        for (int x = reached; x >= 0; x = prev[x]) path.push_back(x);
        std::reverse(path.begin(), path.end());
        return path;
    };
    std::vector<int> seam = seam_path(true);
    if (seam.size() < 2) seam = seam_path(false);
    if (seam.size() < 2) return fail("cylinder_solve_failed", "no seam path joins the two loops");

    // Cut along the seam: corners (3 t + k) at one vertex are joined across non-seam edges.
    std::unordered_map<uint64_t, int> seam_edge;  // edge -> position along the seam
    for (size_t i = 0; i + 1 < seam.size(); ++i) seam_edge[key_of(seam[i], seam[i + 1])] = static_cast<int>(i);
    std::vector<int> parent(3 * static_cast<size_t>(nt));
    std::iota(parent.begin(), parent.end(), 0);
    for (const auto& [key, ts] : edge_tris) {
        if (ts[1] < 0 || seam_edge.count(key)) continue;
        const int a = static_cast<int>(key >> 32), b = static_cast<int>(key & 0xffffffffu);
        for (int x : {a, b}) {
            int c0 = -1, c1 = -1;
            for (int k = 0; k < 3; ++k) {
                if (tri[ts[0]][k] == x) c0 = 3 * ts[0] + k;
                if (tri[ts[1]][k] == x) c1 = 3 * ts[1] + k;
            }
            parent[find_root(parent, c0)] = find_root(parent, c1);
        }
    }
    // Corners left of the directed seam get the jump +1.
    std::vector<char> jump(3 * static_cast<size_t>(nt), 0);
    for (int t = 0; t < nt; ++t)
        for (int k = 0; k < 3; ++k) {
            const int a = tri[t][k], b = tri[t][(k + 1) % 3];
            const auto it = seam_edge.find(key_of(a, b));
            if (it == seam_edge.end()) continue;
            if (seam[it->second] == a && seam[it->second + 1] == b) {
                jump[find_root(parent, 3 * t + k)] = 1;
                jump[find_root(parent, 3 * t + (k + 1) % 3)] = 1;
            }
        }
    std::vector<std::array<double, 3>> k_of(nt);
    for (int t = 0; t < nt; ++t)
        for (int k = 0; k < 3; ++k) k_of[t][k] = jump[find_root(parent, 3 * t + k)] ? 1.0 : 0.0;
    // Right-hand side of the jump problem: sum over edges of w (k_i - k_j).
    std::vector<double> rhs(n, 0.0);
    for (int t = 0; t < nt; ++t)
        for (int k = 0; k < 3; ++k) {
            const int a = tri[t][k], b = tri[t][(k + 1) % 3];
            const double w = weight[t][k], d = k_of[t][k] - k_of[t][(k + 1) % 3];
            rhs[a] -= w * d;
            rhs[b] += w * d;
        }
    std::vector<char> fix_u(n, 0);
    fix_u[start] = 1;
    std::vector<double> u;
    if (!solve(fix_u, std::vector<double>(n, 0.0), rhs, u))
        return fail("cylinder_solve_failed", "the harmonic u could not be solved");

    out.ok = true;
    out.triangles = band;
    out.vertices = verts;
    out.local_ = std::move(local);
    out.v = v;
    out.u.resize(n);
    for (int i = 0; i < n; ++i) out.u[i] = wrap01(u[i]);
    out.corner_u.resize(nt);
    for (int t = 0; t < nt; ++t)
        for (int k = 0; k < 3; ++k) out.corner_u[t][k] = u[tri[t][k]] + k_of[t][k];
    out.start_vertex = verts[start];
    for (int x : seam) out.seam.push_back(verts[x]);
    auto oriented = [&](std::vector<int> loop) {
        // Rotate to begin at the loop's smallest u, ordered by increasing u.
        double turn = 0.0;
        for (size_t i = 0; i < loop.size(); ++i) {
            double d = out.u[loop[(i + 1) % loop.size()]] - out.u[loop[i]];
            d -= std::round(d);
            turn += d;
        }
        if (turn < 0) std::reverse(loop.begin(), loop.end());
        std::vector<int> mesh_loop;
        for (int x : loop) mesh_loop.push_back(verts[x]);
        return mesh_loop;
    };
    out.loop0 = oriented(loops[l0]);
    out.loop1 = oriented(loops[l1]);
    return out;
}

std::vector<SurfacePoint> map_to_surface(const Mesh& mesh, const CylinderParam& param,
                                         const std::vector<Eigen::Vector2d>& uv) {
    std::vector<SurfacePoint> out(uv.size());
    if (!param.ok) return out;
    const int nt = static_cast<int>(param.triangles.size());
    for (size_t q = 0; q < uv.size(); ++q) {
        const double qv = std::clamp(uv[q].y(), 0.0, 1.0);
        const double qu = wrap01(uv[q].x());
        double best_score = -std::numeric_limits<double>::infinity();
        SurfacePoint best;
        for (int t = 0; t < nt && !best.inside; ++t) {
            const auto& f = mesh.triangles[param.triangles[t]];
            double vv[3];
            for (int k = 0; k < 3; ++k) vv[k] = param.v[param.local_[f[k]]];
            if (qv < std::min({vv[0], vv[1], vv[2]}) - 1e-12 || qv > std::max({vv[0], vv[1], vv[2]}) + 1e-12)
                if (best_score > -1.0) continue;  // cheap reject once something reasonable exists
            const auto& cu = param.corner_u[t];
            for (int shift = -1; shift <= 2; ++shift) {
                const Eigen::Vector2d p(qu + shift, qv);
                const Eigen::Vector2d a(cu[0], vv[0]), b(cu[1], vv[1]), c(cu[2], vv[2]);
                const double det = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
                if (std::abs(det) < 1e-300) continue;
                const double l1 = ((p - a).x() * (c - a).y() - (p - a).y() * (c - a).x()) / det;
                const double l2 = ((b - a).x() * (p - a).y() - (b - a).y() * (p - a).x()) / det;
                const Eigen::Vector3d bary(1.0 - l1 - l2, l1, l2);
                const double score = bary.minCoeff();
                if (score > best_score) {
                    best_score = score;
                    best.triangle = param.triangles[t];
                    best.bary = bary;
                    best.inside = score >= -1e-9;
                }
            }
        }
        if (best.triangle >= 0) {
            // Outside: clamp to the triangle.
            if (!best.inside) {
                best.bary = best.bary.cwiseMax(0.0);
                best.bary /= best.bary.sum();
            }
            const auto& f = mesh.triangles[best.triangle];
            best.position = best.bary[0] * mesh.positions[f[0]] + best.bary[1] * mesh.positions[f[1]] +
                            best.bary[2] * mesh.positions[f[2]];
        }
        out[q] = best;
    }
    return out;
}

std::vector<Eigen::Vector2d> vertex_uv(const CylinderParam& param, const std::vector<int>& mesh_vertices) {
    std::vector<Eigen::Vector2d> out;
    for (int m : mesh_vertices) {
        const int i = param.local_index(m);
        if (i < 0) continue;
        double u = param.u[i];
        if (!out.empty()) u += std::round(out.back().x() - u);
        out.emplace_back(u, param.v[i]);
    }
    return out;
}

std::array<std::vector<double>, 2> alignment_values(const std::vector<Vec3>& source_points,
                                                    const LocalFrame& source_frame,
                                                    const std::vector<Vec3>& target_points,
                                                    const LocalFrame& target_frame) {
    std::array<std::vector<Vec3>, 2> local;
    for (const Vec3& p : source_points) local[0].push_back(source_frame.axes.transpose() * (p - source_frame.origin));
    for (const Vec3& p : target_points) local[1].push_back(target_frame.axes.transpose() * (p - target_frame.origin));
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (const auto& set : local)
        for (const Vec3& p : set) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    int axis = 0;
    (hi - lo).maxCoeff(&axis);
    std::array<std::vector<double>, 2> out;
    for (int s = 0; s < 2; ++s)
        for (const Vec3& p : local[s]) out[s].push_back(p[axis]);
    return out;
}

double align_u_offset(const std::vector<double>& source_u, const std::vector<double>& source_values,
                      const std::vector<double>& target_u, const std::vector<double>& target_values,
                      const CylinderOptions& options) {
    if (source_u.empty() || target_u.empty()) return 0.0;
    // Target samples sorted by u (periodic).
    std::vector<std::pair<double, double>> samples;
    for (size_t i = 0; i < target_u.size(); ++i) samples.emplace_back(wrap01(target_u[i]), target_values[i]);
    std::sort(samples.begin(), samples.end());
    auto value_at = [&](double u) {
        u = wrap01(u);
        const auto it = std::upper_bound(samples.begin(), samples.end(), std::make_pair(u, std::numeric_limits<double>::infinity()));
        const auto& hi = it == samples.end() ? samples.front() : *it;
        const auto& lo = it == samples.begin() ? samples.back() : *(it - 1);
        double span = hi.first - lo.first, off = u - lo.first;
        if (span <= 0) span += 1.0;
        if (off < 0) off += 1.0;
        const double t = span > 0 ? std::clamp(off / span, 0.0, 1.0) : 0.0;
        return (1.0 - t) * lo.second + t * hi.second;
    };
    auto cost = [&](double uo) {
        double c = 0.0;
        for (size_t i = 0; i < source_u.size(); ++i) {
            const double d = source_values[i] - value_at(source_u[i] + uo);
            c += d * d;
        }
        return c;
    };
    const int samples_n = std::max(8, options.offset_samples);
    double best = 0.0, best_cost = std::numeric_limits<double>::infinity();
    for (int i = 0; i < samples_n; ++i) {
        const double uo = static_cast<double>(i) / samples_n;
        const double c = cost(uo);
        if (c < best_cost) best_cost = c, best = uo;
    }
    // Golden section on [best - h, best + h].
    const double h = 1.0 / samples_n, g = 0.5 * (std::sqrt(5.0) - 1.0);
    double a = best - h, b = best + h;
    double x1 = b - g * (b - a), x2 = a + g * (b - a), f1 = cost(x1), f2 = cost(x2);
    for (int it = 0; it < 40; ++it) {
        if (f1 < f2) b = x2, x2 = x1, f2 = f1, x1 = b - g * (b - a), f1 = cost(x1);
        else a = x1, x1 = x2, f1 = f2, x2 = a + g * (b - a), f2 = cost(x2);
    }
    const double refined = 0.5 * (a + b);
    return wrap01(cost(refined) <= best_cost ? refined : best);
}

}  // namespace segtransfer
