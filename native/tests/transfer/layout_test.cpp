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

TEST(Borders, EachPairsShareOfTheBorderLengthAndTheForeignShare) {
    const Mesh rod = test::capsule(0.3, 2.0, 24);
    const MeshEdges edges = build_mesh_edges(rod);
    // four bands: three borders, zigzag rings around the rod
    const BorderProfile source = part_borders(rod, edges, bands(rod, 4));
    ASSERT_EQ(source.size(), 3u);
    EXPECT_FALSE(source.count({0, 2}));
    double total = 0.0;
    for (const auto& [pair, share] : source) total += share;
    EXPECT_NEAR(total, 1.0, 1e-12);
    for (const auto& [pair, share] : source) EXPECT_GT(share, 0.15);
    EXPECT_NEAR(foreign_border_share(source, source, 0.01), 0.0, 1e-12);
    // bands 1 and 2 swapped: 0 touches 2 and 1 touches 3, which they do not on the source;
    // only the 1-2 border is one the source has
    const BorderProfile swapped = part_borders(rod, edges, bands(rod, 4, {0, 2, 1, 3}));
    EXPECT_NEAR(foreign_border_share(source, swapped, 0.01), 1.0 - swapped.at({1, 2}), 1e-12);
    EXPECT_GT(foreign_border_share(source, swapped, 0.01), 0.3);
    // a pair whose share of the source's border is below min_share counts as not touching
    EXPECT_NEAR(foreign_border_share(source, source, 0.99), 1.0, 1e-12);
    // unlabelled triangles border nothing; one part has no border
    std::vector<int> some = bands(rod, 4);
    for (int& l : some)
        if (l == 1) l = -1;
    const BorderProfile holed = part_borders(rod, edges, some);
    ASSERT_EQ(holed.size(), 1u);
    EXPECT_NEAR(holed.at({2, 3}), 1.0, 1e-12);
    EXPECT_TRUE(part_borders(rod, edges, std::vector<int>(rod.triangle_count(), 0)).empty());
    EXPECT_EQ(foreign_border_share(source, {}, 0.01), 0.0);
}
