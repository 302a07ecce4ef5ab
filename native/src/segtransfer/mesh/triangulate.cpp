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
// the edges sorted by their smallest x: only edges whose x ranges overlap are compared.
bool segments_cross(const Point2& a, const Point2& b, const Point2& c, const Point2& d, double eps) {
    auto side = [&](double o) { return o > eps ? 1 : (o < -eps ? -1 : 0); };
    return side(orient(a, b, c)) * side(orient(a, b, d)) < 0 &&
           side(orient(c, d, a)) * side(orient(c, d, b)) < 0;
}

bool edges_cross(const std::vector<Point2>& p, double eps) {
    const int n = static_cast<int>(p.size());
    std::vector<int> order(n);
    for (int i = 0; i < n; ++i) order[i] = i;
    auto lo = [&](int e) { return std::min(p[e].x, p[(e + 1) % n].x); };
    auto hi = [&](int e) { return std::max(p[e].x, p[(e + 1) % n].x); };
    std::sort(order.begin(), order.end(), [&](int a, int b) { return lo(a) < lo(b); });
    for (int k = 0; k < n; ++k) {
        const int e = order[k];
        const Point2 &a = p[e], &b = p[(e + 1) % n];
        const double e_lo_y = std::min(a.y, b.y), e_hi_y = std::max(a.y, b.y);
        for (int m = k + 1; m < n && lo(order[m]) <= hi(e); ++m) {
            const int f = order[m];
            if (f == (e + 1) % n || e == (f + 1) % n) continue;  // adjacent edges
            const Point2 &c = p[f], &d = p[(f + 1) % n];
            if (std::max(c.y, d.y) < e_lo_y || std::min(c.y, d.y) > e_hi_y) continue;
            if (segments_cross(a, b, c, d, eps)) return true;
        }
    }
    return false;
}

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
                         std::vector<std::array<int, 3>>& out) {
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
    // Orientations below this are "collinear"; containment uses it as a margin so a corner
    // lying (numerically) on a candidate diagonal blocks that ear.
    const double eps = 1e-12 * extent * extent;

    std::vector<int> prev(n), next(n);
    for (int i = 0; i < n; ++i) {
        prev[i] = (i + n - 1) % n;
        next[i] = (i + 1) % n;
    }
    auto is_convex = [&](int i) { return orient(p[prev[i]], p[i], p[next[i]]) > eps; };
    std::vector<char> convex(n);
    for (int i = 0; i < n; ++i) convex[i] = is_convex(i);

    auto same_point = [&](int a, int b) { return p[a].x == p[b].x && p[a].y == p[b].y; };
    auto is_ear = [&](int i) {
        if (!convex[i]) return false;
        const int a = prev[i], c = next[i];
        // Only non-convex corners can lie inside an ear of a simple polygon.
        for (int r = next[c]; r != a; r = next[r]) {
            if (convex[r] || same_point(r, a) || same_point(r, i) || same_point(r, c)) continue;
            if (orient(p[a], p[i], p[r]) >= -eps && orient(p[i], p[c], p[r]) >= -eps &&
                orient(p[c], p[a], p[r]) >= -eps)
                return false;
        }
        return true;
    };

    // Ear clipping can find ears on a self-intersecting polygon too (a pentagram has some):
    // its triangles then overlap without a corner failing, so check the edges themselves.
    bool clean = !edges_cross(p, eps);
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
        convex[a] = is_convex(a);
        convex[c] = is_convex(c);
        i = a;
        tries = 0;
    }
    out.push_back({corners[prev[i]], corners[i], corners[next[i]]});
    return clean;
}

}  // namespace segtransfer
