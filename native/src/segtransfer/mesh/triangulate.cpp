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
    int axis = 0;
    for (int k = 1; k < 3; ++k)
        if (std::abs(normal[k]) < std::abs(normal[axis])) axis = k;
    const Vec3 u = normal.cross(Vec3::Unit(axis)).normalized();
    const Vec3 v = normal.cross(u);
    const Vec3& origin = positions[corners[0]];
    std::vector<Point2> p(n);
    double lo_x = 0, hi_x = 0, lo_y = 0, hi_y = 0;
    for (int i = 0; i < n; ++i) {
        const Vec3 d = positions[corners[i]] - origin;
        p[i] = {d.dot(u), d.dot(v)};
        lo_x = std::min(lo_x, p[i].x), hi_x = std::max(hi_x, p[i].x);
        lo_y = std::min(lo_y, p[i].y), hi_y = std::max(hi_y, p[i].y);
    }
    const double extent = std::max(hi_x - lo_x, hi_y - lo_y);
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

    bool clean = true;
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
