#include "analysis/test_shapes.h"
#include "fixtures/shapes.h"

#include "segtransfer/analysis/msp.h"
#include "segtransfer/analysis/surface_functions.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <cstdio>

using namespace segtransfer;

namespace {

MspValues msp_of(const Mesh& m, int directions = 16) {
    Report report;
    const MeshTopology topo = build_topology(m);
    return compute_msp(m, topo, directions, Progress(), report);
}

}  // namespace

TEST(Msp, LongCylinderAwayFromTheEndsIsTheCircumference) {
    const double r = 1.0;
    const Mesh m = test::cylinder(r, 6.0, 64);
    const MspValues msp = msp_of(m);
    int checked = 0;
    for (int v = 0; v < m.vertex_count(); ++v) {
        if (std::abs(m.positions[v].z()) > 4.0) continue;
        EXPECT_NEAR(msp.perimeter[v], 2.0 * M_PI * r, 0.02 * 2.0 * M_PI * r) << "vertex " << v;
        EXPECT_NEAR(msp.depth[v], 2.0 * r, 0.02 * 2.0 * r) << "vertex " << v;
        ++checked;
    }
    EXPECT_GT(checked, 1000);
    RecordProperty("steps_per_vertex", std::to_string(double(msp.steps) / m.vertex_count()));
    std::printf("vertices %d steps/vertex %.1f\n", m.vertex_count(), double(msp.steps) / m.vertex_count());
}

TEST(Msp, SphereIsAGreatCircle) {
    const double r = 2.5;
    const Mesh m = test::sphere(r, 64);
    const MspValues msp = msp_of(m);
    for (int v = 0; v < m.vertex_count(); ++v)
        EXPECT_NEAR(msp.perimeter[v], 2.0 * M_PI * r, 0.02 * 2.0 * M_PI * r) << "vertex " << v;
}

TEST(Msp, ScalesWithTheMesh) {
    const Mesh m = test::capsule(0.7, 2.0, 40);
    const Mesh big = test::transformed(m, Eigen::Matrix3d::Identity(), Vec3::Zero(), 3.5);
    const MspValues a = msp_of(m), b = msp_of(big);
    for (int v = 0; v < m.vertex_count(); ++v)
        EXPECT_NEAR(b.perimeter[v], 3.5 * a.perimeter[v], 1e-9 * b.perimeter[v]);
}

TEST(Msp, RigidMotionChangesNothing) {
    const Mesh m = test::stepped_rod(0.5, 1.0, 3.0, 0.6, 48);
    const Eigen::Matrix3d rotation =
        Eigen::AngleAxisd(0.9, Vec3(1.0, 2.0, -0.5).normalized()).toRotationMatrix();
    const Mesh moved = test::transformed(m, rotation, Vec3(10.0, -3.0, 7.0), 1.0);
    const MspValues a = msp_of(m), b = msp_of(moved);
    for (int v = 0; v < m.vertex_count(); ++v)
        EXPECT_NEAR(b.perimeter[v], a.perimeter[v], 1e-7 * a.perimeter[v]);
}

TEST(Msp, TwoResolutionsAgree) {
    const Mesh coarse = test::stepped_rod(0.5, 1.0, 3.0, 0.8, 32);
    const Mesh fine = test::stepped_rod(0.5, 1.0, 3.0, 0.8, 96);
    const MspValues a = msp_of(coarse), b = msp_of(fine);
    // Compare at each coarse vertex with the nearest fine vertex.
    int within = 0, total = 0;
    double worst = 0.0;
    for (int v = 0; v < coarse.vertex_count(); ++v) {
        int best = 0;
        double best_d = 1e300;
        for (int u = 0; u < fine.vertex_count(); ++u) {
            const double d = (fine.positions[u] - coarse.positions[v]).squaredNorm();
            if (d < best_d) best_d = d, best = u;
        }
        const double rel = std::abs(b.perimeter[best] - a.perimeter[v]) / a.perimeter[v];
        worst = std::max(worst, rel);
        within += rel <= 0.05;
        ++total;
    }
    EXPECT_GE(within, 0.98 * total) << "worst relative difference " << worst;
}

TEST(Msp, OpenCylinderIgnoresSlicesIntoTheHoles) {
    const Mesh m = test::cylinder(1.0, 3.0, 48, /*caps=*/false);
    Report report;
    const MeshTopology topo = build_topology(m);
    const MspValues msp = compute_msp(m, topo, 16, Progress(), report);
    EXPECT_TRUE(report.has("msp_open_contour"));
    for (int v = 0; v < m.vertex_count(); ++v)
        EXPECT_NEAR(msp.perimeter[v], 2.0 * M_PI, 0.03 * 2.0 * M_PI);
}

TEST(Msp, FlatSheetIsUnresolvedButFilled) {
    // A single open square sheet: no slice through any vertex closes.
    Mesh m;
    const int n = 8;
    for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j) m.positions.emplace_back(i, j, 0.0);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            const int a = i * (n + 1) + j;
            m.triangles.push_back({a, a + n + 1, a + n + 2});
            m.triangles.push_back({a, a + n + 2, a + 1});
        }
    m.triangle_polygon.resize(m.triangles.size(), 0);
    Report report;
    const MeshTopology topo = build_topology(m);
    const MspValues msp = compute_msp(m, topo, 16, Progress(), report);
    EXPECT_TRUE(report.has("msp_unresolved"));
    for (double p : msp.perimeter) EXPECT_TRUE(std::isfinite(p) && p > 0.0);
}

TEST(Msp, SliceThroughAPoleOfTheSphereIsAMeridian) {
    const Mesh m = test::sphere(1.0, 48);
    const MeshTopology topo = build_topology(m);
    // Vertex 0 is the south pole, normal -z; any plane normal in the xy plane.
    const SliceContour s = trace_slice(m, topo, 0, Vec3(0.3, 0.9, 0.0).normalized());
    EXPECT_NEAR(s.perimeter, 2.0 * M_PI, 0.01 * 2.0 * M_PI);
    EXPECT_NEAR(s.depth, 2.0, 0.01);
    EXPECT_FALSE(s.open);
}

TEST(Msp, DISABLED_DebugSteps) {  // prints the perimeter of each plane at one vertex
    const Mesh m = test::cylinder(1.0, 6.0, 64);
    const MeshTopology topo = build_topology(m);
    int v = 0;
    for (int u = 0; u < m.vertex_count(); ++u)
        if (std::abs(m.positions[u].z()) < 0.05) { v = u; break; }
    const Vec3 n = topo.vertex_normals[v];
    Vec3 t = Vec3(0, 0, 1).cross(n).normalized();
    for (int i = 0; i < 16; ++i) {
        const double a = M_PI * i / 16;
        const Vec3 d = std::cos(a) * t + std::sin(a) * n.cross(t);
        const SliceContour s = trace_slice(m, topo, v, d);
        std::printf("dir %d perimeter %.3f steps %ld\n", i, s.perimeter, s.steps);
    }
}

TEST(Msp, TracingEveryFewVerticesAgreesWithTracingAll) {
    const Mesh m = test::stepped_rod(0.5, 1.0, 3.0, 0.8, 64);
    Report report;
    const MeshTopology topo = build_topology(m);
    const MspValues all = compute_msp(m, topo, 16, Progress(), report, 0);
    for (int hops : {1, 2}) {
        const MspValues some = compute_msp(m, topo, 16, Progress(), report, hops);
        EXPECT_LT(some.traced_vertices, m.vertex_count() / (hops == 1 ? 2 : 5));
        // Away from the round ends, where the MSP climbs steeply towards the poles.
        int within = 0, body = 0;
        for (int v = 0; v < m.vertex_count(); ++v) {
            if (std::abs(m.positions[v].z()) > 3.0) continue;
            ++body;
            within += std::abs(some.perimeter[v] - all.perimeter[v]) <= 0.05 * all.perimeter[v];
        }
        EXPECT_GE(within, (hops == 1 ? 0.97 : 0.95) * body) << "hops " << hops << ": " << within << " of " << body;
    }
}

TEST(Msp, GuidedTracingBetweenSpacedVerticesFollowsTracingAll) {
    // A posed biped (arms, legs, head, fingers of slices meeting at the joints) and the stepped
    // rod: the vertices between the traced ones, traced over their neighbours' minimum planes,
    // keep the full tracing's value far more often than their neighbours' mean does, in a
    // fraction of its work.
    fixtures::ShapeParams p;
    p.target_faces = 10000;
    p.pose = 0.5;
    for (const Mesh& m : {fixtures::to_mesh(fixtures::make_shape(p)), test::stepped_rod(0.5, 1.0, 3.0, 0.8, 64)}) {
        Report report;
        const MeshTopology topo = build_topology(m);
        const MspValues all = compute_msp(m, topo, 16, Progress(), report, 0);
        const MspValues mean = compute_msp(m, topo, 16, Progress(), report, 1, false);
        const MspValues guided = compute_msp(m, topo, 16, Progress(), report, 1, true);
        EXPECT_EQ(guided.traced_vertices, mean.traced_vertices);
        EXPECT_EQ(guided.traced_vertices + guided.guided_vertices, m.vertex_count());
        EXPECT_LT(guided.steps, 0.5 * all.steps);
        auto within = [&](const MspValues& some) {
            int n = 0;
            for (int v = 0; v < m.vertex_count(); ++v)
                n += std::abs(some.perimeter[v] - all.perimeter[v]) <= 0.05 * all.perimeter[v];
            return static_cast<double>(n) / m.vertex_count();
        };
        const double w_guided = within(guided), w_mean = within(mean);
        // Measured: biped 0.959 guided against 0.811 by the mean, rod 1.0 against 0.948; the
        // work 0.41 and 0.36 of tracing every vertex.
        EXPECT_GE(w_guided, 0.93) << "mean fill " << w_mean;
        EXPECT_GT(w_guided, w_mean + 0.04);
        // The same result whatever the threads do.
        const MspValues again = compute_msp(m, topo, 16, Progress(), report, 1, true);
        EXPECT_EQ(again.perimeter, guided.perimeter);
    }
}
