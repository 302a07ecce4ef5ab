#include "segtransfer/analysis/msp_gradient.h"

#include "segtransfer/analysis/vertex_sampling.h"

#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace segtransfer {

namespace {

// Length of the part of segment a-b inside the ball (c, r) when a is inside.
double inside_length(const Vec3& a, const Vec3& b, const Vec3& c, double r) {
    const Vec3 d = b - a;
    const double len = d.norm();
    if (!(len > 0.0)) return 0.0;
    const Vec3 u = d / len;
    const Vec3 m = a - c;
    // |m + t u|^2 = r^2, the positive root.
    const double bq = m.dot(u);
    const double cq = m.squaredNorm() - r * r;
    const double disc = std::max(0.0, bq * bq - cq);
    const double t = -bq + std::sqrt(disc);
    return std::clamp(t, 0.0, len);
}

}  // namespace

std::vector<double> compute_msp_gradient(const Mesh& mesh, const MeshTopology& topo,
                                         const std::vector<double>& msp, double radius,
                                         const Progress& progress, int skip_hops) {
    const int nv = mesh.vertex_count();
    const double r = std::max(radius, 1.5 * topo.mean_edge_length);
    const double r2 = r * r;
    std::vector<double> out(nv, 0.0);
    std::vector<char> evaluated = spaced_vertices(topo, nv, skip_hops);
    struct Scratch {
        std::vector<int> stamp, stack;
    };
    tbb::enumerable_thread_specific<Scratch> scratch;
    tbb::parallel_for(tbb::blocked_range<int>(0, nv, 256), [&](const tbb::blocked_range<int>& range) {
        if (progress.cancelled()) return;
        Scratch& s = scratch.local();
        if (s.stamp.empty()) s.stamp.assign(nv, -1);
        std::vector<int>& stamp = s.stamp;
        std::vector<int>& stack = s.stack;
        for (int p = range.begin(); p < range.end(); ++p) {
            if (!evaluated[p]) continue;
            const Vec3& c = mesh.positions[p];
            Vec3 sum = Vec3::Zero();
            double area = 0.0;
            stack.clear();
            stack.push_back(p);
            stamp[p] = p;
            while (!stack.empty()) {
                const int a = stack.back();
                stack.pop_back();
                area += topo.vertex_areas[a];
                const Vec3& pa = mesh.positions[a];
                for (int k = topo.vertex_neighbor_start[a]; k < topo.vertex_neighbor_start[a + 1]; ++k) {
                    const int b = topo.vertex_neighbors[k];
                    const Vec3& pb = mesh.positions[b];
                    const Vec3 e = pb - pa;
                    const double len = e.norm();
                    if (!(len > 0.0)) continue;
                    const bool b_inside = (pb - c).squaredNorm() < r2;
                    double part;
                    if (b_inside) {
                        if (b < a) {
                            // Counted from b's side (b is inside, so it is or will be visited).
                            if (stamp[b] != p) stamp[b] = p, stack.push_back(b);
                            continue;
                        }
                        part = len;
                        if (stamp[b] != p) stamp[b] = p, stack.push_back(b);
                    } else {
                        part = inside_length(pa, pb, c, r);
                    }
                    // (MSP(e_i) - MSP(e_j)) e_unit |e ∩ B|: independent of the edge's direction.
                    sum += (msp[a] - msp[b]) * part / len * e;
                }
            }
            out[p] = area > 0.0 ? sum.norm() / area : 0.0;
        }
    });
    progress.check();
    if (skip_hops > 0)
        fill_breadth_first(topo, evaluated, [&](int v, const std::vector<int>& nbs) {
            double sum = 0.0;
            for (int nb : nbs) sum += out[nb];
            out[v] = sum / static_cast<double>(nbs.size());
        });
    return out;
}

}  // namespace segtransfer
