#include "analysis/test_shapes.h"
#include "transfer/transfer_checks.h"

#include "segtransfer/transfer/volumetric.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

using namespace segtransfer;

namespace {

MspBoundary at(double ratio, double gradient) {
    MspBoundary b;
    b.ratio = ratio;
    b.msp_gradient = gradient;
    return b;
}

// A rod along z with a synthetic MSP gradient bump at z = z0 (and optionally a second at z1).
struct Rod {
    Mesh mesh;
    MeshTopology topo;
    Skeleton skeleton;
    std::vector<double> gradient;
};

Rod rod_with_bumps(const std::vector<double>& bumps, double width = 0.12) {
    Rod r;
    r.mesh = test::stepped_rod(0.4, 0.6, 2.0, 0.3, 48);
    r.topo = build_topology(r.mesh);
    r.skeleton = test::polyline_skeleton(r.mesh, {{Vec3(0, 0, -2.3), Vec3(0, 0, 2.5)}}, 0.05);
    r.gradient.assign(r.mesh.vertex_count(), 0.05);
    for (int v = 0; v < r.mesh.vertex_count(); ++v)
        for (double z0 : bumps) {
            const double d = (r.mesh.positions[v].z() - z0) / width;
            r.gradient[v] += std::exp(-d * d);
        }
    return r;
}

}  // namespace

TEST(Volumetric, ProfileSmoothingKeepsTheBumpAndDropsTheNoise) {
    Rod r = rod_with_bumps({0.5});
    // Per-vertex noise (a fixed linear congruential sequence) up to 0.3.
    uint32_t state = 12345;
    for (int v = 0; v < r.mesh.vertex_count(); ++v) {
        state = state * 1664525u + 1013904223u;
        r.gradient[v] += 0.3 * (state >> 8) / double(1u << 24);
    }
    VolumetricOptions o;
    const LinkProfile p = msp_gradient_profile(r.skeleton, r.gradient, 0, o);
    ASSERT_EQ(p.maxima.size(), 1u);
    EXPECT_NEAR(p.ratio[p.maxima[0]] * 4.8 - 2.3, 0.5, 0.1);
    o.smoothing_sigma = 0.0;  // unsmoothed, the noise gives many maxima
    o.min_prominence = 0.0;
    EXPECT_GT(msp_gradient_profile(r.skeleton, r.gradient, 0, o).maxima.size(), 1u);
}

TEST(Volumetric, GraphCutFindsTheKnownStepOfASyntheticProfile) {
    const Rod r = rod_with_bumps({0.4});
    Report report;
    const auto found = find_msp_boundaries(r.mesh, r.topo, r.gradient, r.skeleton, 0, {}, report);
    ASSERT_EQ(found.size(), 1u);
    const MspBoundary& b = found[0];
    EXPECT_TRUE(b.simple_loop);
    EXPECT_TRUE(test::is_edge_loop(r.topo, b.loop));
    EXPECT_EQ(b.loop.size(), 48u);  // once around the rod
    // It lies on the ring of largest gradient, within one ring spacing of the bump.
    const double spacing = 2.0 * M_PI * 0.4 / 48;
    for (int v : b.loop) EXPECT_NEAR(r.mesh.positions[v].z(), 0.4, spacing);
    EXPECT_NEAR(b.ratio, (0.4 + 2.3) / 4.8, 0.01);
    EXPECT_GT(b.msp_gradient, 0.8);
    EXPECT_GT(std::abs(b.plane.normal.z()), 0.99);
    EXPECT_EQ(report.counter("volumetric.boundaries"), 1);
}

TEST(Volumetric, TwoBumpsGiveTwoBoundariesInLinkOrder) {
    const Rod r = rod_with_bumps({-1.0, 1.2});
    Report report;
    const auto found = find_msp_boundaries(r.mesh, r.topo, r.gradient, r.skeleton, 0, {}, report);
    ASSERT_EQ(found.size(), 2u);
    EXPECT_NEAR(found[0].ratio, (-1.0 + 2.3) / 4.8, 0.01);
    EXPECT_NEAR(found[1].ratio, (1.2 + 2.3) / 4.8, 0.01);
}

TEST(Volumetric, FuzzyRegionThatNeverBecomesARingIsReported) {
    Rod r = rod_with_bumps({0.0});
    VolumetricOptions o;
    o.max_fuzzy_nodes = 0;
    // Nodes that own only one side of the rod: the fuzzy region of one node is half a ring.
    for (auto& n : r.skeleton.nodes) n.vertices.clear();
    for (int v = 0; v < r.mesh.vertex_count(); ++v) {
        const int node = r.skeleton.vertex_node[v];
        r.skeleton.nodes[r.mesh.positions[v].x() > 0.05 || node != r.skeleton.vertex_node[v] ? node : 0]
            .vertices.push_back(v);
    }
    Report report;
    EXPECT_TRUE(find_msp_boundaries(r.mesh, r.topo, r.gradient, r.skeleton, 0, o, report).empty());
    EXPECT_TRUE(report.has("volumetric_no_ring"));
}

TEST(Volumetric, MatchingPreservesOrderAndMinimisesEq52) {
    const std::vector<MspBoundary> s = {at(0.2, 1.0), at(0.5, 2.0), at(0.8, 1.0)};
    const std::vector<MspBoundary> t = {at(0.25, 2.0), at(0.55, 1.0)};
    const auto m = match_msp_boundaries(s, t, {});
    ASSERT_EQ(m.size(), 2u);
    EXPECT_EQ(m[0], (std::pair<int, int>{1, 0}));
    EXPECT_EQ(m[1], (std::pair<int, int>{2, 1}));
    // With a cheap skip, a pair that costs more than two skips is left out.
    VolumetricOptions o;
    o.skip_cost = 0.01;
    EXPECT_TRUE(match_msp_boundaries({at(0.2, 1.0)}, {at(0.9, 3.0)}, o).empty());
    EXPECT_EQ(match_msp_boundaries({at(0.2, 1.0)}, {at(0.25, 1.0)}, o).size(), 1u);
}

TEST(Volumetric, TargetRatioFollowsTheAdjacentMatchedBoundaries) {
    const std::vector<MspBoundary> s = {at(0.2, 1.0), at(0.5, 1.0)};
    const std::vector<MspBoundary> t = {at(0.3, 1.0), at(0.7, 1.0)};
    const std::vector<std::pair<int, int>> m = {{0, 0}, {1, 1}};
    EXPECT_NEAR(infer_target_ratio(0.35, s, t, m), 0.5, 1e-12);   // halfway between the pair
    EXPECT_NEAR(infer_target_ratio(0.1, s, t, m), 0.15, 1e-12);   // between the start and the first
    EXPECT_NEAR(infer_target_ratio(0.75, s, t, m), 0.85, 1e-12);  // between the last and the end
    EXPECT_NEAR(infer_target_ratio(0.4, s, t, {}), 0.4, 1e-12);   // nothing matched: the same ratio
}
