#include "segtransfer/skeleton/contraction.h"

#include "segtransfer/core/errors.h"

#include <Eigen/Core>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <queue>
#include <string>

namespace segtransfer {

std::vector<Vec3> shrink_by_msp(const Mesh& mesh, const SurfaceFunctions& f,
                                int smoothing_iterations) {
    const int nv = mesh.vertex_count();
    const MeshTopology& topo = f.topology;
    std::vector<Vec3> q(nv);
    for (int v = 0; v < nv; ++v) {
        q[v] = mesh.positions[v] - f.local_radius(v) * f.normals[v];
    }
    std::vector<Vec3> next(nv);
    for (int it = 0; it < smoothing_iterations; ++it) {
        for (int v = 0; v < nv; ++v) {
            const int b = topo.vertex_neighbor_start[v], e = topo.vertex_neighbor_start[v + 1];
            if (b == e) {
                next[v] = q[v];
                continue;
            }
            Vec3 mean = Vec3::Zero();
            for (int k = b; k < e; ++k) mean += q[topo.vertex_neighbors[k]];
            next[v] = 0.5 * q[v] + 0.5 * mean / (e - b);
        }
        q.swap(next);
    }
    return q;
}

namespace {

using Mat4 = Eigen::Matrix4d;
using Vec4 = Eigen::Vector4d;

// Au et al. 2008 eq. 4: sum over edges of K^T K, where |K (p, 1)|^2 is the squared distance of
// p from the line through the edge.
Mat4 line_quadric(const Vec3& from, const Vec3& to) {
    Mat4 k = Mat4::Zero();
    const Vec3 e = to - from;
    const double len = e.norm();
    if (!(len > 0.0)) return k;
    const Vec3 a = e / len;
    const Vec3 b = a.cross(from);
    Eigen::Matrix<double, 3, 4> m;
    m << 0.0, -a.z(), a.y(), -b.x(),  //
        a.z(), 0.0, -a.x(), -b.y(),   //
        -a.y(), a.x(), 0.0, -b.z();
    return m.transpose() * m;
}

class Collapser {
public:
    Collapser(const Mesh& mesh, const std::vector<Vec3>& shrunk, double wa, double wb)
        : n_(mesh.vertex_count()), wa_(wa), wb_(wb), p_(shrunk) {
        q_.assign(n_, Mat4::Zero());
        nbr_.resize(n_);
        vf_.resize(n_);
        faces_ = mesh.triangles;
        face_alive_.assign(faces_.size(), 1);
        alive_.assign(n_, 1);
        parent_.resize(n_);
        for (int v = 0; v < n_; ++v) parent_[v] = v;
        version_.assign(n_, 0);
        ring_.assign(n_, 0.0);
        mark_.assign(n_, -1);
        for (int t = 0; t < static_cast<int>(faces_.size()); ++t)
            for (int v : faces_[t]) vf_[v].push_back(t);
        for (const auto& f : faces_)
            for (int i = 0; i < 3; ++i) add_neighbor(f[i], f[(i + 1) % 3]);
        for (int v = 0; v < n_; ++v) {
            for (int u : nbr_[v]) q_[v] += line_quadric(p_[v], p_[u]);
            update_ring(v);
        }
        alive_faces_ = static_cast<long>(faces_.size());
    }

    void run(const Progress& progress, Report& report) {
        for (int v = 0; v < n_; ++v) schedule(v);
        long collapses = 0;
        while (!heap_.empty() && alive_faces_ > 0) {
            const Entry e = heap_.top();
            heap_.pop();
            if (!alive_[e.from] || version_[e.from] != e.version) continue;
            if ((++collapses & 4095) == 0) progress.check();
            collapse(e.from, e.to);
        }
        if (alive_faces_ > 0)  // cannot happen: every face keeps a scheduled edge
            report.warn("skeleton_contraction_incomplete",
                        std::to_string(alive_faces_) + " triangles were left after contraction",
                        "skeleton");
        report.set_counter("skeleton.collapses", static_cast<double>(collapses));
    }

    CurveGraph graph() const {
        CurveGraph g;
        std::vector<int> index(n_, -1);
        for (int v = 0; v < n_; ++v)
            if (alive_[v]) {
                index[v] = static_cast<int>(g.position.size());
                g.position.push_back(p_[v]);
            }
        g.owned.resize(g.position.size());
        g.adjacent.resize(g.position.size());
        std::vector<int> owner = parent_;
        for (int v = 0; v < n_; ++v) {
            int r = v;
            while (owner[r] != r) r = owner[r];
            for (int x = v; owner[x] != r;) {  // path compression
                const int next = owner[x];
                owner[x] = r;
                x = next;
            }
            g.owned[index[r]].push_back(v);
        }
        for (int v = 0; v < n_; ++v)
            if (alive_[v])
                for (int u : nbr_[v]) g.adjacent[index[v]].push_back(index[u]);
        return g;
    }

private:
    struct Entry {
        double cost;
        int from, to;
        int version;
        bool operator<(const Entry& o) const {  // priority_queue pops the largest: invert
            if (cost != o.cost) return cost > o.cost;
            return from > o.from;
        }
    };

    void add_neighbor(int a, int b) {
        if (a == b) return;
        auto& na = nbr_[a];
        if (std::find(na.begin(), na.end(), b) == na.end()) {
            na.push_back(b);
            nbr_[b].push_back(a);
        }
    }

    static void erase_value(std::vector<int>& v, int x) {
        auto it = std::find(v.begin(), v.end(), x);
        if (it != v.end()) {
            *it = v.back();
            v.pop_back();
        }
    }

    void update_ring(int v) {
        double s = 0.0;
        for (int u : nbr_[v]) s += (p_[v] - p_[u]).norm();
        ring_[v] = s;
    }

    double cost(int from, int to) const {
        const Vec4 h(p_[to].x(), p_[to].y(), p_[to].z(), 1.0);
        const double shape = h.dot((q_[from] + q_[to]) * h);
        const double sampling = (p_[from] - p_[to]).norm() * ring_[from];
        return wa_ * std::max(0.0, shape) + wb_ * sampling;
    }

    // Pushes the cheapest collapse out of v over an edge that still has a triangle.
    void schedule(int v) {
        ++version_[v];
        if (!alive_[v]) return;
        ++stamp_;
        for (int t : vf_[v])
            if (face_alive_[t])
                for (int u : faces_[t]) mark_[u] = stamp_;
        double best = std::numeric_limits<double>::infinity();
        int target = -1;
        for (int u : nbr_[v]) {
            if (mark_[u] != stamp_) continue;  // edge without triangles: a skeleton edge
            const double c = cost(v, u);
            if (c < best || (c == best && u < target)) best = c, target = u;
        }
        if (target >= 0) heap_.push({best, v, target, version_[v]});
    }

    void collapse(int i, int j) {
        parent_[i] = j;
        alive_[i] = 0;
        // Triangles: those on edge i-j vanish, the others move to j unless j already has the
        // same triangle (then the copy vanishes).
        auto& fj = vf_[j];
        fj.erase(std::remove_if(fj.begin(), fj.end(), [&](int t) { return !face_alive_[t]; }), fj.end());
        for (int t : vf_[i]) {
            if (!face_alive_[t]) continue;
            auto& f = faces_[t];
            if (f[0] == j || f[1] == j || f[2] == j) {
                face_alive_[t] = 0;
                --alive_faces_;
                continue;
            }
            for (int& v : f)
                if (v == i) v = j;
            bool duplicate = false;
            for (int s : fj) {
                if (!face_alive_[s]) continue;
                const auto& g = faces_[s];
                int shared = 0;
                for (int a : f)
                    shared += (a == g[0] || a == g[1] || a == g[2]);
                if (shared == 3) {
                    duplicate = true;
                    break;
                }
            }
            if (duplicate) {
                face_alive_[t] = 0;
                --alive_faces_;
            } else {
                fj.push_back(t);
            }
        }
        vf_[i].clear();
        vf_[i].shrink_to_fit();
        // Edges.
        erase_value(nbr_[j], i);
        for (int k : nbr_[i]) {
            if (k == j) continue;
            erase_value(nbr_[k], i);
            add_neighbor(j, k);
        }
        nbr_[i].clear();
        nbr_[i].shrink_to_fit();
        q_[j] += q_[i];
        update_ring(j);
        for (int k : nbr_[j]) update_ring(k);
        schedule(j);
        for (int k : nbr_[j]) schedule(k);
    }

    int n_;
    double wa_, wb_;
    std::vector<Vec3> p_;
    std::vector<Mat4, Eigen::aligned_allocator<Mat4>> q_;
    std::vector<std::vector<int>> nbr_;
    std::vector<std::vector<int>> vf_;
    std::vector<std::array<int, 3>> faces_;
    std::vector<char> face_alive_;
    std::vector<char> alive_;
    std::vector<int> parent_;
    std::vector<int> version_;
    std::vector<double> ring_;
    std::vector<int> mark_;
    int stamp_ = 0;
    long alive_faces_ = 0;
    std::priority_queue<Entry> heap_;
};

}  // namespace

CurveGraph contract_to_curve(const Mesh& mesh, const std::vector<Vec3>& shrunk, double shape_weight,
                             double sampling_weight, const Progress& progress, Report& report) {
    ST_ASSERT(static_cast<int>(shrunk.size()) == mesh.vertex_count(), "one shrunk point per vertex");
    Collapser c(mesh, shrunk, shape_weight, sampling_weight);
    c.run(progress, report);
    return c.graph();
}

Contraction contract_surface(const Mesh& mesh, const SurfaceFunctions& functions,
                             const SkeletonOptions& options, const Progress& progress, Report& report) {
    Contraction out;
    {
        StageTimer timer(report, "skeleton.shrink");
        out.shrunk = shrink_by_msp(mesh, functions, options.shrink_smoothing_iterations);
    }
    progress.check();
    StageTimer timer(report, "skeleton.contract");
    out.graph = contract_to_curve(mesh, out.shrunk, options.shape_weight, options.sampling_weight,
                                  progress, report);
    return out;
}

}  // namespace segtransfer
