#include "segtransfer/transfer/cutting_region.h"

#include "segtransfer/align/embree_scene.h"
#include "segtransfer/core/errors.h"
#include "segtransfer/core/rotation.h"

#include <Eigen/Geometry>
#include <Eigen/SVD>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <queue>
#include <string>
#include <unordered_map>

namespace segtransfer {

// ---------------------------------------------------------------------------------------------
// Ray casting (Embree, float coordinates relative to the bounding-box centre, as align/ does).

struct RayMesh::Impl {
    const Mesh* mesh = nullptr;
    const MeshTopology* topology = nullptr;
    std::vector<Vec3> centroids;
    std::unique_ptr<EmbreeScene> embree;
};

RayMesh::RayMesh(const Mesh& mesh, const MeshTopology& topology) : impl_(std::make_unique<Impl>()) {
    Impl& m = *impl_;
    m.mesh = &mesh;
    m.topology = &topology;
    m.centroids.resize(mesh.triangles.size());
    for (int t = 0; t < mesh.triangle_count(); ++t) m.centroids[t] = triangle_centroid(mesh, t);
    if (mesh.triangles.empty()) throw InputError("a cutting region needs a mesh with triangles");
    m.embree = std::make_unique<EmbreeScene>(mesh.positions, mesh.triangles, nullptr,
                                             "build the ray-casting structure of a cutting region");
}

RayMesh::~RayMesh() = default;

const Mesh& RayMesh::mesh() const { return *impl_->mesh; }
const MeshTopology& RayMesh::topology() const { return *impl_->topology; }
const std::vector<Vec3>& RayMesh::centroids() const { return impl_->centroids; }

namespace {

Vec3 any_unit_orthogonal(const Vec3& x) {
    const Vec3 a = std::abs(x.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
    return (a - a.dot(x) * x).normalized();
}

RayMesh::Hit cast_once(const RayMesh::Impl& m, const Vec3& origin, const Vec3& d, double max_distance) {
    RayMesh::Hit hit;
    const EmbreeScene::RayHit h = m.embree->intersect(origin, d, 0.0, max_distance);
    if (h.primitive < 0) return hit;
    hit.triangle = h.primitive;
    hit.distance = h.distance;
    hit.point = origin + hit.distance * d;
    return hit;
}

}  // namespace

RayMesh::Hit RayMesh::cast(const Vec3& origin, const Vec3& direction, double max_distance) const {
    const double len = direction.norm();
    if (!(len > 0.0) || !std::isfinite(len) || !origin.allFinite()) return {};
    const Vec3 d = direction / len;
    Hit hit = cast_once(*impl_, origin, d, max_distance);
    if (hit.triangle >= 0) return hit;
    // Embree's float test can let a ray through exactly at a shared edge or vertex: try again,
    // turned by a hair in two directions across the ray (one of them may run along the edge).
    const Vec3 e1 = any_unit_orthogonal(d), e2 = d.cross(e1);
    for (const Vec3& e : {e1, e2, Vec3(-e1 - e2)}) {
        hit = cast_once(*impl_, origin, (d + 1e-4 * e).normalized(), max_distance);
        if (hit.triangle >= 0) return hit;
    }
    return hit;
}

// ---------------------------------------------------------------------------------------------
// Skeleton paths.

SkeletonPath make_skeleton_path(const Skeleton& skeleton, const std::vector<int>& nodes) {
    SkeletonPath p;
    p.nodes = nodes;
    p.arc.assign(nodes.size(), 0.0);
    for (size_t i = 1; i < nodes.size(); ++i)
        p.arc[i] = p.arc[i - 1] +
                   (skeleton.nodes[nodes[i]].position - skeleton.nodes[nodes[i - 1]].position).norm();
    return p;
}

namespace {

// Segment index and fraction inside it of arc length s along the path.
std::pair<int, double> locate(const SkeletonPath& path, double s) {
    const int n = static_cast<int>(path.nodes.size());
    if (n < 2 || path.arc.size() != path.nodes.size()) return {0, 0.0};
    s = std::clamp(s, 0.0, path.length());
    int i = static_cast<int>(std::upper_bound(path.arc.begin(), path.arc.end(), s) - path.arc.begin()) - 1;
    i = std::clamp(i, 0, n - 2);
    const double seg = path.arc[i + 1] - path.arc[i];
    return {i, seg > 0.0 ? (s - path.arc[i]) / seg : 0.0};
}

Vec3 point_at_arc(const Skeleton& s, const SkeletonPath& path, double arc) {
    if (path.nodes.empty()) return Vec3::Zero();
    if (path.nodes.size() == 1) return s.nodes[path.nodes[0]].position;
    const auto [i, f] = locate(path, arc);
    return (1.0 - f) * s.nodes[path.nodes[i]].position + f * s.nodes[path.nodes[i + 1]].position;
}

Vec3 any_orthogonal(const Vec3& x) { return any_unit_orthogonal(x); }

// Smallest rotation taking unit a onto unit b.
Eigen::Matrix3d rotation_between(const Vec3& a, const Vec3& b) {
    return Eigen::Quaterniond::FromTwoVectors(a, b).toRotationMatrix();
}

// Orthonormal right-handed frame with x along `x` and y as close as possible to `y_hint`.
Eigen::Matrix3d frame_axes(const Vec3& x, const Vec3& y_hint) {
    Vec3 y = y_hint - y_hint.dot(x) * x;
    if (!(y.norm() > 1e-9)) y = any_orthogonal(x);
    y.normalize();
    const Vec3 z = x.cross(y).normalized();
    Eigen::Matrix3d axes;
    axes.col(0) = x;
    axes.col(1) = z.cross(x).normalized();
    axes.col(2) = z;
    return axes;
}

// Proper rotation R minimising sum w_i |R p_i - q_i|^2 (Kabsch).
Eigen::Matrix3d fit_rotation(const std::vector<Vec3>& p, const std::vector<Vec3>& q,
                             const std::vector<double>& w) {
    Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
    for (size_t i = 0; i < p.size(); ++i) h += w[i] * q[i] * p[i].transpose();
    return nearest_proper_rotation(h);
}

}  // namespace

namespace {

void check_path(const SkeletonPath& path) {
    ST_ASSERT(path.arc.size() == path.nodes.size(), "a SkeletonPath must come from make_skeleton_path");
}

}  // namespace

Vec3 path_point(const Skeleton& skeleton, const SkeletonPath& path, double ratio) {
    check_path(path);
    return point_at_arc(skeleton, path, std::clamp(ratio, 0.0, 1.0) * path.length());
}

double path_radius(const Skeleton& skeleton, const SkeletonPath& path, double ratio) {
    check_path(path);
    if (path.nodes.empty()) return 0.0;
    if (path.nodes.size() == 1) return skeleton.nodes[path.nodes[0]].radius;
    const auto [i, f] = locate(path, std::clamp(ratio, 0.0, 1.0) * path.length());
    return (1.0 - f) * skeleton.nodes[path.nodes[i]].radius + f * skeleton.nodes[path.nodes[i + 1]].radius;
}

double path_ratio_of(const Skeleton& skeleton, const SkeletonPath& path, const Vec3& p,
                     double* distance) {
    check_path(path);
    double best = std::numeric_limits<double>::infinity(), best_arc = 0.0;
    if (path.nodes.size() == 1) best = (skeleton.nodes[path.nodes[0]].position - p).norm();
    for (size_t i = 0; i + 1 < path.nodes.size(); ++i) {
        const Vec3& a = skeleton.nodes[path.nodes[i]].position;
        const Vec3& b = skeleton.nodes[path.nodes[i + 1]].position;
        const Vec3 ab = b - a;
        const double len2 = ab.squaredNorm();
        const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
        const double d = (a + t * ab - p).norm();
        if (d < best) {
            best = d;
            best_arc = path.arc[i] + t * (path.arc[i + 1] - path.arc[i]);
        }
    }
    if (distance) *distance = best;
    return path.length() > 0.0 ? best_arc / path.length() : 0.0;
}

Vec3 path_direction(const Skeleton& skeleton, const SkeletonPath& path, double ratio, double reach) {
    check_path(path);
    const double len = path.length();
    if (!(len > 0.0)) return Vec3::UnitX();
    reach = std::clamp(reach, 1e-9 * len, len);
    const double s = std::clamp(ratio, 0.0, 1.0) * len;
    Vec3 d;
    if (s + reach <= len)
        d = point_at_arc(skeleton, path, s + reach) - point_at_arc(skeleton, path, s);
    else
        d = point_at_arc(skeleton, path, len) - point_at_arc(skeleton, path, std::max(0.0, len - reach));
    return d.norm() > 0.0 ? Vec3(d.normalized()) : Vec3::UnitX();
}

namespace {

double reach_at(const Skeleton& s, const SkeletonPath& path, double ratio,
                const CuttingRegionOptions& o) {
    double spacing = path.nodes.size() > 1 ? path.length() / (path.nodes.size() - 1) : 0.0;
    return std::max(o.frame_reach * path_radius(s, path, ratio), 2.0 * spacing);
}

}  // namespace

FramePair consistent_frames(const Skeleton& source, const SkeletonPath& source_path,
                            double source_ratio, const Skeleton& target,
                            const SkeletonPath& target_path, double target_ratio,
                            const std::vector<std::pair<SkeletonPath, SkeletonPath>>& others,
                            const CuttingRegionOptions& options) {
    // Step 1-2: the frame at the source start node, y from the other paths there.
    const Vec3 xs = path_direction(source, source_path, 0.0, reach_at(source, source_path, 0.0, options));
    const Vec3 xt = path_direction(target, target_path, 0.0, reach_at(target, target_path, 0.0, options));
    std::vector<Vec3> p{xs}, q{xt};
    std::vector<double> w{1.0};
    Vec3 ys_hint = Vec3::Zero();
    for (const auto& [so, to] : others) {
        if (so.nodes.size() < 2 || to.nodes.size() < 2) continue;
        const Vec3 a = path_direction(source, so, 0.0, reach_at(source, so, 0.0, options));
        const Vec3 b = path_direction(target, to, 0.0, reach_at(target, to, 0.0, options));
        p.push_back(a);
        q.push_back(b);
        w.push_back(1.0);
        // The other direction least parallel to x fixes y best.
        if (ys_hint.isZero() || std::abs(a.dot(xs)) < std::abs(ys_hint.normalized().dot(xs)))
            ys_hint = a;
    }
    FramePair out;
    out.constrained = p.size() >= 2 && (ys_hint - ys_hint.dot(xs) * xs).norm() > 1e-3;
    const Eigen::Matrix3d ms = frame_axes(xs, out.constrained ? ys_hint : any_orthogonal(xs));
    // Step 3: carry the source frame to the target by the fitted rotation (x and the other
    // paths), else by the smallest rotation taking x_s onto x_t.
    const Eigen::Matrix3d r = out.constrained ? fit_rotation(p, q, w) : rotation_between(xs, xt);
    Eigen::Matrix3d mt = r * ms;
    // Step 4: align x with the target path's own direction.
    mt = rotation_between(mt.col(0).normalized(), xt) * mt;
    // Step 5: move both to their link points, turning them with the local direction.
    auto move = [&](const Skeleton& s, const SkeletonPath& path, double ratio, const Vec3& x0,
                    const Eigen::Matrix3d& axes) {
        LocalFrame f;
        f.origin = path_point(s, path, ratio);
        const Vec3 x1 = path_direction(s, path, ratio, reach_at(s, path, ratio, options));
        f.axes = rotation_between(x0, x1) * axes;
        return f;
    };
    out.source = move(source, source_path, source_ratio, xs, ms);
    out.target = move(target, target_path, target_ratio, xt, mt);
    return out;
}

Vec3 transfer_normal(const Vec3& source_normal, const FramePair& frames) {
    // M maps world -> local: M = axes^T; M_t^-1 = axes_t.
    return (frames.target.axes * (frames.source.axes.transpose() * source_normal)).normalized();
}

// ---------------------------------------------------------------------------------------------
// Ray sampling, dual-graph joining, expansion.

namespace {

struct Rays {
    std::vector<Vec3> directions;  // unit, in the plane
    int start_axis = 0;
};

Rays make_rays(const LocalFrame& frame, const Vec3& normal, int count, int start_axis) {
    Rays r;
    if (start_axis < 0) {  // the longest projected axis
        double best = -1.0;
        for (int k = 0; k < 3; ++k) {
            const Vec3 a = frame.axes.col(k);
            const double len = (a - a.dot(normal) * normal).norm();
            if (len > best + 1e-12) best = len, r.start_axis = k;
        }
    } else {
        r.start_axis = start_axis;
    }
    Vec3 a = frame.axes.col(r.start_axis);
    a -= a.dot(normal) * normal;
    if (!(a.norm() > 1e-9)) a = any_orthogonal(normal);
    a.normalize();
    const Vec3 b = normal.cross(a).normalized();
    for (int i = 0; i < count; ++i) {
        const double angle = 2.0 * M_PI * i / count;
        r.directions.push_back(std::cos(angle) * a + std::sin(angle) * b);
    }
    return r;
}

// Distance along the in-plane ray (origin o, unit direction d) to the projected loop: the
// farthest crossing; without one, the loop's support in that direction (if positive), else -1.
double ray_loop_length(const Mesh& mesh, const std::vector<int>& loop, const Vec3& o,
                       const Vec3& d, const Vec3& normal) {
    const Vec3 e = normal.cross(d);  // in-plane, orthogonal to d
    double best = -1.0, support = -1.0;
    const size_t n = loop.size();
    for (size_t i = 0; i < n; ++i) {
        const Vec3 p = mesh.positions[loop[i]] - o, q = mesh.positions[loop[(i + 1) % n]] - o;
        const double pa = p.dot(d), pb = p.dot(e), qa = q.dot(d), qb = q.dot(e);
        support = std::max(support, pa);
        if ((pb > 0.0) == (qb > 0.0)) continue;  // the segment does not cross the ray's line
        const double t = pb / (pb - qb);
        const double along = pa + t * (qa - pa);
        if (along > 0.0) best = std::max(best, along);
    }
    return best > 0.0 ? best : (support > 0.0 ? support : -1.0);
}

// Dual-graph Dijkstra from triangle a to triangle b (centroid distances); the triangles of the
// path, a and b included; empty when b is not reached within `max_faces` settled faces.
std::vector<int> dual_path(const RayMesh& rm, int a, int b, int max_faces) {
    if (a == b) return {a};
    const auto& topo = rm.topology();
    const auto& c = rm.centroids();
    const int nt = static_cast<int>(c.size());
    // Sparse bookkeeping: only touched faces are stored.
    std::vector<std::pair<int, double>> touched;  // (face, distance)
    std::unordered_map<int, std::pair<double, int>> best;  // face -> (distance, previous)
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
    best[a] = {0.0, -1};
    heap.push({0.0, a});
    int settled = 0;
    while (!heap.empty() && settled < max_faces) {
        const auto [d, t] = heap.top();
        heap.pop();
        if (d > best[t].first) continue;
        ++settled;
        if (t == b) break;
        for (int k = 0; k < 3; ++k) {
            const int u = topo.triangle_neighbors[t][k];
            if (u < 0 || u >= nt) continue;
            const double nd = d + (c[u] - c[t]).norm();
            auto it = best.find(u);
            if (it == best.end() || nd < it->second.first) {
                best[u] = {nd, t};
                heap.push({nd, u});
            }
        }
    }
    if (!best.count(b)) return {};
    std::vector<int> path;
    for (int t = b; t >= 0 && static_cast<int>(path.size()) <= nt; t = best[t].second) path.push_back(t);
    return path;
}

// Multi-source dual Dijkstra from `seeds` (distance 0). Stops when the next face is farther
// than `limit`, or, when `required` is given, once every required face is settled and the
// distance passed `limit`. Returns per-face distance (+inf = not reached).
std::vector<double> expand(const RayMesh& rm, const std::vector<int>& seeds, double limit,
                           const std::vector<int>* required, double* required_distance) {
    const auto& topo = rm.topology();
    const auto& c = rm.centroids();
    const int nt = static_cast<int>(c.size());
    std::vector<double> dist(nt, std::numeric_limits<double>::infinity());
    std::vector<char> need(nt, 0);
    int needed = 0;
    if (required)
        for (int t : *required)
            if (!need[t]) need[t] = 1, ++needed;
    using Item = std::pair<double, int>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> heap;
    for (int s : seeds) {
        dist[s] = 0.0;
        heap.push({0.0, s});
    }
    double reached = 0.0;
    std::vector<char> done(nt, 0);
    while (!heap.empty()) {
        const auto [d, t] = heap.top();
        heap.pop();
        if (done[t] || d > dist[t]) continue;
        if (d > limit && needed == 0) {
            dist[t] = std::numeric_limits<double>::infinity();
            break;
        }
        done[t] = 1;
        if (need[t]) {
            need[t] = 0;
            --needed;
            reached = std::max(reached, d);
        }
        for (int k = 0; k < 3; ++k) {
            const int u = topo.triangle_neighbors[t][k];
            if (u < 0 || done[u]) continue;
            const double nd = d + (c[u] - c[t]).norm();
            if (nd < dist[u]) {
                dist[u] = nd;
                heap.push({nd, u});
            }
        }
    }
    // Faces left in the heap beyond the limit are not part of the region.
    for (int t = 0; t < nt; ++t)
        if (!done[t]) dist[t] = std::numeric_limits<double>::infinity();
    if (required_distance) *required_distance = needed == 0 ? reached : -1.0;
    return dist;
}

}  // namespace

std::vector<int> same_class_pieces(const MeshTopology& topo, const std::vector<int>& cls, int& count) {
    const int nt = static_cast<int>(cls.size());
    std::vector<int> piece(nt, -1);
    std::vector<int> stack;
    count = 0;
    for (int s = 0; s < nt; ++s) {
        if (piece[s] >= 0) continue;
        piece[s] = count;
        stack.push_back(s);
        while (!stack.empty()) {
            const int t = stack.back();
            stack.pop_back();
            for (int k = 0; k < 3; ++k) {
                const int u = topo.triangle_neighbors[t][k];
                if (u < 0 || piece[u] >= 0 || cls[u] != cls[t]) continue;
                piece[u] = count;
                stack.push_back(u);
            }
        }
        ++count;
    }
    return piece;
}

namespace {

// Keeps the component of `in` holding the most seed faces; fills every hole except the two
// largest (by area) pieces of the rest of the surface. False when the rest has fewer than two
// pieces (the region does not go around the part).
bool make_band(const RayMesh& rm, std::vector<char>& in, const std::vector<int>& seeds) {
    const auto& topo = rm.topology();
    const Mesh& mesh = rm.mesh();
    const int nt = mesh.triangle_count();
    int count = 0;
    std::vector<int> comp = same_class_pieces(topo, std::vector<int>(in.begin(), in.end()), count);
    std::vector<int> votes(count, 0);
    for (int s : seeds) votes[comp[s]] += in[s] ? 1 : 0;
    const int keep = static_cast<int>(std::max_element(votes.begin(), votes.end()) - votes.begin());
    if (count == 0 || votes[keep] == 0) return false;
    for (int t = 0; t < nt; ++t)
        if (in[t] && comp[t] != keep) in[t] = 0;
    comp = same_class_pieces(topo, std::vector<int>(in.begin(), in.end()), count);
    std::vector<double> area(count, 0.0);
    int outside = 0;
    for (int t = 0; t < nt; ++t)
        if (!in[t]) area[comp[t]] += triangle_area(mesh, t);
    std::vector<int> order;
    for (int i = 0; i < count; ++i)
        if (area[i] > 0.0) order.push_back(i), ++outside;
    if (outside < 2) return false;
    std::sort(order.begin(), order.end(), [&](int a, int b) { return area[a] > area[b]; });
    for (int t = 0; t < nt; ++t)
        if (!in[t] && comp[t] != order[0] && comp[t] != order[1]) in[t] = 1;
    // A band vertex touched by one band triangle only (an ear) or by separate fans (pinched)
    // would break the parameterisation's boundary loops: take its whole ring. Each round only
    // grows the band, so a few rounds settle it.
    for (int round = 0; round < 8; ++round) {
        std::vector<int> grow;
        for (int v = 0; v < mesh.vertex_count(); ++v) {
            int inside = 0, border = 0;
            for (int k = topo.vertex_triangle_start[v]; k < topo.vertex_triangle_start[v + 1]; ++k) {
                const int t = topo.vertex_triangles[k];
                if (!in[t]) continue;
                ++inside;
                for (int e = 0; e < 3; ++e) {
                    const auto& f = mesh.triangles[t];
                    if (f[e] != v && f[(e + 1) % 3] != v) continue;  // edge e not at v
                    const int u = topo.triangle_neighbors[t][e];
                    if (u < 0 || !in[u]) ++border;
                }
            }
            if (inside > 0 && (inside == 1 || border > 2)) grow.push_back(v);
        }
        if (grow.empty()) break;
        for (int v : grow)
            for (int k = topo.vertex_triangle_start[v]; k < topo.vertex_triangle_start[v + 1]; ++k)
                in[topo.vertex_triangles[k]] = 1;
    }
    return true;
}

struct Sampled {
    std::vector<Vec3> points;
    std::vector<int> triangles;
    std::vector<int> choice;
};

// P_a along the ray in the plane, P_b / P_c from P_i along +- the normal; the candidate nearest
// to the origin (the link point) wins (thesis 5.4, figure 5.6).
Sampled sample_rays(const RayMesh& rm, const Vec3& origin, const Vec3& normal, const Rays& rays,
                    const std::vector<double>& lengths) {
    Sampled s;
    for (size_t i = 0; i < rays.directions.size(); ++i) {
        const Vec3& d = rays.directions[i];
        RayMesh::Hit cand[3];
        cand[0] = rm.cast(origin, d);
        if (lengths[i] > 0.0) {
            const Vec3 pi = origin + lengths[i] * d;
            cand[1] = rm.cast(pi, normal);
            cand[2] = rm.cast(pi, -normal);
        }
        int best = -1;
        double best_d = std::numeric_limits<double>::infinity();
        for (int k = 0; k < 3; ++k) {
            if (cand[k].triangle < 0) continue;
            const double dd = (cand[k].point - origin).norm();
            if (dd < best_d) best_d = dd, best = k;
        }
        if (best < 0) continue;
        s.points.push_back(cand[best].point);
        s.triangles.push_back(cand[best].triangle);
        s.choice.push_back(best);
    }
    return s;
}

// Joins the samples' faces cyclically by dual paths. Empty when a pair cannot be joined.
std::vector<int> join_samples(const RayMesh& rm, const std::vector<int>& faces, int max_faces) {
    std::vector<int> out;
    const size_t n = faces.size();
    for (size_t i = 0; i < n; ++i) {
        const auto p = dual_path(rm, faces[i], faces[(i + 1) % n], max_faces);
        if (p.empty()) return {};
        out.insert(out.end(), p.begin(), p.end());
    }
    std::sort(out.begin(), out.end());
    out.erase(std::unique(out.begin(), out.end()), out.end());
    return out;
}

// Shared tail of both sides: samples -> joined intersection -> expansion -> band.
bool finish_region(const RayMesh& rm, const Sampled& samples, const std::vector<int>* required,
                   double expansion, double radius, const CuttingRegionOptions& o,
                   CuttingRegion& region, Report& report, const std::string& where) {
    region.samples = samples.points;
    region.choice = samples.choice;
    std::vector<int> faces = samples.triangles;
    faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
    while (faces.size() > 1 && faces.front() == faces.back()) faces.pop_back();
    if (faces.size() < 3) {
        report.skip("cutting_region_no_samples",
                    "fewer than three sample rays reached the surface: no cutting region", where);
        return false;
    }
    region.intersection = join_samples(rm, faces, o.max_dijkstra_faces);
    if (region.intersection.empty()) {
        report.skip("cutting_region_disconnected",
                    "the sample points could not be joined across the surface", where);
        return false;
    }
    const double floor = o.min_expansion * rm.topology().mean_edge_length;
    double reached = -1.0;
    const auto dist = expand(rm, region.intersection, std::max(expansion, floor), required, &reached);
    if (required) {
        if (reached < 0.0) {
            report.skip("cutting_region_disconnected",
                        "the boundary is not reachable from its planar intersection", where);
            return false;
        }
        expansion = reached;
    }
    region.expansion = std::max(expansion, floor);
    if (radius > 0.0 && region.expansion > o.max_expansion_ratio * 2.0 * M_PI * radius) {
        report.skip("cutting_region_too_wide",
                    "the cutting region would reach " + std::to_string(region.expansion) +
                        " from the plane, more than " + std::to_string(o.max_expansion_ratio) +
                        " x the part's perimeter",
                    where);
        return false;
    }
    std::vector<char> in(dist.size(), 0);
    for (size_t t = 0; t < dist.size(); ++t) in[t] = dist[t] <= region.expansion ? 1 : 0;
    if (!make_band(rm, in, region.intersection)) {
        report.skip("cutting_region_not_a_band",
                    "the cutting region does not go around the part once", where);
        return false;
    }
    for (size_t t = 0; t < in.size(); ++t)
        if (in[t]) region.triangles.push_back(static_cast<int>(t));
    region.ok = true;
    return true;
}

}  // namespace

CuttingRegion source_cutting_region(const RayMesh& rm, const Skeleton& skeleton,
                                    const SkeletonPath& path, const Vec3& origin,
                                    const LocalFrame& frame, const Boundary& boundary,
                                    const CuttingRegionOptions& o, Report& report,
                                    const std::string& where) {
    if (o.sample_rays < 3) throw InputError("cutting_region.sample_rays must be at least 3");
    CuttingRegion region;
    const Mesh& mesh = rm.mesh();
    region.normal = boundary.plane.normal.normalized();
    // Rays start at the link point projected onto the boundary's plane.
    region.origin = origin - (origin - boundary.plane.centroid).dot(region.normal) * region.normal;
    const Rays rays = make_rays(frame, region.normal, o.sample_rays, -1);
    region.start_axis = rays.start_axis;
    for (const Vec3& d : rays.directions)
        region.ray_lengths.push_back(ray_loop_length(mesh, boundary.loop, region.origin, d, region.normal));
    const Sampled samples = sample_rays(rm, region.origin, region.normal, rays, region.ray_lengths);
    // The band must hold every vertex of the loop and its one ring: all their triangles.
    const auto& topo = rm.topology();
    std::vector<int> required;
    for (int v : boundary.loop)
        for (int k = topo.vertex_triangle_start[v]; k < topo.vertex_triangle_start[v + 1]; ++k)
            required.push_back(topo.vertex_triangles[k]);
    const double radius = path_radius(skeleton, path, path_ratio_of(skeleton, path, origin));
    finish_region(rm, samples, &required, 0.0, radius, o, region, report, where);
    return region;
}

CuttingRegion target_cutting_region(const RayMesh& rm, const Skeleton& skeleton,
                                    const SkeletonPath& path, const Vec3& origin,
                                    const Vec3& normal, const LocalFrame& frame,
                                    const CuttingRegion& source, double ray_scale,
                                    double expansion, const CuttingRegionOptions& o,
                                    Report& report, const std::string& where) {
    if (o.sample_rays < 3) throw InputError("cutting_region.sample_rays must be at least 3");
    CuttingRegion region;
    region.normal = normal.normalized();
    region.origin = origin;
    const Rays rays = make_rays(frame, region.normal, static_cast<int>(source.ray_lengths.size()),
                                source.start_axis);
    region.start_axis = rays.start_axis;
    for (double len : source.ray_lengths) region.ray_lengths.push_back(len > 0.0 ? len * ray_scale : -1.0);
    const Sampled samples = sample_rays(rm, origin, region.normal, rays, region.ray_lengths);
    const double radius = path_radius(skeleton, path, path_ratio_of(skeleton, path, origin));
    finish_region(rm, samples, nullptr, expansion, radius, o, region, report, where);
    return region;
}

}  // namespace segtransfer
