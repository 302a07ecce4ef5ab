#include "analysis/test_shapes.h"

#include "segtransfer/eval/metrics.h"
#include "segtransfer/transfer/auto_method.h"
#include "segtransfer/transfer/layout.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace segtransfer;

namespace {

// A rod along z cut into `bands` equal bands, numbered from z = -2 up (or as `order` says).
std::vector<int> bands(const Mesh& m, int count, const std::vector<int>& order = {}) {
    std::vector<int> out(m.triangle_count());
    for (int t = 0; t < m.triangle_count(); ++t) {
        const double z = triangle_centroid(m, t).z();
        const int b = std::clamp(static_cast<int>((z + 2.3) / 4.6 * count), 0, count - 1);
        out[t] = order.empty() ? b : order[b];
    }
    return out;
}

AreaShares equal_shares(int count) {
    AreaShares shares;
    for (int p = 0; p < count; ++p) shares[p] = 1.0 / count;
    return shares;
}

}  // namespace

TEST(Layout, PartsFartherApartAlongTheSurfaceMeasureFartherWhateverTheSizeAndPose) {
    const Mesh rod = test::capsule(0.3, 2.0, 24);
    const std::vector<int> labels = bands(rod, 4);
    const LayoutProfile profile = part_layout(rod, build_mesh_edges(rod), labels);
    ASSERT_EQ(profile.size(), 6u);  // every pair of four parts
    EXPECT_LT(profile.at({0, 1}), profile.at({0, 2}));
    EXPECT_LT(profile.at({0, 2}), profile.at({0, 3}));
    EXPECT_NEAR(profile.at({0, 1}), profile.at({2, 3}), 0.02);  // the rod is symmetric
    // in units of the surface's size: three times larger and turned, the same profile
    const Eigen::Matrix3d turn =
        Eigen::AngleAxisd(0.7, Vec3(1, 2, 0).normalized()).toRotationMatrix();
    const Mesh moved = test::transformed(rod, turn, Vec3(5, -1, 2), 3.0);
    const LayoutProfile same = part_layout(moved, build_mesh_edges(moved), labels);
    for (const auto& [pair, value] : profile) EXPECT_NEAR(same.at(pair), value, 1e-9);
}

TEST(Layout, TheDistanceIsZeroForTheSameOrderAndLargeForAMirroredOrShiftedOne) {
    const Mesh rod = test::capsule(0.3, 2.0, 24);
    const MeshEdges edges = build_mesh_edges(rod);
    const AreaShares shares = equal_shares(5);
    const LayoutProfile source = part_layout(rod, edges, bands(rod, 5));
    EXPECT_NEAR(layout_distance(source, shares, source), 0.0, 1e-12);
    // the other parts in mirrored order (0 stays, 1 2 3 4 -> 4 3 2 1), as fingers labelled from
    // the wrong side of the hand, and shifted by one
    const double mirrored = layout_distance(
        source, shares, part_layout(rod, edges, bands(rod, 5, {0, 4, 3, 2, 1})));
    const double shifted = layout_distance(
        source, shares, part_layout(rod, edges, bands(rod, 5, {1, 2, 3, 4, 0})));
    EXPECT_GT(mirrored, 0.5);
    EXPECT_GT(shifted, 0.5);
    // other proportions, the same order (a giraffe's neck against a cow's): no distance
    LayoutProfile stretched = source;
    for (auto& [pair, value] : stretched) value = 2.5 * value + 0.1;
    EXPECT_NEAR(layout_distance(source, shares, stretched), 0.0, 1e-12);
}

TEST(Layout, TooFewPairsOrUnreachablePartsAreLeftOut) {
    const Mesh rod = test::capsule(0.3, 2.0, 24);
    const MeshEdges edges = build_mesh_edges(rod);
    // two parts: one pair, no correlation to measure
    const LayoutProfile two = part_layout(rod, edges, bands(rod, 2));
    EXPECT_EQ(two.size(), 1u);
    EXPECT_EQ(layout_distance(two, equal_shares(2), two), 0.0);
    // a target without part 3: only the pairs both have count
    LayoutProfile source = part_layout(rod, edges, bands(rod, 4));
    LayoutProfile target = part_layout(rod, edges, bands(rod, 4, {0, 1, 2, 2}));
    EXPECT_EQ(target.size(), 3u);
    EXPECT_GE(layout_distance(source, equal_shares(4), target), 0.0);
    // a separate piece of its own part: no path to the others, no pair
    const Mesh two_pieces = test::joined(
        rod, test::transformed(rod, Eigen::Matrix3d::Identity(), Vec3(3, 0, 0), 1.0));
    std::vector<int> labels = bands(rod, 3);
    labels.resize(two_pieces.triangle_count(), 3);
    const LayoutProfile apart = part_layout(two_pieces, build_mesh_edges(two_pieces), labels);
    EXPECT_EQ(apart.size(), 3u);
    EXPECT_FALSE(apart.count({0, 3}));
    // nothing labelled, or one part
    EXPECT_TRUE(part_layout(rod, edges, std::vector<int>(rod.triangle_count(), -1)).empty());
    EXPECT_TRUE(part_layout(rod, edges, std::vector<int>(rod.triangle_count(), 0)).empty());
}
