#include "analysis/test_shapes.h"
#include "transfer/transfer_checks.h"

#include "segtransfer/transfer/cylinder_param.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

using namespace segtransfer;

namespace {

std::vector<int> all_triangles(const Mesh& m) {
    std::vector<int> t(m.triangle_count());
    std::iota(t.begin(), t.end(), 0);
    return t;
}

double angle_of(const Vec3& p) { return std::atan2(p.y(), p.x()); }

// Circular difference in [-0.5, 0.5).
double circ(double a) { return a - std::round(a); }

}  // namespace

TEST(CylinderParam, OpenCylinderHasVLinearInHeightAndULinearInAngle) {
    const Mesh m = test::cylinder(1.0, 1.5, 48, false);
    Report report;
    const CylinderParam p = parameterize_cylinder(m, all_triangles(m), -1, {}, report);
    ASSERT_TRUE(p.ok);
    const Vec3 s = m.positions[p.start_vertex];
    const double z0 = s.z(), a0 = angle_of(s);
    double worst_v = 0.0, worst_u = 0.0;
    for (size_t i = 0; i < p.vertices.size(); ++i) {
        const Vec3& x = m.positions[p.vertices[i]];
        const double want_v = std::abs(x.z() - z0) / 3.0;
        // u grows counter-clockwise about the direction of increasing v.
        const double dir = z0 < 0 ? 1.0 : -1.0;
        const double want_u = dir * (angle_of(x) - a0) / (2.0 * M_PI);
        worst_v = std::max(worst_v, std::abs(p.v[i] - want_v));
        worst_u = std::max(worst_u, std::abs(circ(p.u[i] - want_u)));
        EXPECT_GE(p.u[i], 0.0);
        EXPECT_LT(p.u[i], 1.0);
    }
    EXPECT_LT(worst_v, 0.01);
    EXPECT_LT(worst_u, 0.01);  // no twist: the same angle has the same u at every height
    EXPECT_EQ(p.loop0.size(), 48u);
    EXPECT_EQ(p.loop1.size(), 48u);
    EXPECT_GE(p.seam.size(), 2u);
}

TEST(CylinderParam, TubeWithVaryingRadiusAndIrregularRotationHasNoTwist) {
    // A bent tube segment: the middle band of a stepped rod, rotated arbitrarily.
    const Mesh rod = test::stepped_rod(0.4, 0.8, 2.0, 0.6, 40);
    std::vector<int> band;
    for (int t = 0; t < rod.triangle_count(); ++t)
        if (std::abs(triangle_centroid(rod, t).z()) < 1.2) band.push_back(t);
    const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
    const Mesh m = test::transformed(rod, R, Vec3(1, -2, 0.5), 1.0);
    Report report;
    const CylinderParam p = parameterize_cylinder(m, band, -1, {}, report);
    ASSERT_TRUE(p.ok);
    // Vertices of the same generator (angle) share u within 1 %.
    const Vec3 s = R.transpose() * (m.positions[p.start_vertex] - Vec3(1, -2, 0.5));
    const double dir = s.z() < 0 ? 1.0 : -1.0;
    double worst = 0.0;
    for (size_t i = 0; i < p.vertices.size(); ++i) {
        const Vec3 x = rod.positions[p.vertices[i]];
        worst = std::max(worst, std::abs(circ(p.u[i] - dir * (angle_of(x) - angle_of(s)) / (2 * M_PI))));
    }
    EXPECT_LT(worst, 0.01);
}

TEST(CylinderParam, StartVertexChoosesTheV0LoopAndTheUOrigin) {
    const Mesh m = test::cylinder(1.0, 1.0, 32, false);
    const std::vector<int> top = test::ring_near(m, 1.0);
    Report report;
    const CylinderParam p = parameterize_cylinder(m, all_triangles(m), top[5], {}, report);
    ASSERT_TRUE(p.ok);
    EXPECT_EQ(p.start_vertex, top[5]);
    EXPECT_NEAR(p.u[p.local_index(top[5])], 0.0, 1e-12);
    for (int v : top) EXPECT_NEAR(p.v[p.local_index(v)], 0.0, 1e-12);
    for (int v : test::ring_near(m, -1.0)) EXPECT_NEAR(p.v[p.local_index(v)], 1.0, 1e-12);
}

TEST(CylinderParam, EveryVertexMapsBackOntoItself) {
    const Mesh m = test::cylinder(1.0, 1.0, 24, false);
    Report report;
    const CylinderParam p = parameterize_cylinder(m, all_triangles(m), -1, {}, report);
    ASSERT_TRUE(p.ok);
    std::vector<Eigen::Vector2d> uv;
    for (size_t i = 0; i < p.vertices.size(); ++i) uv.emplace_back(p.u[i], p.v[i]);
    const auto pts = map_to_surface(m, p, uv);
    for (size_t i = 0; i < pts.size(); ++i) {
        EXPECT_TRUE(pts[i].inside);
        EXPECT_LT((pts[i].position - m.positions[p.vertices[i]]).norm(), 1e-9);
    }
}

TEST(CylinderParam, APolylineInUVLandsAtItsHeightAndAngle) {
    const Mesh m = test::cylinder(1.0, 1.0, 48, false);
    Report report;
    const CylinderParam p = parameterize_cylinder(m, all_triangles(m), -1, {}, report);
    ASSERT_TRUE(p.ok);
    const Vec3 s = m.positions[p.start_vertex];
    const double dir = s.z() < 0 ? 1.0 : -1.0;
    std::vector<Eigen::Vector2d> uv;
    for (int i = 0; i < 37; ++i) uv.emplace_back(i / 37.0 + 0.013, 0.3 + 0.2 * std::sin(i * 0.5));
    const auto pts = map_to_surface(m, p, uv);
    for (size_t i = 0; i < pts.size(); ++i) {
        ASSERT_TRUE(pts[i].inside);
        EXPECT_NEAR(std::abs(pts[i].position.z() - s.z()) / 2.0, uv[i].y(), 0.01);
        EXPECT_NEAR(circ(dir * (angle_of(pts[i].position) - angle_of(s)) / (2 * M_PI) - uv[i].x()), 0.0, 0.01);
    }
}

TEST(CylinderParam, VertexUvIsContinuousAcrossTheSeam) {
    const Mesh m = test::cylinder(1.0, 1.0, 32, false);
    Report report;
    const CylinderParam p = parameterize_cylinder(m, all_triangles(m), -1, {}, report);
    ASSERT_TRUE(p.ok);
    const auto uv = vertex_uv(p, p.loop0);
    for (size_t i = 1; i < uv.size(); ++i) EXPECT_NEAR(uv[i].x() - uv[i - 1].x(), 1.0 / 32, 1e-3);
    EXPECT_NEAR(uv.back().x() - uv.front().x(), 31.0 / 32, 1e-3);
}

TEST(CylinderParam, DiskIsNotABand) {
    const Mesh m = test::sphere(1.0, 16);
    std::vector<int> cap;
    for (int t = 0; t < m.triangle_count(); ++t)
        if (triangle_centroid(m, t).z() > 0.5) cap.push_back(t);
    Report report;
    EXPECT_FALSE(parameterize_cylinder(m, cap, -1, {}, report).ok);
    EXPECT_TRUE(report.has("cylinder_not_a_band"));
    Report r2;
    const Mesh c = test::cylinder(1.0, 1.0, 16, false);
    EXPECT_FALSE(parameterize_cylinder(c, all_triangles(c), test::ring_near(c, 0.0)[0], {}, r2).ok);
    EXPECT_TRUE(r2.has("cylinder_bad_start"));
}

TEST(CylinderParam, UOffsetAlignsTwoParameterisationsWithDifferentStarts) {
    const Mesh m = test::cylinder(1.0, 1.0, 40, false);
    const std::vector<int> bottom = test::ring_near(m, -1.0);
    Report report;
    const CylinderParam ps = parameterize_cylinder(m, all_triangles(m), bottom[0], {}, report);
    const CylinderParam pt = parameterize_cylinder(m, all_triangles(m), bottom[11], {}, report);
    ASSERT_TRUE(ps.ok && pt.ok);
    std::vector<Vec3> xs, xt;
    for (int v : ps.loop0) xs.push_back(m.positions[v]);
    for (int v : pt.loop0) xt.push_back(m.positions[v]);
    const auto av = alignment_values(xs, LocalFrame{}, xt, LocalFrame{});
    std::vector<double> us, ut;
    for (int v : ps.loop0) us.push_back(ps.u[ps.local_index(v)]);
    for (int v : pt.loop0) ut.push_back(pt.u[pt.local_index(v)]);
    const double uo = align_u_offset(us, av[0], ut, av[1], {});
    // Start 11 of 40 vertices further counter-clockwise: the source u maps to target u - 11/40.
    EXPECT_NEAR(circ(uo - (1.0 - 11.0 / 40.0)), 0.0, 0.005);
    // And a source vertex maps onto itself through the offset.
    for (int v : ps.loop0) {
        const double target_u = ps.u[ps.local_index(v)] + uo;
        EXPECT_NEAR(circ(target_u - pt.u[pt.local_index(v)]), 0.0, 0.01);
    }
}
