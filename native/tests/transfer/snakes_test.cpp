#include "analysis/test_shapes.h"
#include "transfer/transfer_checks.h"

#include "segtransfer/analysis/feature.h"
#include "segtransfer/transfer/boundaries.h"
#include "segtransfer/transfer/snakes.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace segtransfer;

namespace {

constexpr double kGroove = 0.3;

// Capsule of radius 0.5 (axis z, |z| <= 2 on the body) with a concave ring groove at z = 0.3.
Mesh grooved_capsule(int segments) {
    std::vector<std::pair<double, double>> profile;
    const double r = 0.5, hl = 2.0;
    const int cap = segments / 4;
    for (int i = 0; i <= cap; ++i) {
        const double a = 0.5 * M_PI * i / cap;
        profile.push_back({-hl - r * std::cos(a), i == 0 ? 0.0 : r * std::sin(a)});
    }
    const double h = 2.0 * M_PI * r / segments;
    const int body = static_cast<int>(std::round(2.0 * hl / h));
    for (int i = 1; i < body; ++i) {
        const double z = -hl + 2.0 * hl * i / body;
        const double d = (z - kGroove) / 0.06;
        profile.push_back({z, r - 0.1 * std::exp(-d * d)});
    }
    for (int i = cap; i >= 0; --i) {
        const double a = 0.5 * M_PI * i / cap;
        profile.push_back({hl + r * std::cos(a), i == 0 ? 0.0 : r * std::sin(a)});
    }
    return test::revolve(profile, segments);
}

}  // namespace

TEST(Snakes, SnakeOnACapsuleConvergesToTheConcaveGroove) {
    const Mesh m = grooved_capsule(96);
    const MeshTopology topo = build_topology(m);
    const std::vector<double> feature = compute_dihedral_feature(m, topo).feature;
    // The source boundary runs in the groove; the target snake starts 0.15 above it.
    const std::vector<int> groove = test::ring_near(m, kGroove);
    const FittingPlane plane = fit_loop_plane(m, groove);
    SnakeOptions o;
    o.search_range = 0.05;  // 0.25 units on this 5-unit capsule
    const SnakeReference ref = make_snake_reference(m, groove, feature, plane.centroid, plane.normal,
                                                    Vec3::UnitZ(), o);
    const std::vector<int> start = test::ring_near(m, kGroove + 0.15);
    Report report;
    const SnakeResult r = refine_boundary(m, topo, feature, snaxels_from_vertices(start), ref, 5.0, o,
                                          Progress(), report);
    EXPECT_TRUE(r.converged);
    EXPECT_FALSE(report.has("snake_iteration_bound"));
    EXPECT_GT(r.feature_weight, 0.9);
    const double spacing = 2.0 * M_PI * 0.5 / 96;
    double worst = 0.0;
    for (const Vec3& p : r.positions) worst = std::max(worst, std::abs(p.z() - kGroove));
    EXPECT_LT(worst, 1.5 * spacing);
    EXPECT_EQ(r.nearest_vertices.size(), start.size());
}

TEST(Snakes, OnAFlatRegionTheShapeTermStraightensAWavyBoundary) {
    const Mesh m = test::cylinder(0.5, 1.0, 64, false);
    const MeshTopology topo = build_topology(m);
    const std::vector<double> feature = compute_dihedral_feature(m, topo).feature;
    // Source: a straight ring (offsets 0). Target: a zigzag between two rings.
    const std::vector<int> ring = test::ring_near(m, 0.0);
    const std::vector<int> upper = test::ring_near(m, 0.06);
    ASSERT_NE(m.positions[upper[0]].z(), m.positions[ring[0]].z());
    std::vector<int> zigzag;
    for (size_t i = 0; i < ring.size(); ++i) zigzag.push_back(i % 2 ? upper[i] : ring[i]);
    const FittingPlane plane = fit_loop_plane(m, ring);
    SnakeOptions o;
    const SnakeReference ref = make_snake_reference(m, ring, feature, plane.centroid, plane.normal, Vec3::UnitZ(), o);
    Report report;
    const SnakeResult r = refine_boundary(m, topo, feature, snaxels_from_vertices(zigzag), ref, 0.0, o,
                                          Progress(), report);
    EXPECT_TRUE(r.converged);
    EXPECT_LT(r.feature_weight, 0.01);  // flat everywhere: the feature term is off
    const FittingPlane before = fit_loop_plane(m, zigzag);
    const FittingPlane after = fit_plane(r.positions);
    EXPECT_LT(after.extent, 0.25 * before.extent);
}

TEST(Snakes, IterationBoundIsReported) {
    const Mesh m = grooved_capsule(64);
    const MeshTopology topo = build_topology(m);
    const std::vector<double> feature = compute_dihedral_feature(m, topo).feature;
    const std::vector<int> groove = test::ring_near(m, kGroove);
    const FittingPlane plane = fit_loop_plane(m, groove);
    SnakeOptions o;
    o.search_range = 0.05;
    o.max_iterations = 2;
    const SnakeReference ref = make_snake_reference(m, groove, feature, plane.centroid, plane.normal, Vec3::UnitZ(), o);
    Report report;
    const SnakeResult r = refine_boundary(m, topo, feature, snaxels_from_vertices(test::ring_near(m, kGroove + 0.15)),
                                          ref, 5.0, o, Progress(), report);
    EXPECT_FALSE(r.converged);
    EXPECT_EQ(r.iterations, 2);
    EXPECT_TRUE(report.has("snake_iteration_bound"));
}

TEST(Snakes, PointsInTrianglesBecomeSnaxelsOnTheirEdges) {
    const Mesh m = test::cylinder(0.5, 1.0, 16, false);
    SurfacePoint p;
    p.triangle = 3;
    p.bary = Eigen::Vector3d(0.6, 0.35, 0.05);
    const std::vector<Snaxel> s = snaxels_from_points(m, {p});
    ASSERT_EQ(s.size(), 1u);
    const auto& f = m.triangles[3];
    EXPECT_EQ(s[0].a, f[0]);
    EXPECT_EQ(s[0].b, f[1]);
    EXPECT_NEAR(s[0].t, 0.35 / 0.95, 1e-12);
    Report report;
    refine_boundary(m, build_topology(m), std::vector<double>(m.vertex_count(), 0.0), s, SnakeReference{}, 0.0, {},
                    Progress(), report);
    EXPECT_TRUE(report.has("snake_too_short"));
}
