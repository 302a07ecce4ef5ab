#include "analysis/test_shapes.h"
#include "transfer/transfer_checks.h"

#include "fixtures/shapes.h"
#include "segtransfer/core/errors.h"
#include "segtransfer/mesh/intake.h"
#include "segtransfer/transfer/boundaries.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <set>

using namespace segtransfer;

namespace {

std::vector<int> labels_by(const Mesh& m, const std::function<int(const Vec3&)>& f) {
    std::vector<int> labels(m.triangle_count());
    for (int t = 0; t < m.triangle_count(); ++t) labels[t] = f(triangle_centroid(m, t));
    return labels;
}

}  // namespace

TEST(Boundaries, CapsuleCutInTwoGivesOneFlatRing) {
    const Mesh m = test::capsule(0.5, 2.0, 48);
    const MeshTopology topo = build_topology(m);
    Report report;
    const BoundarySet set = extract_boundaries(
        m, topo, labels_by(m, [](const Vec3& p) { return p.z() < 0.3 ? 0 : 1; }), {}, report);
    ASSERT_EQ(set.region_count(), 2);
    ASSERT_EQ(set.boundaries.size(), 1u);
    const Boundary& b = set.boundaries[0];
    EXPECT_EQ(b.label_a, 0);
    EXPECT_EQ(b.label_b, 1);
    EXPECT_EQ(b.closed_by, -1);
    EXPECT_TRUE(b.junctions.empty());
    EXPECT_TRUE(test::is_edge_loop(topo, b.loop));
    EXPECT_EQ(b.loop.size(), 48u);
    // Normal along +z (from label 0 below to label 1 above), centroid on the axis.
    EXPECT_GT(b.plane.normal.z(), 0.999);
    EXPECT_LT(std::hypot(b.plane.centroid.x(), b.plane.centroid.y()), 1e-6);
    EXPECT_NEAR(b.plane.radius, 0.5, 1e-3);
    EXPECT_LT(b.plane.extent, 0.1);
    EXPECT_NEAR(b.length, 2.0 * M_PI * 0.5, 0.02);
    EXPECT_DOUBLE_EQ(b.own_length, b.length);
}

TEST(Boundaries, OneLabelOnTwoPiecesGivesTwoRegionsAndTwoBoundaries) {
    const Mesh m = test::capsule(0.5, 2.0, 32);
    const MeshTopology topo = build_topology(m);
    Report report;
    const BoundarySet set = extract_boundaries(
        m, topo, labels_by(m, [](const Vec3& p) { return std::abs(p.z()) < 1.0 ? 1 : 0; }), {},
        report);
    ASSERT_EQ(set.region_count(), 3);
    ASSERT_EQ(set.boundaries.size(), 2u);
    std::set<int> regions;
    for (const Boundary& b : set.boundaries) {
        EXPECT_EQ(b.closed_by, -1);
        EXPECT_NE(b.region_a, b.region_b);
        regions.insert(b.region_a);
        regions.insert(b.region_b);
        EXPECT_NEAR(std::abs(b.plane.centroid.z()), 1.0, 0.1);
        EXPECT_GT(std::abs(b.plane.normal.z()), 0.999);
    }
    EXPECT_EQ(regions.size(), 3u);
    EXPECT_EQ(report.counter("boundaries.regions"), 3);
}

TEST(Boundaries, ThreeWedgesOfASphereSplitAtTheTripleJunctions) {
    const Mesh m = test::sphere(1.0, 48);
    const MeshTopology topo = build_topology(m);
    Report report;
    const BoundarySet set = extract_boundaries(m, topo, labels_by(m, [](const Vec3& p) {
        const double a = std::atan2(p.y(), p.x()) + M_PI;  // [0, 2 pi]
        return std::min(2, static_cast<int>(a / (2.0 * M_PI / 3.0)));
    }), {}, report);
    ASSERT_EQ(set.region_count(), 3);
    ASSERT_EQ(set.boundaries.size(), 3u);
    std::set<std::pair<int, int>> pairs;
    for (const Boundary& b : set.boundaries) {
        pairs.insert({b.label_a, b.label_b});
        EXPECT_TRUE(test::is_edge_loop(topo, b.loop));
        EXPECT_GE(b.closed_by, 0);
        // The junctions are the two poles, and the pair's own edges are one meridian.
        ASSERT_EQ(b.junctions.size(), 2u);
        for (int v : b.junctions) EXPECT_NEAR(std::abs(m.positions[v].z()), 1.0, 1e-9);
        EXPECT_NEAR(b.own_length, M_PI, 0.02);  // one meridian
        EXPECT_NEAR(b.length, 2.0 * M_PI, 0.04);  // two meridians
        // The loop is two meridians: its plane contains the z axis.
        EXPECT_LT(std::abs(b.plane.normal.z()), 1e-6);
    }
    EXPECT_EQ(pairs.size(), 3u);
    EXPECT_EQ(report.counter("boundaries.junction_closed"), 3);
}

TEST(Boundaries, ThreeRegionsOfACubeMeetAtTwoCorners) {
    const Mesh m = test::box(1.0, 1.0, 1.0, 8);
    const MeshTopology topo = build_topology(m);
    Report report;
    const BoundarySet set = extract_boundaries(m, topo, labels_by(m, [](const Vec3& p) {
        if (p.x() < 0) return 0;
        return p.y() < 0 ? 1 : 2;
    }), {}, report);
    ASSERT_EQ(set.boundaries.size(), 3u);
    for (const Boundary& b : set.boundaries) {
        EXPECT_TRUE(test::is_edge_loop(topo, b.loop));
        ASSERT_EQ(b.junctions.size(), 2u);
        for (int v : b.junctions) {
            EXPECT_NEAR(m.positions[v].x(), 0.0, 1e-12);
            EXPECT_NEAR(m.positions[v].y(), 0.0, 1e-12);
        }
        // Each loop goes once around the cube: 8 units of edges, 4 of them the pair's own.
        EXPECT_NEAR(b.length, 8.0, 1e-9);
        EXPECT_NEAR(b.own_length, 4.0, 1e-9);
    }
}

TEST(Boundaries, EveryPartOfTheBipedMeetsItsParentAtTheJoint) {
    fixtures::ShapeParams p;
    p.fine_names = true;
    p.target_faces = 8000;
    const fixtures::Shape shape = fixtures::make_shape(p);
    const Mesh m = fixtures::to_mesh(shape);
    const MeshTopology topo = build_topology(m);
    Report report;
    const BoundarySet set = extract_boundaries(
        m, topo, triangle_labels_from_polygons(m, shape.labels.ids), {}, report);
    EXPECT_EQ(set.region_count(), static_cast<int>(shape.parts.size()));
    for (const Boundary& b : set.boundaries) EXPECT_TRUE(test::is_edge_loop(topo, b.loop));
    for (const fixtures::Junction& j : shape.junctions) {
        const int la = shape.parts[j.part].label, lb = shape.parts[j.parent].label;
        int found = 0;
        for (const Boundary& b : set.boundaries) {
            if (!((b.label_a == la && b.label_b == lb) || (b.label_a == lb && b.label_b == la)))
                continue;
            ++found;
            const double r = shape.parts[j.part].radius;
            EXPECT_LT((b.plane.centroid - j.position).norm(), 2.5 * r + 0.1)
                << shape.parts[j.part].name << " / " << shape.parts[j.parent].name;
        }
        EXPECT_EQ(found, 1) << shape.parts[j.part].name << " / " << shape.parts[j.parent].name;
    }
}

TEST(Boundaries, TooShortLoopIsSkippedWithAWarning) {
    const Mesh m = test::capsule(0.5, 2.0, 32);
    const MeshTopology topo = build_topology(m);
    std::vector<int> labels(m.triangle_count(), 0);
    labels[m.triangle_count() / 2] = 1;  // one triangle: a 3-edge loop
    BoundaryOptions o;
    o.min_loop_edges = 4;
    Report report;
    const BoundarySet set = extract_boundaries(m, topo, labels, o, report);
    EXPECT_TRUE(set.boundaries.empty());
    EXPECT_TRUE(report.has("boundary_short_loop"));
}

TEST(Boundaries, UnlabelledRegionsHaveNoBoundaryUnlessAsked) {
    const Mesh m = test::capsule(0.5, 2.0, 32);
    const MeshTopology topo = build_topology(m);
    const auto labels = labels_by(m, [](const Vec3& p) { return p.z() < 0 ? -1 : 0; });
    Report report;
    EXPECT_TRUE(extract_boundaries(m, topo, labels, {}, report).boundaries.empty());
    BoundaryOptions o;
    o.include_unlabelled = true;
    EXPECT_EQ(extract_boundaries(m, topo, labels, o, report).boundaries.size(), 1u);
}

TEST(Boundaries, WrongLabelCountIsAnInputError) {
    const Mesh m = test::capsule(0.5, 2.0, 16);
    const MeshTopology topo = build_topology(m);
    Report report;
    EXPECT_THROW(extract_boundaries(m, topo, std::vector<int>(3, 0), {}, report), InputError);
}

TEST(Boundaries, OptionsRoundTripThroughJson) {
    BoundaryOptions o;
    o.min_loop_edges = 7;
    const BoundaryOptions back = nlohmann::json(o).get<BoundaryOptions>();
    EXPECT_EQ(back.min_loop_edges, 7);
    EXPECT_EQ(nlohmann::json::object().get<BoundaryOptions>().min_loop_edges, 3);
}

TEST(Boundaries, InconsistentOrientationAtABorderIsReported) {
    Mesh m = test::capsule(0.5, 2.0, 32);
    const auto labels = labels_by(m, [](const Vec3& p) { return p.z() < 0.3 ? 0 : 1; });
    // Flip one triangle of label 0 that touches the border.
    for (int t = 0; t < m.triangle_count(); ++t) {
        const double z = triangle_centroid(m, t).z();
        if (labels[t] == 0 && z > 0.2) {
            std::swap(m.triangles[t][1], m.triangles[t][2]);
            break;
        }
    }
    const MeshTopology topo = build_topology(m);
    Report report;
    extract_boundaries(m, topo, labels, {}, report);
    EXPECT_TRUE(report.has("boundary_unoriented"));
}
