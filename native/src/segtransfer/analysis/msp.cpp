#include "segtransfer/analysis/msp.h"

#include "segtransfer/analysis/geodesic.h"
#include "segtransfer/analysis/vertex_sampling.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <string>

namespace segtransfer {

namespace {

// Symbolic perturbation: a vertex exactly on the plane counts as being on the positive side,
// so every triangle not touching v is cut by the plane in zero or two edges.
inline bool positive(double s) { return s >= 0.0; }

// Point where the plane (signed distances sa, sb of the end points) cuts segment a-b.
inline Vec3 cut_point(const Vec3& a, const Vec3& b, double sa, double sb) {
    const double t = sa / (sa - sb);
    return a + t * (b - a);
}

// A unit tangent at v fixed by v's mesh neighbourhood (rigid-motion and scale invariant).
bool tangent_frame(const Mesh& mesh, const MeshTopology& topo, int v, Vec3& u, Vec3& w) {
    const Vec3& n = topo.vertex_normals[v];
    if (n.squaredNorm() == 0.0) return false;
    const Vec3& p = mesh.positions[v];
    for (int k = topo.vertex_neighbor_start[v]; k < topo.vertex_neighbor_start[v + 1]; ++k) {
        Vec3 e = mesh.positions[topo.vertex_neighbors[k]] - p;
        e -= e.dot(n) * n;
        const double len = e.norm();
        if (len > 1e-12 * (topo.mean_edge_length + 1e-300)) {
            u = e / len;
            w = n.cross(u);
            return true;
        }
    }
    return false;
}

// One contour being traced from v: it left v's ring through `edge` of a ring triangle and is
// now at point x on edge e of triangle t.
struct Walk {
    int t, e;        // current triangle and the edge where the contour leaves it
    int va, vb;      // end points of that edge
    double sa, sb;   // their signed distances to the plane
    Vec3 x;          // where the contour crosses that edge
    double length;   // from v to x
    double lat, h;   // x in the slice plane: lateral offset and depth below v
    double depth;    // nearest crossing of the inward normal line so far
    double inscribed;  // radius of the largest disc on the inward normal touching v so far
    int direction;   // which plane
    int back_at;     // ring triangle where it closed (when closed)
    int steps;       // triangles crossed
    enum Status : char { Running, Closed, Open, Dead } status;
};

// Where a contour leaving triangle t through its edge e enters next, all that one triangle step
// needs in one record (one memory access on the walk's dependency chain instead of three):
// the triangle across that edge (-1: a boundary or non-manifold edge), its vertex opposite the
// edge, the edge's two vertices in that triangle's order, and the edges leaving the triangle
// from each of them to the opposite vertex.
struct Crossing {
    int t;           // triangle across (-1: none)
    int a, b, c;     // its corners: entry edge a-b (in its order), opposite vertex c
    signed char exit_ca, exit_bc;  // its edge indices of c-a and b-c
};

// The crossing of every triangle edge, indexed 3 * t + e.
std::vector<Crossing> crossings(const Mesh& mesh, const MeshTopology& topo) {
    std::vector<Crossing> out(3 * mesh.triangles.size());
    for (int t = 0; t < mesh.triangle_count(); ++t)
        for (int e = 0; e < 3; ++e) {
            Crossing& x = out[3 * t + e];
            x.t = topo.triangle_neighbors[t][e];
            if (x.t < 0) continue;
            const int en = topo.triangle_neighbor_edge[t][e];
            const auto& f = mesh.triangles[x.t];
            x.a = f[en], x.b = f[(en + 1) % 3], x.c = f[(en + 2) % 3];
            x.exit_ca = static_cast<signed char>((en + 2) % 3);
            x.exit_bc = static_cast<signed char>((en + 1) % 3);
        }
    return out;
}

struct Plane {
    Vec3 d;        // plane normal
    Vec3 lateral;  // n x d: in the plane, perpendicular to the vertex normal
};

class Tracer {
public:
    // `longest_contour`: no planar contour is longer (it crosses each triangle at most once, so
    // the sum of the triangles' longest edges bounds it); the widening search stops there.
    Tracer(const Mesh& mesh, const MeshTopology& topo, const std::vector<Crossing>& crossings,
           double longest_contour)
        : mesh_(mesh), topo_(topo), crossings_(crossings), longest_contour_(longest_contour) {}

    // Starts a walk for every ring triangle of v whose edge opposite v the plane cuts.
    void start(int v, const Plane& plane, int direction, std::vector<Walk>& walks) const {
        const Vec3& p = mesh_.positions[v];
        const Vec3& n = topo_.vertex_normals[v];
        for (int k = topo_.vertex_triangle_start[v]; k < topo_.vertex_triangle_start[v + 1]; ++k) {
            const int t = topo_.vertex_triangles[k];
            const auto& f = mesh_.triangles[t];
            const int corner = f[0] == v ? 0 : (f[1] == v ? 1 : 2);
            const int e = (corner + 1) % 3;
            const int va = f[e], vb = f[(e + 1) % 3];
            const double sa = plane.d.dot(mesh_.positions[va] - p);
            const double sb = plane.d.dot(mesh_.positions[vb] - p);
            if (positive(sa) == positive(sb)) continue;
            Walk w;
            w.t = t, w.e = e, w.va = va, w.vb = vb, w.sa = sa, w.sb = sb;
            w.x = cut_point(mesh_.positions[va], mesh_.positions[vb], sa, sb);
            w.length = (w.x - p).norm();
            w.lat = plane.lateral.dot(w.x - p);
            w.h = -n.dot(w.x - p);
            w.depth = kInf;
            w.inscribed = kInf;
            w.direction = direction;
            w.back_at = t;  // the ring triangle it started from (used to pair up loops)
            w.steps = 0;
            w.status = Walk::Running;
            walks.push_back(w);
        }
    }

    // Advances the walk until it closes at v, runs into a hole, or is longer than `limit`.
    // `steps` counts triangle steps (the caller bounds the total). When measuring, also
    // follows the depth along the inward normal and the inscribed disc (contour points nearer
    // to v than sqrt(near2) do not limit the disc, so that surface noise at v does not).
    template <bool Measure>
    void advance(int v, const Plane& plane, Walk& w, double limit, long& steps,
                 double near2 = 0.0) const {
        const Vec3& p = mesh_.positions[v];
        const Vec3& n = topo_.vertex_normals[v];
        // The contour must still get back to v, so length + |x - v| bounds its perimeter from
        // below: a walk stops as soon as that bound passes the limit.
        while (w.length <= limit && (w.x - p).squaredNorm() <= (limit - w.length) * (limit - w.length)) {
            ++steps;
            // A planar contour crosses each triangle at most once; more means broken topology.
            if (++w.steps > mesh_.triangle_count()) {
                w.status = Walk::Dead;
                bound_hit_ = true;
                return;
            }
            const Crossing& x = crossings_[3 * w.t + w.e];
            const int tn = x.t;
            if (tn < 0) {
                w.status = Walk::Open;
                return;
            }
            const int c = x.c;
            if (c == v) {
                w.length += (p - w.x).norm();
                w.back_at = tn;
                w.status = Walk::Closed;
                return;
            }
            // Orient the entry edge by vertex identity (robust to inconsistent winding).
            const int a = x.a, b = x.b;
            const double s_a = (a == w.va) ? w.sa : w.sb;
            const double s_b = (b == w.vb) ? w.sb : w.sa;
            const double sc = plane.d.dot(mesh_.positions[c] - p);
            // The exit edge joins c with the entry vertex on the other side of the plane.
            if (positive(sc) == positive(s_a)) {
                w.va = b, w.sa = s_b;
                w.e = x.exit_bc;
            } else {
                w.va = a, w.sa = s_a;
                w.e = x.exit_ca;
            }
            w.vb = c, w.sb = sc;
            w.t = tn;
            const Vec3 y = cut_point(mesh_.positions[w.va], mesh_.positions[c], w.sa, sc);
            w.length += (y - w.x).norm();
            if constexpr (Measure) {
                const double lat = plane.lateral.dot(y - p);
                const double h = -n.dot(y - p);
                if ((w.lat >= 0.0) != (lat >= 0.0)) {
                    const double denom = w.lat - lat;
                    const double hc = denom != 0.0 ? w.h + (h - w.h) * w.lat / denom : h;
                    if (hc > 0.0) w.depth = std::min(w.depth, hc);
                }
                // The disc centred at depth rho on the inward normal through v holds the point
                // (lat, h) iff lat^2 + (h - rho)^2 <= rho^2, i.e. rho >= (lat^2 + h^2) / 2h.
                const double d2 = lat * lat + h * h;
                if (h > 0.0 && d2 >= near2) w.inscribed = std::min(w.inscribed, 0.5 * d2 / h);
                w.lat = lat, w.h = h;
            }
            w.x = y;
        }
    }

    // Shortest closed contour over the given planes, growing all walks together (iterative
    // deepening of a common length limit) so that no walk goes much beyond the answer: the
    // work is about (number of planes) x (minimum perimeter) / (edge length).
    struct Best {
        double perimeter = kInf;
        double depth = kInf;
        double inscribed = kInf;
        int direction = -1;
        bool open = false;
        bool bound_hit = false;
        long steps = 0;
    };
    Best shortest(int v, const std::vector<Plane>& planes, double give_up_after,
                  std::vector<Walk>& walks) const {
        Best best;
        walks.clear();
        for (int i = 0; i < static_cast<int>(planes.size()); ++i) start(v, planes[i], i, walks);
        if (walks.empty()) return best;
        // Two walks of one plane that close at each other's start triangle trace the same
        // loop in opposite senses; keep only the first walk of each plane unless the plane
        // cuts the ring more than twice (a saddle, where several loops meet at v).
        {
            int per_plane[64] = {0};
            for (const Walk& w : walks) ++per_plane[std::min(w.direction, 63)];
            size_t out = 0;
            int previous = -1;
            for (size_t i = 0; i < walks.size(); ++i) {
                const int dir = walks[i].direction;
                const bool first_of_plane = dir != previous;
                previous = dir;
                if (per_plane[std::min(dir, 63)] <= 2 && !first_of_plane) continue;
                walks[out++] = walks[i];
            }
            walks.resize(out);
        }
        double ring = 0.0;
        for (int k = topo_.vertex_neighbor_start[v]; k < topo_.vertex_neighbor_start[v + 1]; ++k)
            ring += (mesh_.positions[topo_.vertex_neighbors[k]] - mesh_.positions[v]).norm();
        double limit = std::max(ring, 1e-300);  // about the perimeter of the one-ring
        long steps = 0;
        bound_hit_ = false;
        while (true) {
            bool running = false;
            for (Walk& w : walks) {
                if (w.status != Walk::Running) continue;
                const double cap = std::min({limit, best.perimeter, give_up_after});
                advance<false>(v, planes[w.direction], w, cap, steps);
                if (w.status == Walk::Closed && w.length < best.perimeter) {
                    best.perimeter = w.length;
                    best.direction = w.direction;
                } else if (w.status == Walk::Open) {
                    best.open = true;
                } else if (w.status == Walk::Running) {
                    running = true;
                }
            }
            if (!running || best.perimeter <= limit || give_up_after <= limit) break;
            limit *= 1.2;
            // Walks that no contour length can close (degenerate or non-finite geometry) end
            // here instead of widening for ever.
            if (!(limit <= 1.2 * longest_contour_)) {
                for (Walk& w : walks)
                    if (w.status == Walk::Running) w.status = Walk::Dead;
                bound_hit_ = true;
                break;
            }
        }
        // Trace the winning plane again, measuring its depth and inscribed disc.
        if (best.direction >= 0) {
            const double r = best.perimeter / (2.0 * M_PI);
            const double near = 0.25 * r;
            std::vector<Walk> again;
            start(v, planes[best.direction], best.direction, again);
            const bool twins = again.size() <= 2;
            for (Walk& w : again) {
                if (twins && std::isfinite(best.inscribed)) break;
                advance<true>(v, planes[best.direction], w, best.perimeter * (1.0 + 1e-9), steps,
                              near * near);
                if (w.status == Walk::Closed && w.length <= best.perimeter * (1.0 + 1e-9) &&
                    w.inscribed <= best.inscribed) {
                    best.depth = w.depth;
                    best.inscribed = w.inscribed;
                }
            }
            if (!std::isfinite(best.inscribed)) best.inscribed = r;
        }
        best.bound_hit = bound_hit_;
        best.steps = steps;
        return best;
    }

    mutable bool bound_hit_ = false;

private:
    const Mesh& mesh_;
    const MeshTopology& topo_;
    const std::vector<Crossing>& crossings_;
    double longest_contour_;
};

// The sum of the triangles' longest edges: no planar contour is longer.
double longest_contour_bound(const Mesh& mesh) {
    double sum = 0.0;
    for (const auto& f : mesh.triangles) {
        const Vec3 &a = mesh.positions[f[0]], &b = mesh.positions[f[1]], &c = mesh.positions[f[2]];
        sum += std::max({(a - b).norm(), (b - c).norm(), (c - a).norm()});
    }
    return sum;
}

}  // namespace

SliceContour trace_slice(const Mesh& mesh, const MeshTopology& topo, int v, const Vec3& plane_normal,
                         double give_up_after) {
    SliceContour out;
    const std::vector<Crossing> across = crossings(mesh, topo);
    Tracer tracer(mesh, topo, across, longest_contour_bound(mesh));
    std::vector<Walk> walks;
    const std::vector<Plane> planes{{plane_normal, topo.vertex_normals[v].cross(plane_normal)}};
    const auto best = tracer.shortest(v, planes, give_up_after, walks);
    out.perimeter = best.perimeter;
    out.depth = best.depth;
    out.inscribed = best.inscribed;
    out.open = best.open;
    out.steps = best.steps;
    return out;
}

int msp_skip_hops_for(int vertex_count, int requested) {
    if (requested >= 0) return requested;
    if (vertex_count < 1000) return 0;
    if (vertex_count < 60000) return 1;
    return 2;
}

MspValues compute_msp(const Mesh& mesh, const MeshTopology& topo, int directions,
                      const Progress& progress, Report& report, int skip_hops, bool guided) {
    const int nv = mesh.vertex_count();
    directions = std::clamp(directions, 1, 64);
    MspValues out;
    out.perimeter.assign(nv, kInf);
    out.depth.assign(nv, kInf);
    out.inscribed.assign(nv, kInf);
    out.plane_normal.assign(nv, Vec3::Zero());
    std::vector<char> open(nv, 0);
    std::atomic<bool> cancelled{false};
    std::vector<char> traced = spaced_vertices(topo, nv, skip_hops);
    out.traced_vertices = static_cast<int>(std::count(traced.begin(), traced.end(), 1));

    // Precomputed rotation steps (planes repeat after 180 degrees).
    std::vector<double> cs(directions), sn(directions);
    for (int i = 0; i < directions; ++i) {
        cs[i] = std::cos(M_PI * i / directions);
        sn[i] = std::sin(M_PI * i / directions);
    }
    // Two guide planes closer than half a rotation step count as one.
    const double same_plane = std::cos(0.5 * M_PI / directions);

    const double longest_contour = longest_contour_bound(mesh);
    const std::vector<Crossing> across = crossings(mesh, topo);
    std::atomic<long> bound_hits{0};
    std::atomic<long> total_steps{0};
    // Traces the vertices of `list` in parallel: every vertex over its guide planes when
    // `guides` is given (the minimum planes of its ring neighbours marked there; never those of
    // the list itself, so the result does not depend on the threads), over all `directions`
    // planes otherwise or when no guide plane closes.
    auto trace = [&](const std::vector<int>& list, const std::vector<char>* guides) {
        using Range = tbb::blocked_range<size_t>;
        tbb::parallel_for(Range(0, list.size(), 128), [&](const Range& r) {
            if (cancelled.load(std::memory_order_relaxed)) return;
            if (progress.cancelled()) {
                cancelled = true;
                return;
            }
            Tracer tracer(mesh, topo, across, longest_contour);
            std::vector<Walk> walks;
            std::vector<Plane> planes;
            long steps = 0;
            for (size_t i = r.begin(); i < r.end(); ++i) {
                const int v = list[i];
                const Vec3& n = topo.vertex_normals[v];
                planes.clear();
                if (guides) {
                    for (int k = topo.vertex_neighbor_start[v]; k < topo.vertex_neighbor_start[v + 1]; ++k) {
                        const int nb = topo.vertex_neighbors[k];
                        if (!(*guides)[nb]) continue;
                        Vec3 d = out.plane_normal[nb];
                        d -= d.dot(n) * n;
                        const double len = d.norm();
                        if (!(len > 1e-6)) continue;
                        d /= len;
                        if (std::none_of(planes.begin(), planes.end(),
                                         [&](const Plane& q) { return std::abs(q.d.dot(d)) > same_plane; }))
                            planes.push_back({d, n.cross(d)});
                    }
                }
                auto best = tracer.shortest(v, planes, kInf, walks);
                if (best.direction < 0) {
                    Vec3 u, w;
                    if (!tangent_frame(mesh, topo, v, u, w)) continue;
                    planes.resize(directions);
                    for (int j = 0; j < directions; ++j) {
                        planes[j].d = cs[j] * u + sn[j] * w;
                        planes[j].lateral = n.cross(planes[j].d);
                    }
                    steps += best.steps;
                    best = tracer.shortest(v, planes, kInf, walks);
                }
                if (best.open) open[v] = 1;
                if (best.bound_hit) ++bound_hits;
                steps += best.steps;
                if (best.direction >= 0) {
                    out.perimeter[v] = best.perimeter;
                    out.depth[v] = best.depth;
                    out.inscribed[v] = best.inscribed;
                    out.plane_normal[v] = planes[best.direction].d;
                }
            }
            total_steps += steps;
        });
    };
    std::vector<int> list;
    for (int v = 0; v < nv; ++v)
        if (traced[v]) list.push_back(v);
    trace(list, nullptr);
    // Guided: the vertices between, layer by layer outwards from the traced ones.
    if (guided && skip_hops > 0) {
        std::vector<char> done = traced;
        while (!cancelled) {
            list.clear();
            for (int v = 0; v < nv; ++v) {
                if (done[v]) continue;
                for (int k = topo.vertex_neighbor_start[v]; k < topo.vertex_neighbor_start[v + 1]; ++k)
                    if (const int nb = topo.vertex_neighbors[k]; done[nb] && std::isfinite(out.perimeter[nb])) {
                        list.push_back(v);
                        break;
                    }
            }
            if (list.empty()) break;
            trace(list, &done);
            for (int v : list) done[v] = traced[v] = 1;
            out.guided_vertices += static_cast<int>(list.size());
        }
    }
    out.steps = total_steps.load();
    progress.check();
    if (bound_hits > 0)
        report.warn("msp_step_bound",
                    std::to_string(bound_hits.load()) +
                        " vertices hit the step bound of the slice tracing; their MSP is the "
                        "shortest slice closed by then",
                    "mesh");

    for (int v = 0; v < nv; ++v) out.open_vertices += open[v];
    if (out.open_vertices > 0)
        report.warn("msp_open_contour",
                    std::to_string(out.open_vertices) +
                        " vertices have slices that run into a hole of the mesh; those slices "
                        "were ignored",
                    "mesh");

    // Vertices not traced, and traced ones without any closed slice, take the mean of their
    // neighbours; a piece with no closed slice at all uses the perimeter of the sphere of its
    // area.
    std::vector<char> known(nv, 0);
    for (int v = 0; v < nv; ++v) {
        known[v] = std::isfinite(out.perimeter[v]);
        if (traced[v] && !known[v]) ++out.unresolved_vertices;
    }
    const int left = fill_breadth_first(topo, known, [&](int v, const std::vector<int>& nbs) {
        double perimeter = 0.0, inscribed = 0.0, depth = 0.0;
        int depth_count = 0;
        for (int nb : nbs) {
            perimeter += out.perimeter[nb];
            inscribed += out.inscribed[nb];
            if (std::isfinite(out.depth[nb])) depth += out.depth[nb], ++depth_count;
        }
        const double count = static_cast<double>(nbs.size());
        out.perimeter[v] = perimeter / count;
        out.inscribed[v] = inscribed / count;
        out.depth[v] = depth_count > 0 ? depth / depth_count : kInf;
        out.plane_normal[v] = out.plane_normal[nbs.front()];
    });
    if (left > 0) {
        std::vector<double> component_area(topo.component_count, 0.0);
        for (int v = 0; v < nv; ++v) component_area[topo.vertex_component[v]] += topo.vertex_areas[v];
        for (int v = 0; v < nv; ++v)
            if (!known[v]) {
                out.perimeter[v] = 2.0 * M_PI * std::sqrt(component_area[topo.vertex_component[v]] / (4.0 * M_PI));
                out.inscribed[v] = out.perimeter[v] / (2.0 * M_PI);
            }
    }
    if (out.unresolved_vertices > 0 || left > 0)
        report.warn("msp_unresolved",
                    std::to_string(out.unresolved_vertices) +
                        " vertices have no closed slice (open or degenerate surface); their MSP "
                        "was filled in from neighbours" +
                        (left > 0 ? " (" + std::to_string(left) + " from the area of their piece)"
                                  : std::string()),
                    "mesh");
    return out;
}

}  // namespace segtransfer
