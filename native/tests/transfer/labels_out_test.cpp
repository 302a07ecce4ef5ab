#include "analysis/test_shapes.h"
#include "transfer/transfer_checks.h"

#include "segtransfer/transfer/labels_out.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

using namespace segtransfer;

namespace {

std::vector<int> every_kth(const std::vector<int>& ring, int k) {
    std::vector<int> out;
    for (size_t i = 0; i < ring.size(); i += k) out.push_back(ring[i]);
    return out;
}

}  // namespace

TEST(LabelsOut, SparseSeedsSnapToTheWholeRing) {
    const Mesh m = test::capsule(0.5, 2.0, 48);
    const MeshTopology topo = build_topology(m);
    const std::vector<int> ring = test::ring_near(m, 1.0);
    Report report;
    const std::vector<int> loop = snap_loop(m, topo, every_kth(ring, 6), 0, report);
    EXPECT_TRUE(test::is_edge_loop(topo, loop));
    EXPECT_EQ(std::set<int>(loop.begin(), loop.end()), std::set<int>(ring.begin(), ring.end()));
}

TEST(LabelsOut, DetourSeedGivesASimpleLoopWithoutSpikes) {
    const Mesh m = test::capsule(0.5, 2.0, 48);
    const MeshTopology topo = build_topology(m);
    const std::vector<int> ring = test::ring_near(m, 1.0);
    std::vector<int> seeds = every_kth(ring, 4);
    // One seed two rings above, and a repeated seed: the loop must stay simple.
    seeds.insert(seeds.begin() + 3, test::ring_near(m, 1.14)[13]);
    seeds.insert(seeds.begin() + 6, seeds[5]);
    Report report;
    const std::vector<int> loop = snap_loop(m, topo, seeds, 0, report);
    EXPECT_TRUE(test::is_edge_loop(topo, loop));
    EXPECT_EQ(std::set<int>(loop.begin(), loop.end()).size(), loop.size());
}

TEST(LabelsOut, TwoRingsCutACapsuleIntoThreeCorrectlyLabelledPieces) {
    const Mesh m = test::capsule(0.5, 2.0, 48);
    const MeshTopology topo = build_topology(m);
    const std::vector<int> lo = test::ring_near(m, -1.0), hi = test::ring_near(m, 1.0);
    const double z_lo = m.positions[lo[0]].z(), z_hi = m.positions[hi[0]].z();
    Report report;
    const TargetLabels out = label_target(
        m, topo, {every_kth(lo, 5), every_kth(hi, 7)},
        [](int r, const SurfaceCut& cut) {
            const double z = cut.region_centroid[r].z();
            return z < -1.0 ? 0 : (z > 1.0 ? 2 : 1);
        },
        {}, report);
    EXPECT_EQ(report.counter("labels_out.regions"), 3);
    int wrong = 0;
    for (int t = 0; t < m.triangle_count(); ++t) {
        const double z = triangle_centroid(m, t).z();
        const int want = z < z_lo ? 0 : (z > z_hi ? 2 : 1);
        wrong += out.triangle_labels[t] != want;
    }
    EXPECT_EQ(wrong, 0);
    EXPECT_EQ(out.polygon_labels, out.triangle_labels);  // one polygon per triangle here
    EXPECT_FALSE(report.has("labels_out_loop_not_separating"));
}

TEST(LabelsOut, EquatorHalvesTheSphere) {
    const Mesh m = test::sphere(1.0, 64);
    const MeshTopology topo = build_topology(m);
    Report report;
    const std::vector<int> loop = snap_loop(m, topo, every_kth(test::ring_near(m, 0.0), 8), 0, report);
    const SurfaceCut cut = cut_surface(m, topo, {loop}, {}, report);
    ASSERT_EQ(cut.region_count(), 2);
    EXPECT_NEAR(cut.region_area[0] / cut.region_area[1], 1.0, 0.01);
    EXPECT_GT(std::abs(cut.region_centroid[0].z()), 0.4);
    const std::vector<int> labels = label_cut_regions(cut, std::vector<int>{7, 9});
    EXPECT_EQ(std::set<int>(labels.begin(), labels.end()), (std::set<int>{7, 9}));
}

TEST(LabelsOut, SliverBetweenAdjacentRingsIsMerged) {
    const Mesh m = test::capsule(0.5, 2.0, 48);
    const MeshTopology topo = build_topology(m);
    const std::vector<int> a = test::ring_near(m, 0.0);
    const double z = m.positions[a[0]].z();
    const std::vector<int> b = test::ring_near(m, z + 0.05);
    ASSERT_NE(m.positions[b[0]].z(), z);
    LabelsOutOptions o;
    o.merge_area_ratio = 0.02;
    Report report;
    const SurfaceCut cut = cut_surface(m, topo, {a, b}, o, report);
    EXPECT_EQ(cut.region_count(), 2);
    EXPECT_EQ(report.counter("labels_out.merged"), 1);
    EXPECT_TRUE(report.has("labels_out_loop_not_separating"));
    Report plain;
    EXPECT_EQ(cut_surface(m, topo, {a, b}, {}, plain).region_count(), 3);
}

TEST(LabelsOut, SeedsOnTwoComponentsFailToSnapWithAWarning) {
    const Mesh one = test::sphere(1.0, 16);
    const Mesh m = test::joined(one, test::transformed(one, Eigen::Matrix3d::Identity(), Vec3(5, 0, 0), 1.0));
    const MeshTopology topo = build_topology(m);
    Report report;
    EXPECT_TRUE(snap_loop(m, topo, {0, 1, one.vertex_count() + 3}, 4, report).empty());
    ASSERT_TRUE(report.has("labels_out_snap_failed"));
    EXPECT_EQ(report.warnings().front().where, "loop 4");
}

TEST(LabelsOut, StepsThatAreNoEdgeAreReported) {
    const Mesh m = test::sphere(1.0, 16);
    const MeshTopology topo = build_topology(m);
    Report report;
    const SurfaceCut cut = cut_surface(m, topo, {{0, m.vertex_count() - 1, 5}}, {}, report);
    EXPECT_TRUE(report.has("labels_out_not_an_edge"));
    EXPECT_EQ(cut.region_count(), 1);
}
