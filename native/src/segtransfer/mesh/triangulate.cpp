#include "segtransfer/mesh/triangulate.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>

namespace segtransfer {

Vec3 polygon_normal(const std::vector<Vec3>& positions, const int* corners, int n) {
    // Newell's method, relative to the first corner for accuracy far from the origin.
    Vec3 normal = Vec3::Zero();
    const Vec3& origin = positions[corners[0]];
    for (int i = 1; i + 1 < n; ++i)
        normal += (positions[corners[i]] - origin).cross(positions[corners[i + 1]] - origin);
    return normal;
}

namespace {

struct Point2 {
    double x, y;
};

double orient(const Point2& a, const Point2& b, const Point2& c) {
    return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

// The polygon in the plane orthogonal to `unit_normal`, relative to its first corner;
// (u, v, normal) is right-handed, so a polygon wound along the normal is counter-clockwise.
void project(const std::vector<Vec3>& positions, const int* corners, int n,
             const Vec3& unit_normal, Point2* p) {
    int axis = 0;
    for (int k = 1; k < 3; ++k)
        if (std::abs(unit_normal[k]) < std::abs(unit_normal[axis])) axis = k;
    const Vec3 u = unit_normal.cross(Vec3::Unit(axis)).normalized();
    const Vec3 v = unit_normal.cross(u);
    const Vec3& origin = positions[corners[0]];
    for (int i = 0; i < n; ++i) {
        const Vec3 d = positions[corners[i]] - origin;
        p[i] = {d.dot(u), d.dot(v)};
    }
}

double dist2(const Point2& a, const Point2& b) {
    return (a.x - b.x) * (a.x - b.x) + (a.y - b.y) * (a.y - b.y);
}

double extent_of(const Point2* p, int n) {
    double lo_x = 0, hi_x = 0, lo_y = 0, hi_y = 0;
    for (int i = 0; i < n; ++i) {
        const Point2& q = p[i];
        lo_x = std::min(lo_x, q.x), hi_x = std::max(hi_x, q.x);
        lo_y = std::min(lo_y, q.y), hi_y = std::max(hi_y, q.y);
    }
    return std::max(hi_x - lo_x, hi_y - lo_y);
}

// True when two edges of the closed polygon p cross properly (each edge's ends strictly on
// both sides of the other, beyond `eps`). Edges that only touch (a corner on an edge, the
// coincident corners of a keyhole polygon) or overlap collinearly do not count. A sweep over
// the edges sorted by their smallest x: only edges whose x ranges overlap are compared. That is
// quadratic for polygons whose long edges share x ranges (a star of spikes), so the sweep stops
// after `budget` comparisons and answers false (not checked), with `exhausted` set.
bool segments_cross(const Point2& a, const Point2& b, const Point2& c, const Point2& d, double eps) {
    auto side = [&](double o) { return o > eps ? 1 : (o < -eps ? -1 : 0); };
    return side(orient(a, b, c)) * side(orient(a, b, d)) < 0 &&
           side(orient(c, d, a)) * side(orient(c, d, b)) < 0;
}

bool edges_cross(const std::vector<Point2>& p, double eps, long budget, bool& exhausted) {
    const int n = static_cast<int>(p.size());
    std::vector<int> order(n);
    for (int i = 0; i < n; ++i) order[i] = i;
    auto lo = [&](int e) { return std::min(p[e].x, p[(e + 1) % n].x); };
    auto hi = [&](int e) { return std::max(p[e].x, p[(e + 1) % n].x); };
    std::sort(order.begin(), order.end(), [&](int a, int b) { return lo(a) < lo(b); });
    exhausted = false;
    for (int k = 0; k < n; ++k) {
        const int e = order[k];
        const Point2 &a = p[e], &b = p[(e + 1) % n];
        const double e_lo_y = std::min(a.y, b.y), e_hi_y = std::max(a.y, b.y);
        for (int m = k + 1; m < n && lo(order[m]) <= hi(e); ++m) {
            if (--budget < 0) {
                exhausted = true;
                return false;
            }
            const int f = order[m];
            if (f == (e + 1) % n || e == (f + 1) % n) continue;  // adjacent edges
            const Point2 &c = p[f], &d = p[(f + 1) % n];
            if (std::max(c.y, d.y) < e_lo_y || std::min(c.y, d.y) > e_hi_y) continue;
            if (segments_cross(a, b, c, d, eps)) return true;
        }
    }
    return false;
}

// The polygon's non-convex corners in a static 2-d tree (an implicit kd-tree over an array,
// median splits alternating x / y), so that an ear test looks only at the corners near the ear
// instead of walking every remaining corner (which made ear clipping quadratic in the corner
// count). Corners leave it when clipped or when they turn convex (a flag); a corner that turns
// non-convex later (only on polygons that are not simple) goes to a small list scanned by every
// query, and the tree is rebuilt when that list grows.
class ReflexTree {
public:
    ReflexTree(const std::vector<Point2>& p, const std::vector<char>& convex)
        : p_(p), in_(p.size(), 0) {
        for (int i = 0; i < static_cast<int>(p.size()); ++i)
            if (!convex[i]) ids_.push_back(i), in_[i] = 1;
        build(0, static_cast<int>(ids_.size()), 0);
    }

    void insert(int i) {
        if (in_[i]) return;
        in_[i] = 1;
        extra_.push_back(i);
        if (extra_.size() > 64 + ids_.size() / 8) rebuild();
    }

    void remove(int i) { in_[i] = 0; }

    // Calls f(corner) for the corners in [lo, hi] until f returns true; returns whether it did.
    template <typename F>
    bool any_in(const Point2& lo, const Point2& hi, F f) const {
        for (int r : extra_)
            if (in_[r] && inside(p_[r], lo, hi) && f(r)) return true;
        return visit(0, static_cast<int>(ids_.size()), 0, lo, hi, f);
    }

private:
    static bool inside(const Point2& q, const Point2& lo, const Point2& hi) {
        return q.x >= lo.x && q.x <= hi.x && q.y >= lo.y && q.y <= hi.y;
    }
    double coord(int id, int axis) const { return axis == 0 ? p_[id].x : p_[id].y; }

    void build(int begin, int end, int axis) {
        if (end - begin <= kLeaf) return;
        const int mid = begin + (end - begin) / 2;
        std::nth_element(ids_.begin() + begin, ids_.begin() + mid, ids_.begin() + end,
                         [&](int a, int b) { return coord(a, axis) < coord(b, axis); });
        build(begin, mid, 1 - axis);
        build(mid + 1, end, 1 - axis);
    }

    void rebuild() {
        std::vector<int> ids;
        for (int i : ids_)
            if (in_[i]) ids.push_back(i);
        for (int i : extra_)
            if (in_[i]) ids.push_back(i);
        std::sort(ids.begin(), ids.end());
        ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
        ids_ = std::move(ids);
        extra_.clear();
        build(0, static_cast<int>(ids_.size()), 0);
    }

    template <typename F>
    bool visit(int begin, int end, int axis, const Point2& lo, const Point2& hi, F& f) const {
        if (end - begin <= kLeaf) {
            for (int k = begin; k < end; ++k) {
                const int r = ids_[k];
                if (in_[r] && inside(p_[r], lo, hi) && f(r)) return true;
            }
            return false;
        }
        const int mid = begin + (end - begin) / 2;
        const int r = ids_[mid];
        const double split = coord(r, axis);
        if (in_[r] && inside(p_[r], lo, hi) && f(r)) return true;
        if ((axis == 0 ? lo.x : lo.y) <= split && visit(begin, mid, 1 - axis, lo, hi, f))
            return true;
        return (axis == 0 ? hi.x : hi.y) >= split && visit(mid + 1, end, 1 - axis, lo, hi, f);
    }

    static constexpr int kLeaf = 8;
    const std::vector<Point2>& p_;
    std::vector<int> ids_;    // tree order
    std::vector<int> extra_;  // corners that turned non-convex after the build
    std::vector<char> in_;    // 1 while the corner is a non-convex corner still in the polygon
};

bool triangulate_quad(const std::vector<Vec3>& positions, const int* c,
                      std::vector<std::array<int, 3>>& out) {
    const Vec3& a = positions[c[0]];
    const Vec3& b = positions[c[1]];
    const Vec3& d = positions[c[2]];
    const Vec3& e = positions[c[3]];
    const Vec3 normal = polygon_normal(positions, c, 4);
    // Split along 0-2 or 1-3; a split is valid when both halves face the polygon's way (a
    // non-convex "dart" quad has only one). Of two valid splits the shorter diagonal gives
    // better-shaped triangles.
    const bool ok02 = (b - a).cross(d - a).dot(normal) > 0 && (d - a).cross(e - a).dot(normal) > 0;
    const bool ok13 = (b - a).cross(e - a).dot(normal) > 0 && (d - b).cross(e - b).dot(normal) > 0;
    bool use02 = ok02;
    if (ok02 && ok13) use02 = (d - a).squaredNorm() <= (e - b).squaredNorm();
    if (!ok02 && !ok13) use02 = true;
    if (use02) {
        out.push_back({c[0], c[1], c[2]});
        out.push_back({c[0], c[2], c[3]});
    } else {
        out.push_back({c[0], c[1], c[3]});
        out.push_back({c[1], c[2], c[3]});
    }
    // A self-intersecting (bowtie) quad has no split with both halves facing its normal.
    return ok02 || ok13;
}

}  // namespace

bool triangulate_polygon(const std::vector<Vec3>& positions, const int* corners, int n,
                         std::vector<std::array<int, 3>>& out, bool* crossing_unchecked) {
    if (crossing_unchecked) *crossing_unchecked = false;
    if (n < 3) return false;
    if (n == 3) {
        out.push_back({corners[0], corners[1], corners[2]});
        return true;
    }
    if (n == 4) return triangulate_quad(positions, corners, out);

    // Project onto the plane orthogonal to the Newell normal; (u, v, normal) is right-handed,
    // so the polygon is counter-clockwise in (u, v).
    Vec3 normal = polygon_normal(positions, corners, n);
    const double normal_length = normal.norm();
    if (!(normal_length > 0)) {
        for (int i = 1; i + 1 < n; ++i) out.push_back({corners[0], corners[i], corners[i + 1]});
        return false;
    }
    normal /= normal_length;
    std::vector<Point2> p(n);
    project(positions, corners, n, normal, p.data());
    const double extent = extent_of(p.data(), n);
    // Containment uses this as a margin, so a corner lying (numerically) on a candidate
    // diagonal blocks that ear.
    const double eps = 1e-12 * extent * extent;

    std::vector<int> prev(n), next(n);
    for (int i = 0; i < n; ++i) {
        prev[i] = (i + n - 1) % n;
        next[i] = (i + 1) % n;
    }
    // A corner turning by less than the rounding error of its orientation (about 1e-16 x the
    // extent x its edges' lengths) is "collinear", not convex. Relative to the corner's own
    // edges, so the fine corners of a 100,000-gon circle are still convex.
    auto is_convex = [&](int i) {
        const Point2 &a = p[prev[i]], &b = p[i], &c = p[next[i]];
        const double tolerance =
            1e-13 * extent * (std::sqrt(dist2(a, b)) + std::sqrt(dist2(b, c)));
        return orient(a, b, c) > tolerance;
    };
    std::vector<char> convex(n);
    for (int i = 0; i < n; ++i) convex[i] = is_convex(i);

    ReflexTree reflex(p, convex);
    auto same_point = [&](int a, int b) { return p[a].x == p[b].x && p[a].y == p[b].y; };
    auto is_ear = [&](int i) {
        if (!convex[i]) return false;
        const int a = prev[i], c = next[i];
        // Only non-convex corners can lie inside an ear of a simple polygon. A corner passing
        // the orientation tests lies at most eps / (shortest edge) outside the triangle.
        const double shortest = std::sqrt(std::min({dist2(p[a], p[i]), dist2(p[i], p[c]),
                                                    dist2(p[c], p[a])}));
        const double margin = shortest > 0 ? std::min(extent, 1e-9 * extent + 4 * eps / shortest)
                                           : extent;
        const Point2 lo{std::min({p[a].x, p[i].x, p[c].x}) - margin,
                        std::min({p[a].y, p[i].y, p[c].y}) - margin};
        const Point2 hi{std::max({p[a].x, p[i].x, p[c].x}) + margin,
                        std::max({p[a].y, p[i].y, p[c].y}) + margin};
        return !reflex.any_in(lo, hi, [&](int r) {
            if (r == a || r == i || r == c) return false;
            if (same_point(r, a) || same_point(r, i) || same_point(r, c)) return false;
            return orient(p[a], p[i], p[r]) >= -eps && orient(p[i], p[c], p[r]) >= -eps &&
                   orient(p[c], p[a], p[r]) >= -eps;
        });
    };
    auto update_convex = [&](int j) {
        convex[j] = is_convex(j);
        if (convex[j])
            reflex.remove(j);
        else
            reflex.insert(j);
    };

    // Ear clipping can find ears on a self-intersecting polygon too (a pentagram has some):
    // its triangles then overlap without a corner failing, so check the edges themselves.
    // The crossing check's budget, linear in the corners: every polygon that is not star-like
    // stays far below it.
    bool unchecked = false;
    bool clean = !edges_cross(p, eps, 64L * n + (1L << 22), unchecked);
    if (crossing_unchecked) *crossing_unchecked = unchecked;
    // A simple polygon always has an ear (two, in fact), so the search below never makes a full
    // turn on one; on a polygon that is not simple it may, at O(corners) each. Past this budget
    // the rest is fanned, so no polygon costs more than about linear time in fallbacks.
    long fallback_budget = 16L * n + 1024;
    int remaining = n;
    int i = 0;
    int tries = 0;
    while (remaining > 3) {
        int ear = -1;
        if (is_ear(i)) {
            ear = i;
        } else if (++tries < remaining) {
            i = next[i];
            continue;
        } else {
            // A full turn without an ear: not a simple polygon in this plane. Clip the most
            // convex corner (or, with none, the current one) and go on.
            clean = false;
            fallback_budget -= remaining;
            if (fallback_budget < 0) break;
            double best = -1;
            int j = i;
            do {
                const double o = orient(p[prev[j]], p[j], p[next[j]]);
                if (o > best) best = o, ear = j;
                j = next[j];
            } while (j != i);
            if (ear < 0) ear = i;
        }
        const int a = prev[ear], c = next[ear];
        out.push_back({corners[a], corners[ear], corners[c]});
        next[a] = c;
        prev[c] = a;
        --remaining;
        reflex.remove(ear);
        update_convex(a);
        update_convex(c);
        // Go on two corners further, not at a or c: starting there would fan every following
        // ear from one corner (slivers across the polygon, and ear tests over most of it).
        i = next[c];
        tries = 0;
    }
    // Fan what is left from corner i (all of it when the budget ran out, else one triangle).
    for (int j = next[i]; next[j] != i; j = next[j])
        out.push_back({corners[i], corners[j], corners[next[j]]});
    return clean;
}

}  // namespace segtransfer
