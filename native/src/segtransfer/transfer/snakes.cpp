#include "segtransfer/transfer/snakes.h"

#include "segtransfer/transfer/boundaries.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <string>

namespace segtransfer {

Vec3 snaxel_position(const Mesh& mesh, const Snaxel& s) {
    if (s.b < 0 || s.t <= 0.0) return mesh.positions[s.a];
    return (1.0 - s.t) * mesh.positions[s.a] + s.t * mesh.positions[s.b];
}

std::vector<Snaxel> snaxels_from_vertices(const std::vector<int>& loop) {
    std::vector<Snaxel> out;
    for (int v : loop) out.push_back(Snaxel{v, -1, 0.0});
    return out;
}

std::vector<Snaxel> snaxels_from_points(const Mesh& mesh, const std::vector<SurfacePoint>& points) {
    std::vector<Snaxel> out;
    for (const SurfacePoint& p : points) {
        if (p.triangle < 0) continue;
        const auto& f = mesh.triangles[p.triangle];
        // Onto the edge opposite the smallest barycentric coordinate.
        int k = 0;
        p.bary.minCoeff(&k);
        const int i = (k + 1) % 3, j = (k + 2) % 3;
        const double s = p.bary[i] + p.bary[j];
        const double t = s > 0 ? p.bary[j] / s : 0.0;
        out.push_back(t <= 0.0 ? Snaxel{f[i], -1, 0.0} : t >= 1.0 ? Snaxel{f[j], -1, 0.0} : Snaxel{f[i], f[j], t});
    }
    return out;
}

namespace {

// Periodic linear interpolation of uniform samples at fraction s of the loop.
double sample_at(const std::vector<double>& values, double s) {
    const int n = static_cast<int>(values.size());
    if (n == 0) return 0.0;
    s -= std::floor(s);
    const double x = s * n;
    const int i = static_cast<int>(std::floor(x)) % n;
    const double t = x - std::floor(x);
    return (1.0 - t) * values[i] + t * values[(i + 1) % n];
}

std::vector<double> arc_fractions(const std::vector<Vec3>& p) {
    const size_t n = p.size();
    std::vector<double> s(n, 0.0);
    double total = 0.0;
    for (size_t i = 1; i < n; ++i) s[i] = total += (p[i] - p[i - 1]).norm();
    total += n ? (p.front() - p.back()).norm() : 0.0;
    if (total > 0)
        for (double& x : s) x /= total;
    return s;
}

}  // namespace

SnakeReference make_snake_reference(const Mesh& source, const std::vector<int>& loop,
                                    const std::vector<double>& feature, const Vec3& centroid,
                                    const Vec3& normal, const Vec3& target_normal,
                                    const SnakeOptions& options) {
    SnakeReference ref;
    ref.target_normal = target_normal.normalized();
    std::vector<Vec3> p;
    for (int v : loop) p.push_back(source.positions[v]);
    const std::vector<double> s = arc_fractions(p);
    const double scale = bounding_box_diagonal(source);
    const int n = std::max(8, options.reference_samples);
    const size_t m = loop.size();
    size_t k = 0;
    for (int i = 0; i < n && m > 0; ++i) {
        const double q = static_cast<double>(i) / n;
        while (k + 1 < m && s[k + 1] <= q) ++k;
        const double s0 = s[k], s1 = k + 1 < m ? s[k + 1] : 1.0;
        const double t = s1 > s0 ? (q - s0) / (s1 - s0) : 0.0;
        const int a = loop[k], b = loop[(k + 1) % m];
        const Vec3 x = (1 - t) * source.positions[a] + t * source.positions[b];
        ref.offset.push_back((x - centroid).dot(normal.normalized()) / scale);
        ref.feature.push_back((1 - t) * feature[a] + t * feature[b]);
    }
    return ref;
}

SnakeResult refine_boundary(const Mesh& mesh, const MeshTopology& topo, const std::vector<double>& feature,
                            const std::vector<Snaxel>& initial, const SnakeReference& ref,
                            double geodesic_diameter, const SnakeOptions& options,
                            const Progress& progress, Report& report) {
    StageTimer timer(report, "transfer.snakes");
    SnakeResult out;
    out.snaxels = initial;
    const int n = static_cast<int>(initial.size());
    auto finish = [&](double residual) {
        out.positions.clear();
        out.nearest_vertices.clear();
        for (const Snaxel& s : out.snaxels) {
            out.positions.push_back(snaxel_position(mesh, s));
            out.nearest_vertices.push_back(s.b < 0 || s.t < 0.5 ? s.a : s.b);
        }
        out.residual = residual;
        report.add_counter("snakes.iterations", out.iterations);
        return out;
    };
    if (n < 3) {
        report.warn("snake_too_short", "a boundary with fewer than 3 snaxels is not refined", "transfer.snakes");
        return finish(0.0);
    }
    const double scale = topo.bbox_diagonal > 0 ? topo.bbox_diagonal : bounding_box_diagonal(mesh);
    const double range = options.search_range * (geodesic_diameter > 0 ? geodesic_diameter : scale);
    const double delta = options.step * topo.mean_edge_length;
    // Flat region of the feature (the thesis' f_M +- f_SD).
    double mean = 0.0, var = 0.0;
    for (double f : feature) mean += f;
    mean /= std::max<size_t>(1, feature.size());
    for (double f : feature) var += (f - mean) * (f - mean);
    const double sd = std::sqrt(var / std::max<size_t>(1, feature.size()));
    const double flat_lo = mean - options.flat_deviations * sd, flat_hi = mean + options.flat_deviations * sd;
    auto flat = [&](double f) { return f >= flat_lo && f <= flat_hi; };
    auto feature_at = [&](const Snaxel& s) {
        return s.b < 0 ? feature[s.a] : (1 - s.t) * feature[s.a] + s.t * feature[s.b];
    };
    auto normalised = [](Snaxel s) {
        if (s.b < 0) return Snaxel{s.a, -1, 0.0};
        if (s.t <= 1e-12) return Snaxel{s.a, -1, 0.0};
        if (s.t >= 1.0 - 1e-12) return Snaxel{s.b, -1, 0.0};
        return s;
    };
    auto candidates = [&](const Snaxel& s) {
        std::vector<Snaxel> c{s};
        if (s.b < 0) {
            for (int i = topo.vertex_neighbor_start[s.a]; i < topo.vertex_neighbor_start[s.a + 1]; ++i) {
                const int w = topo.vertex_neighbors[i];
                const double len = (mesh.positions[w] - mesh.positions[s.a]).norm();
                if (len > 0) c.push_back(normalised(Snaxel{s.a, w, std::min(1.0, delta / len)}));
            }
        } else {
            const double len = (mesh.positions[s.b] - mesh.positions[s.a]).norm();
            const double dt = len > 0 ? delta / len : 1.0;
            c.push_back(normalised(Snaxel{s.a, s.b, std::max(0.0, s.t - dt)}));
            c.push_back(normalised(Snaxel{s.a, s.b, std::min(1.0, s.t + dt)}));
        }
        return c;
    };

    std::vector<double> dist(mesh.vertex_count(), std::numeric_limits<double>::infinity());
    std::vector<int> touched;
    double residual = 0.0;
    for (out.iterations = 0; out.iterations < options.max_iterations;) {
        progress.check();
        ++out.iterations;
        std::vector<Vec3> pos(n);
        for (int i = 0; i < n; ++i) pos[i] = snaxel_position(mesh, out.snaxels[i]);
        FittingPlane plane = fit_plane(pos);
        if (plane.normal.dot(ref.target_normal) < 0) plane.normal = -plane.normal;
        const std::vector<double> frac = arc_fractions(pos);
        // Adjacent vertex list: vertices within the searching range of the snake (Dijkstra on
        // edges from the snaxels' end vertices).
        for (int v : touched) dist[v] = std::numeric_limits<double>::infinity();
        touched.clear();
        using Item = std::pair<double, int>;
        std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
        auto seed = [&](int v, double d) {
            if (d < dist[v]) {
                if (dist[v] == std::numeric_limits<double>::infinity()) touched.push_back(v);
                dist[v] = d;
                queue.push({d, v});
            }
        };
        for (int i = 0; i < n; ++i) {
            const Snaxel& s = out.snaxels[i];
            seed(s.a, (mesh.positions[s.a] - pos[i]).norm());
            if (s.b >= 0) seed(s.b, (mesh.positions[s.b] - pos[i]).norm());
        }
        while (!queue.empty()) {
            const auto [d, v] = queue.top();
            queue.pop();
            if (d > dist[v] || d > range) continue;
            for (int k = topo.vertex_neighbor_start[v]; k < topo.vertex_neighbor_start[v + 1]; ++k) {
                const int w = topo.vertex_neighbors[k];
                const double nd = d + (mesh.positions[w] - mesh.positions[v]).norm();
                if (nd <= range) seed(w, nd);
            }
        }
        // Per snaxel: the source point's values and the feature target vertex (or none).
        std::vector<int> goal(n, -1);
        std::vector<double> ref_offset(n);
        int found = 0;
        for (int i = 0; i < n; ++i) {
            ref_offset[i] = sample_at(ref.offset, frac[i]);
            const double fs = sample_at(ref.feature, frac[i]);
            if (flat(fs) && flat(feature_at(out.snaxels[i]))) continue;  // the flat-region rule
            double best = std::numeric_limits<double>::infinity();
            for (int v : touched) {
                if (dist[v] > range || std::abs(feature[v] - fs) >= options.feature_threshold) continue;
                const double d = (mesh.positions[v] - pos[i]).squaredNorm();
                if (d < best) best = d, goal[i] = v;
            }
            found += goal[i] >= 0;
        }
        const double wf = static_cast<double>(found) / n;  // the dynamic weight w_f
        out.feature_weight = wf;
        auto energy = [&](int i, const Snaxel& c) {
            const Vec3 p = snaxel_position(mesh, c);
            const double e_shape = std::abs((p - plane.centroid).dot(plane.normal) / scale - ref_offset[i]);
            const double e_feature = goal[i] < 0 ? 1.0 : (mesh.positions[goal[i]] - p).norm() / range;
            return wf * e_feature + (1.0 - wf) * e_shape;
        };
        int moved = 0;
        residual = 0.0;
        std::vector<Snaxel> next = out.snaxels;
        for (int i = 0; i < n; ++i) {
            double best = energy(i, out.snaxels[i]);
            for (const Snaxel& c : candidates(out.snaxels[i])) {
                const double e = energy(i, c);
                if (e < best - 1e-12) best = e, next[i] = c;
            }
            residual += best;
            moved += next[i].a != out.snaxels[i].a || next[i].b != out.snaxels[i].b || next[i].t != out.snaxels[i].t;
        }
        out.snaxels = std::move(next);
        residual /= n;
        if (moved == 0) {
            out.converged = true;
            break;
        }
    }
    if (!out.converged)
        report.warn("snake_iteration_bound",
                    "the snake did not settle within " + std::to_string(options.max_iterations) +
                        " iterations; its last position is used", "transfer.snakes");
    return finish(residual);
}

}  // namespace segtransfer
