#pragma once
// Small analytic meshes for the analysis and skeleton tests (surfaces of revolution, boxes),
// built here so the tests do not depend on the articulated-shape generator.

#include "segtransfer/core/mesh.h"

#include <Eigen/Geometry>

#include <cmath>
#include <utility>
#include <vector>

namespace segtransfer::test {

// Revolves the profile (z, rho) about the z axis with `segments` vertices per ring. A profile
// point with rho == 0 becomes a single pole vertex (first and/or last point only). Outward,
// counter-clockwise triangles. Open ends (first or last rho > 0) stay open.
inline Mesh revolve(const std::vector<std::pair<double, double>>& profile, int segments) {
    Mesh m;
    std::vector<int> ring_start;
    for (const auto& [z, rho] : profile) {
        ring_start.push_back(m.vertex_count());
        if (rho == 0.0) {
            m.positions.emplace_back(0.0, 0.0, z);
        } else {
            for (int j = 0; j < segments; ++j) {
                const double a = 2.0 * M_PI * j / segments;
                m.positions.emplace_back(rho * std::cos(a), rho * std::sin(a), z);
            }
        }
    }
    auto idx = [&](size_t ring, int j) {
        return profile[ring].second == 0.0 ? ring_start[ring] : ring_start[ring] + (j % segments);
    };
    for (size_t i = 0; i + 1 < profile.size(); ++i) {
        const bool pole0 = profile[i].second == 0.0, pole1 = profile[i + 1].second == 0.0;
        // Profile goes from low z to high z; outward winding is (lower j, lower ring) CCW seen
        // from outside.
        for (int j = 0; j < segments; ++j) {
            const int a = idx(i, j), b = idx(i, j + 1), c = idx(i + 1, j + 1), d = idx(i + 1, j);
            if (pole0 && pole1) continue;
            if (pole0) m.triangles.push_back({a, c, d});
            else if (pole1) m.triangles.push_back({a, b, d});
            else {
                m.triangles.push_back({a, b, c});
                m.triangles.push_back({a, c, d});
            }
        }
    }
    m.triangle_polygon.resize(m.triangles.size());
    for (size_t t = 0; t < m.triangles.size(); ++t) m.triangle_polygon[t] = static_cast<int>(t);
    m.polygon_count = m.triangle_count();
    return m;
}

// Closed cylinder of radius r and length 2 * half_length along z, flat caps meshed in rings;
// `segments` around, rings spaced about as far apart as the vertices of a ring.
inline Mesh cylinder(double r, double half_length, int segments, bool caps = true) {
    const double h = 2.0 * M_PI * r / segments;
    std::vector<std::pair<double, double>> profile;
    const int cap_rings = std::max(1, static_cast<int>(std::round(r / h)));
    if (caps)
        for (int i = 0; i < cap_rings; ++i) profile.push_back({-half_length, r * i / cap_rings});
    const int body = std::max(1, static_cast<int>(std::round(2.0 * half_length / h)));
    for (int i = 0; i <= body; ++i) profile.push_back({-half_length + 2.0 * half_length * i / body, r});
    if (caps)
        for (int i = cap_rings - 1; i >= 0; --i) profile.push_back({half_length, r * i / cap_rings});
    return revolve(profile, segments);
}

// Sphere of radius r: `segments` around, segments / 2 rings pole to pole.
inline Mesh sphere(double r, int segments) {
    std::vector<std::pair<double, double>> profile;
    const int rings = std::max(2, segments / 2);
    for (int i = 0; i <= rings; ++i) {
        const double a = M_PI * i / rings;
        profile.push_back({-r * std::cos(a), i == 0 || i == rings ? 0.0 : r * std::sin(a)});
    }
    return revolve(profile, segments);
}

// Capsule: cylinder of radius r and length 2 * half_length with hemispherical ends.
inline Mesh capsule(double r, double half_length, int segments) {
    std::vector<std::pair<double, double>> profile;
    const int cap = std::max(2, segments / 4);
    for (int i = 0; i <= cap; ++i) {
        const double a = 0.5 * M_PI * i / cap;
        profile.push_back({-half_length - r * std::cos(a), i == 0 ? 0.0 : r * std::sin(a)});
    }
    const double h = 2.0 * M_PI * r / segments;
    const int body = std::max(1, static_cast<int>(std::round(2.0 * half_length / h)));
    for (int i = 1; i < body; ++i) profile.push_back({-half_length + 2.0 * half_length * i / body, r});
    for (int i = cap; i >= 0; --i) {
        const double a = 0.5 * M_PI * i / cap;
        profile.push_back({half_length + r * std::cos(a), i == 0 ? 0.0 : r * std::sin(a)});
    }
    return revolve(profile, segments);
}

// A rod whose radius steps smoothly from r0 (z < 0) to r1 (z > 0) over [-w, w], capped by
// hemispheres.
inline Mesh stepped_rod(double r0, double r1, double half_length, double w, int segments) {
    std::vector<std::pair<double, double>> profile;
    auto radius = [&](double z) {
        if (z <= -w) return r0;
        if (z >= w) return r1;
        const double t = (z + w) / (2.0 * w);
        return r0 + (r1 - r0) * (3 * t * t - 2 * t * t * t);
    };
    const int cap = std::max(2, segments / 4);
    for (int i = 0; i <= cap; ++i) {
        const double a = 0.5 * M_PI * i / cap;
        profile.push_back({-half_length - r0 * std::cos(a), i == 0 ? 0.0 : r0 * std::sin(a)});
    }
    const double h = 2.0 * M_PI * std::min(r0, r1) / segments;
    const int body = static_cast<int>(std::round(2.0 * half_length / h));
    for (int i = 1; i < body; ++i) {
        const double z = -half_length + 2.0 * half_length * i / body;
        profile.push_back({z, radius(z)});
    }
    for (int i = cap; i >= 0; --i) {
        const double a = 0.5 * M_PI * i / cap;
        profile.push_back({half_length + r1 * std::cos(a), i == 0 ? 0.0 : r1 * std::sin(a)});
    }
    return revolve(profile, segments);
}

// Axis-aligned box [-a, a] x [-b, b] x [-c, c], each face an n x n grid.
inline Mesh box(double a, double b, double c, int n) {
    Mesh m;
    const Vec3 half(a, b, c);
    for (int axis = 0; axis < 3; ++axis)
        for (int side = -1; side <= 1; side += 2) {
            const int u = (axis + 1) % 3, w = (axis + 2) % 3;
            const int base = m.vertex_count();
            for (int i = 0; i <= n; ++i)
                for (int j = 0; j <= n; ++j) {
                    Vec3 p;
                    p[axis] = side * half[axis];
                    p[u] = half[u] * (2.0 * i / n - 1.0);
                    p[w] = half[w] * (2.0 * j / n - 1.0);
                    m.positions.push_back(p);
                }
            for (int i = 0; i < n; ++i)
                for (int j = 0; j < n; ++j) {
                    const int v00 = base + i * (n + 1) + j, v10 = v00 + n + 1, v01 = v00 + 1,
                              v11 = v10 + 1;
                    if (side > 0) {
                        m.triangles.push_back({v00, v10, v11});
                        m.triangles.push_back({v00, v11, v01});
                    } else {
                        m.triangles.push_back({v00, v11, v10});
                        m.triangles.push_back({v00, v01, v11});
                    }
                }
        }
    // Weld the duplicated corner and edge vertices.
    std::vector<int> remap(m.vertex_count());
    std::vector<Vec3> unique;
    for (int v = 0; v < m.vertex_count(); ++v) {
        int found = -1;
        for (size_t k = 0; k < unique.size(); ++k)
            if ((unique[k] - m.positions[v]).squaredNorm() < 1e-18) {
                found = static_cast<int>(k);
                break;
            }
        if (found < 0) {
            found = static_cast<int>(unique.size());
            unique.push_back(m.positions[v]);
        }
        remap[v] = found;
    }
    for (auto& f : m.triangles)
        for (int& v : f) v = remap[v];
    m.positions = unique;
    m.triangle_polygon.resize(m.triangles.size());
    for (size_t t = 0; t < m.triangles.size(); ++t) m.triangle_polygon[t] = static_cast<int>(t);
    m.polygon_count = m.triangle_count();
    return m;
}

// x -> s * R x + t.
inline Mesh transformed(Mesh m, const Eigen::Matrix3d& rotation, const Vec3& shift, double scale) {
    for (Vec3& p : m.positions) p = scale * (rotation * p) + shift;
    return m;
}

// Appends b to a (another component).
inline Mesh joined(Mesh a, const Mesh& b) {
    const int offset = a.vertex_count();
    a.positions.insert(a.positions.end(), b.positions.begin(), b.positions.end());
    for (auto f : b.triangles) {
        for (int& v : f) v += offset;
        a.triangles.push_back(f);
    }
    a.triangle_polygon.resize(a.triangles.size());
    for (size_t t = 0; t < a.triangles.size(); ++t) a.triangle_polygon[t] = static_cast<int>(t);
    a.polygon_count = a.triangle_count();
    return a;
}

}  // namespace segtransfer::test
