#include "analysis/test_shapes.h"
#include "transfer/transfer_checks.h"

#include "fixtures/shapes.h"
#include "segtransfer/mesh/intake.h"
#include "segtransfer/transfer/association.h"

#include <gtest/gtest.h>

#include <cmath>

using namespace segtransfer;

namespace {

Boundary boundary_with_plane(const Vec3& c, const Vec3& n, double radius) {
    Boundary b;
    b.plane.centroid = c;
    b.plane.normal = n.normalized();
    b.plane.radius = radius;
    return b;
}

// Joint positions along the bones of the named parts, from the body outwards.
std::vector<Vec3> chain_of(const fixtures::Shape& s, const std::vector<std::string>& parts) {
    std::vector<const fixtures::Bone*> bones;
    for (const auto& b : s.bones)
        for (const auto& name : parts)
            if (s.parts[b.part].name == name) bones.push_back(&b);
    const fixtures::Bone* first = nullptr;
    for (const auto* b : bones) {
        bool inner = false;
        for (const auto* o : bones) inner = inner || o->to == b->from;
        if (!inner) first = b;
    }
    std::vector<Vec3> chain{s.joints[first->from].position};
    for (const fixtures::Bone* b = first; b;) {
        chain.push_back(s.joints[b->to].position);
        const fixtures::Bone* next = nullptr;
        for (const auto* o : bones)
            if (o->from == b->to) next = o;
        b = next;
    }
    return chain;
}

double ratio_of_point(const std::vector<Vec3>& chain, const Vec3& p) {
    double total = 0.0, at = 0.0, best = 1e300;
    std::vector<double> s{0.0};
    for (size_t i = 1; i < chain.size(); ++i) s.push_back(total += (chain[i] - chain[i - 1]).norm());
    for (size_t i = 0; i < chain.size(); ++i)
        if ((chain[i] - p).norm() < best) best = (chain[i] - p).norm(), at = s[i];
    return at / total;
}

}  // namespace

TEST(Association, PlaneAcrossACapsuleAxisGivesItsRatio) {
    const Mesh m = test::capsule(0.5, 2.0, 32);
    const Skeleton s = test::polyline_skeleton(m, {{Vec3(0, 0, -2.5), Vec3(0, 0, 2.5)}}, 0.1);
    Report report;
    const auto links = associate_boundaries({boundary_with_plane(Vec3(0.1, 0, 0.3), Vec3(0.2, 0, 1), 0.5)},
                                            s, {}, report);
    ASSERT_EQ(links.size(), 1u);
    EXPECT_TRUE(links[0].crossed);
    EXPECT_EQ(links[0].point.link, 0);
    // The plane through (0.1, 0, 0.3) with normal (0.2, 0, 1) meets the z axis at z = 0.32.
    EXPECT_NEAR(links[0].point.ratio, (0.32 + 2.5) / 5.0, 1e-9);
    EXPECT_NEAR(link_point_at(s, 0, links[0].point.ratio).z(), 0.32, 1e-9);
    EXPECT_FALSE(report.has("association_fallback"));
}

TEST(Association, TheCrossingNearestToTheCentroidWins) {
    const Mesh m = test::sphere(1.0, 16);
    const Skeleton s = test::polyline_skeleton(
        m, {{Vec3(0, 0, -1), Vec3(0, 0, 1)}, {Vec3(1, 0, -1), Vec3(1, 0, 1)}}, 0.1);
    Report report;
    const auto links = associate_boundaries({boundary_with_plane(Vec3(0.8, 0, 0.2), Vec3(0, 0, 1), 1.0)},
                                            s, {}, report);
    EXPECT_EQ(links[0].point.link, 1);
    EXPECT_EQ(links[0].crossing_links, 2);
    EXPECT_NEAR(links[0].point.ratio, 0.6, 1e-9);
}

TEST(Association, NoCrossingWithinTheExtentFallsBackToTheNearestLinkPoint) {
    const Mesh m = test::sphere(1.0, 16);
    const Skeleton s = test::polyline_skeleton(m, {{Vec3(0, 0, -1), Vec3(0, 0, 1)}}, 0.1);
    Report report;
    // Parallel to the link: no crossing at all.
    const auto links = associate_boundaries({boundary_with_plane(Vec3(0.5, 0, 0.5), Vec3(1, 0, 0), 0.2),
                                             // Crossing, but 3 units away from a small boundary.
                                             boundary_with_plane(Vec3(3, 0, 0.0), Vec3(1, 0, 5), 0.2)},
                                            s, {}, report);
    EXPECT_FALSE(links[0].crossed);
    EXPECT_NEAR(links[0].point.ratio, 0.75, 1e-9);
    EXPECT_NEAR(links[0].point.distance, 0.5, 1e-9);
    EXPECT_FALSE(links[1].crossed);
    EXPECT_EQ(report.counter("association.fallbacks"), 2);
    EXPECT_TRUE(report.has("association_fallback"));
    AssociationOptions wide;
    wide.extent_factor = 100.0;
    Report report2;
    EXPECT_TRUE(associate_boundaries({boundary_with_plane(Vec3(3, 0, 0.0), Vec3(1, 0, 5), 0.2)}, s, wide,
                                     report2)[0].crossed);
}

TEST(Association, SkeletonWithoutLinksIsReported) {
    Skeleton s;
    Report report;
    const auto links = associate_boundaries({boundary_with_plane(Vec3::Zero(), Vec3::UnitZ(), 1.0)}, s, {}, report);
    EXPECT_EQ(links[0].point.link, -1);
    EXPECT_TRUE(report.has("association_no_links"));
}

TEST(Association, BipedArmAndLegBoundariesLandAtTheirJoints) {
    fixtures::ShapeParams p;
    p.fine_names = true;
    p.target_faces = 8000;
    p.pose = 0.5;
    const fixtures::Shape shape = fixtures::make_shape(p);
    const Mesh m = fixtures::to_mesh(shape);
    const MeshTopology topo = build_topology(m);
    Report report;
    const BoundarySet set = extract_boundaries(m, topo, triangle_labels_from_polygons(m, shape.labels.ids), {}, report);
    struct Limb {
        std::vector<std::string> parts;
    };
    const std::vector<Limb> limbs = {
        {{"arm_upper_left", "arm_lower_left", "hand_left"}},
        {{"arm_upper_right", "arm_lower_right", "hand_right"}},
        {{"leg_upper_left", "leg_lower_left", "foot_left"}},
        {{"leg_upper_right", "leg_lower_right", "foot_right"}},
    };
    std::vector<std::vector<Vec3>> chains;
    for (const Limb& l : limbs) chains.push_back(chain_of(shape, l.parts));
    const Skeleton s = test::polyline_skeleton(m, chains, 0.02);
    const auto links = associate_boundaries(set.boundaries, s, {}, report);
    int checked = 0;
    for (size_t li = 0; li < limbs.size(); ++li)
        for (int k = 0; k + 1 < 3; ++k) {
            const int la = shape.parts[shape.find_part(limbs[li].parts[k])].label;
            const int lb = shape.parts[shape.find_part(limbs[li].parts[k + 1])].label;
            for (size_t b = 0; b < set.boundaries.size(); ++b) {
                const Boundary& bd = set.boundaries[b];
                if (std::minmax(bd.label_a, bd.label_b) != std::minmax(la, lb)) continue;
                ++checked;
                EXPECT_TRUE(links[b].crossed);
                EXPECT_EQ(links[b].point.link, static_cast<int>(li)) << limbs[li].parts[k];
                // The elbow / knee / wrist / ankle is the (k+1)-th joint of the chain.
                const double want = ratio_of_point(chains[li], chains[li][k + 1]);
                EXPECT_NEAR(links[b].point.ratio, want, 0.06) << limbs[li].parts[k];
            }
        }
    EXPECT_EQ(checked, 8);
}
