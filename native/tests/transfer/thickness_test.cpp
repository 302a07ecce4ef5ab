#include "analysis/test_shapes.h"
#include "fixtures/broken_meshes.h"

#include "segtransfer/mesh/intake.h"
#include "segtransfer/transfer/thickness.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

using namespace segtransfer;

namespace {

Mesh inside_out(Mesh m) {
    for (auto& f : m.triangles) std::swap(f[1], f[2]);
    return m;
}

// 0 below z = 0, 1 above.
std::vector<int> halves(const Mesh& m) {
    std::vector<int> out(m.triangle_count());
    for (int t = 0; t < m.triangle_count(); ++t) out[t] = triangle_centroid(m, t).z() > 0 ? 1 : 0;
    return out;
}

}  // namespace

TEST(Thickness, IsTheDistanceThroughTheShapeAlongTheInwardNormal) {
    // A slab 2 x 0.5 x 2: through its broad faces the shape is 0.5 thick (the two rays 15
    // degrees off the normal make the median 0.5 / cos 15 deg).
    const Mesh slab = test::box(1.0, 0.25, 1.0, 8);
    const double expected = 0.5 / std::cos(15.0 * M_PI / 180.0);
    for (const Mesh& m : {slab, inside_out(slab)}) {
        const auto thickness = triangle_thickness(m);
        ASSERT_EQ(thickness.size(), m.triangles.size());
        int broad = 0;
        for (int t = 0; t < m.triangle_count(); ++t) {
            const Vec3 n = triangle_normal(m, t);
            if (std::abs(n.y()) < 0.99) continue;
            ++broad;
            const Vec3 c = triangle_centroid(m, t);
            // away from the rim, where the tilted rays leave through a side face
            if (std::abs(c.x()) < 0.8 && std::abs(c.z()) < 0.8) EXPECT_NEAR(thickness[t], expected, 1e-4);
        }
        EXPECT_EQ(broad, 2 * 2 * 8 * 8);
    }
}

TEST(Thickness, AnOpenSheetHasNoThicknessAndNoProfile) {
    Report report;
    const Mesh sheet = intake_polygons(fixtures::triangle_grid(6), IntakeOptions{}, report);
    const auto thickness = triangle_thickness(sheet);
    EXPECT_TRUE(std::all_of(thickness.begin(), thickness.end(), [](double d) { return d == 0.0; }));
    EXPECT_TRUE(part_thickness_profile(sheet, thickness, std::vector<int>(sheet.triangle_count(), 0)).empty());
    EXPECT_TRUE(triangle_thickness(Mesh{}).empty());
}

TEST(Thickness, TheProfileTellsAThickPartFromAThinOneWhateverTheSize) {
    // A rod 0.2 thick below z = 0 and 0.6 above: the upper part is about ln 3 thicker.
    const Mesh rod = test::stepped_rod(0.1, 0.3, 1.5, 0.05, 48);
    const auto labels = halves(rod);
    const ThicknessProfile profile = part_thickness_profile(rod, triangle_thickness(rod), labels);
    ASSERT_EQ(profile.size(), 2u);
    EXPECT_NEAR(profile.at(1) - profile.at(0), std::log(3.0), 0.25);
    EXPECT_LT(profile.at(0), 0.0);
    EXPECT_GT(profile.at(1), 0.0);
    // Ten times larger, turned and moved: the same profile.
    const Mesh big = test::transformed(rod, Eigen::Matrix3d(Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized())),
                                       Vec3(5, -2, 1), 10.0);
    const ThicknessProfile big_profile = part_thickness_profile(big, triangle_thickness(big), labels);
    for (int part : {0, 1}) EXPECT_NEAR(big_profile.at(part), profile.at(part), 0.01);  // float rays

    // The distance: 0 for the same labels; swapping the parts costs about ln 3 (shares sum to 1).
    const AreaShares shares = part_area_shares(rod, labels);
    EXPECT_NEAR(thickness_distance(profile, shares, big_profile), 0.0, 0.01);
    std::vector<int> swapped = labels;
    for (int& l : swapped) l = 1 - l;
    const ThicknessProfile swapped_profile = part_thickness_profile(rod, triangle_thickness(rod), swapped);
    EXPECT_NEAR(thickness_distance(profile, shares, swapped_profile), std::log(3.0), 0.4);
    // A part the target lacks counts nothing here (the part areas' distance sees it).
    std::vector<int> one(labels.size(), 0);
    const ThicknessProfile one_profile = part_thickness_profile(rod, triangle_thickness(rod), one);
    EXPECT_NEAR(one_profile.at(0), 0.0, 1e-12);
    EXPECT_NEAR(thickness_distance(profile, shares, one_profile), shares.at(0) * std::abs(profile.at(0)), 1e-12);
}
