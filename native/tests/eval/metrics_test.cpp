// Chen 2009 metrics on meshes small enough to compute every number by hand.

#include "segtransfer/core/errors.h"
#include "segtransfer/eval/metrics.h"

#include <gtest/gtest.h>

#include <cmath>

namespace segtransfer {
namespace {

Mesh make_mesh(std::vector<Vec3> positions, std::vector<std::array<int, 3>> triangles) {
    Mesh mesh;
    mesh.positions = std::move(positions);
    mesh.triangles = std::move(triangles);
    mesh.polygon_count = mesh.triangle_count();
    for (int t = 0; t < mesh.triangle_count(); ++t) mesh.triangle_polygon.push_back(t);
    return mesh;
}

// Unit square in z = 0 split along the diagonal 0-2: two triangles of area 1/2.
Mesh two_triangles() {
    return make_mesh({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}}, {{0, 1, 2}, {0, 2, 3}});
}

// Unit cube, vertex index x + 2y + 4z, two triangles per side. Triangles 0-1 bottom (z=0),
// 2-3 top (z=1), 4-5 y=0, 6-7 y=1, 8-9 x=0, 10-11 x=1.
Mesh unit_cube() {
    std::vector<Vec3> p;
    for (int i = 0; i < 8; ++i) p.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
    return make_mesh(p, {{0, 2, 3}, {0, 3, 1}, {4, 5, 7}, {4, 7, 6}, {0, 1, 5}, {0, 5, 4},
                         {2, 6, 7}, {2, 7, 3}, {0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}});
}

const std::vector<int> kCubeBottomRest = {0, 0, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1};
const std::vector<int> kCubeX0X1Ring = {2, 2, 2, 2, 2, 2, 2, 2, 0, 0, 1, 1};

TEST(Metrics, IdenticalPartitionsScoreZero) {
    const Mesh mesh = unit_cube();
    // Same partition under other label values: every error is 0.
    const std::vector<int> relabelled = {7, 7, 7, 7, 7, 7, 7, 7, 3, 3, 5, 5};
    const PartitionMetrics m = evaluate_partition(mesh, kCubeX0X1Ring, relabelled);
    EXPECT_DOUBLE_EQ(m.cd, 0);
    EXPECT_DOUBLE_EQ(m.hd, 0);
    EXPECT_DOUBLE_EQ(m.rm, 0);
    EXPECT_DOUBLE_EQ(m.rf, 0);
    EXPECT_DOUBLE_EQ(m.ri, 0);
    EXPECT_DOUBLE_EQ(m.gce, 0);
    EXPECT_DOUBLE_EQ(m.lce, 0);
}

TEST(Metrics, TwoTrianglesOneSegmentAgainstTwo) {
    // Candidate {0,0}: one segment of area 1. Truth {0,1}: two segments of area 1/2.
    // Rm: each truth segment lies inside the candidate segment -> 0.
    // Rf: the candidate segment's best truth overlap is 1/2 -> (1 - 1/2) / 1 = 1/2; HD = 1/4.
    // 1 - RI: the one pair is together in the candidate, apart in the truth -> 1 / C(2,2) = 1.
    // GCE, LCE: 0, one side has one segment. CD: the candidate has no cut -> undefined.
    const Mesh mesh = two_triangles();
    const PartitionMetrics m = evaluate_partition(mesh, {0, 0}, {0, 1});
    EXPECT_DOUBLE_EQ(m.rm, 0);
    EXPECT_DOUBLE_EQ(m.rf, 0.5);
    EXPECT_DOUBLE_EQ(m.hd, 0.25);
    EXPECT_DOUBLE_EQ(m.ri, 1);
    EXPECT_DOUBLE_EQ(m.gce, 0);
    EXPECT_DOUBLE_EQ(m.lce, 0);
    EXPECT_TRUE(std::isnan(m.cd));
    // Neither side has a cut: nothing to disagree about, CD = 0.
    EXPECT_DOUBLE_EQ(evaluate_partition(mesh, {0, 0}, {4, 4}).cd, 0);
}

TEST(Metrics, CubeTwoSegmentsAgainstThree) {
    // Candidate A: A0 = bottom (2 triangles, area 1), A1 = the rest (10, area 5).
    // Truth B: B0 = side x=0 (2, area 1), B1 = side x=1 (2, area 1), B2 = the ring of the
    // other four sides (8, area 4). Cells: A0&B2 = bottom (n 2, area 1), A1&B0 (2, 1),
    // A1&B1 (2, 1), A1&B2 = y0 + y1 + top (6, 3). Total area 6, N = 12 triangles.
    //
    // Rm = (6 - (1 + 1 + 3)) / 6 = 1/6 (best overlap of each truth segment).
    // Rf = (6 - (1 + 3)) / 6 = 1/3 (best overlap of each candidate segment). HD = 1/4.
    // 1 - RI = (C(2,2)+C(10,2) + C(2,2)+C(2,2)+C(8,2) - 2(1+1+1+C(6,2))) / C(12,2)
    //        = (46 + 30 - 36) / 66 = 20/33.
    // Refinement errors per cell (e_AB = 1 - a_ij/area(A_i), e_BA = 1 - a_ij/area(B_j)):
    //   A0&B2: 0, 3/4;  A1&B0: 4/5, 0;  A1&B1: 4/5, 0;  A1&B2: 2/5, 1/4.
    // sum_AB = 2*0 + 2*4/5 + 2*4/5 + 6*2/5 = 5.6; sum_BA = 2*3/4 + 6*1/4 = 3.
    // GCE = min(5.6, 3) / 12 = 1/4; LCE = (6 * 1/4) / 12 = 1/8.
    // CD: A's cut vertices are the 4 with z = 0, B's are all 8 (the rims of x=0 and x=1).
    // B's cut vertices at z=1 are 1 from A's cut (a vertical cube edge), those at z=0 are 0;
    // A's cut vertices are all on B's cut. Pooled mean = (4*1 + 0) / (8 + 4) = 1/3.
    // Radius: every triangle centroid is at (1/6, 1/6) from its square's centre, 1/2 from the
    // cube centre: sqrt(1/4 + 2/36) = sqrt(11)/6. CD = (1/3) / (sqrt(11)/6) = 2/sqrt(11).
    const Mesh mesh = unit_cube();
    const PartitionMetrics m = evaluate_partition(mesh, kCubeBottomRest, kCubeX0X1Ring);
    EXPECT_NEAR(m.rm, 1.0 / 6, 1e-12);
    EXPECT_NEAR(m.rf, 1.0 / 3, 1e-12);
    EXPECT_NEAR(m.hd, 0.25, 1e-12);
    EXPECT_NEAR(m.ri, 20.0 / 33, 1e-12);
    EXPECT_NEAR(m.gce, 0.25, 1e-12);
    EXPECT_NEAR(m.lce, 0.125, 1e-12);
    EXPECT_NEAR(m.cd, 2 / std::sqrt(11.0), 1e-12);
    EXPECT_NEAR(mean_centroid_radius(mesh), std::sqrt(11.0) / 6, 1e-12);

    // Swapping the roles swaps Rm and Rf; CD, RI, GCE and LCE are symmetric.
    const PartitionMetrics s = evaluate_partition(mesh, kCubeX0X1Ring, kCubeBottomRest);
    EXPECT_NEAR(s.rm, 1.0 / 3, 1e-12);
    EXPECT_NEAR(s.rf, 1.0 / 6, 1e-12);
    EXPECT_NEAR(s.ri, m.ri, 1e-12);
    EXPECT_NEAR(s.gce, m.gce, 1e-12);
    EXPECT_NEAR(s.lce, m.lce, 1e-12);
    EXPECT_NEAR(s.cd, m.cd, 1e-12);
}

TEST(Metrics, OneLabelOnTwoRegionsIsTwoSegments) {
    // Label 0 on both x sides, which share no edge: two segments, so the partition equals
    // kCubeX0X1Ring and every error is 0. Treated as raw labels it would not be.
    const Mesh mesh = unit_cube();
    const std::vector<int> both_x_sides = {1, 1, 1, 1, 1, 1, 1, 1, 0, 0, 0, 0};
    const PartitionMetrics m = evaluate_partition(mesh, both_x_sides, kCubeX0X1Ring);
    EXPECT_DOUBLE_EQ(m.hd, 0);
    EXPECT_DOUBLE_EQ(m.ri, 0);
    EXPECT_DOUBLE_EQ(m.gce, 0);
    EXPECT_DOUBLE_EQ(m.cd, 0);
}

TEST(Metrics, MeanOverTruthsSkipsUndefinedCutDiscrepancy) {
    const Mesh mesh = unit_cube();
    const std::vector<int> one_segment(12, 0);
    const PartitionMetrics a = evaluate_partition(mesh, kCubeBottomRest, kCubeX0X1Ring);
    const PartitionMetrics b = evaluate_partition(mesh, kCubeBottomRest, one_segment);
    EXPECT_TRUE(std::isnan(b.cd));
    const PartitionMetrics m =
        evaluate_partition_mean(mesh, kCubeBottomRest, {kCubeX0X1Ring, one_segment});
    EXPECT_NEAR(m.cd, a.cd, 1e-12);  // only the truth where CD is defined
    EXPECT_NEAR(m.hd, (a.hd + b.hd) / 2, 1e-12);
    EXPECT_NEAR(m.rm, (a.rm + b.rm) / 2, 1e-12);
    EXPECT_NEAR(m.rf, (a.rf + b.rf) / 2, 1e-12);
    EXPECT_NEAR(m.ri, (a.ri + b.ri) / 2, 1e-12);
    EXPECT_NEAR(m.gce, (a.gce + b.gce) / 2, 1e-12);
    EXPECT_NEAR(m.lce, (a.lce + b.lce) / 2, 1e-12);
    EXPECT_TRUE(std::isnan(evaluate_partition_mean(mesh, one_segment, {kCubeX0X1Ring}).cd));
}

TEST(Metrics, BadInputIsAnInputError) {
    const Mesh mesh = unit_cube();
    EXPECT_THROW(evaluate_partition(mesh, {0, 1}, kCubeX0X1Ring), InputError);
    EXPECT_THROW(evaluate_partition(mesh, kCubeX0X1Ring, {0}), InputError);
    EXPECT_THROW(evaluate_partition_mean(mesh, kCubeX0X1Ring, {}), InputError);
}

// Square of two triangles plus a triangle of area 1 beside it: polygon areas 1/2, 1/2, 1.
Mesh three_polygons() {
    return make_mesh({{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {3, 0, 0}},
                     {{0, 1, 2}, {0, 2, 3}, {1, 4, 2}});
}

TEST(LabelAccuracy, AreaWeightedByNameOverLabelledTruthFaces) {
    const Mesh mesh = three_polygons();
    Labels truth;
    truth.names = {"head", "leg"};
    truth.ids = {0, 1, -1};  // the big triangle is unlabelled: it does not count
    Labels candidate;
    candidate.names = {"leg", "arm", "head"};  // other order: names are compared, not ids
    candidate.ids = {2, 1, 0};
    // head == head on area 1/2; arm != leg on 1/2 -> 0.5.
    EXPECT_DOUBLE_EQ(label_accuracy(mesh, candidate, truth), 0.5);
    candidate.ids = {2, 0, 1};
    EXPECT_DOUBLE_EQ(label_accuracy(mesh, candidate, truth), 1.0);
    candidate.ids = {-1, 0, 1};  // an unassigned candidate face is wrong
    EXPECT_DOUBLE_EQ(label_accuracy(mesh, candidate, truth), 0.5);
}

TEST(LabelAccuracy, BadInputIsAnInputError) {
    const Mesh mesh = three_polygons();
    Labels truth;
    truth.names = {"head"};
    truth.ids = {0, 0, 0};
    Labels unnamed;
    unnamed.ids = {0, 0, 0};
    EXPECT_THROW(label_accuracy(mesh, unnamed, truth), InputError);
    EXPECT_THROW(label_accuracy(mesh, truth, unnamed), InputError);
    Labels short_labels = truth;
    short_labels.ids = {0};
    EXPECT_THROW(label_accuracy(mesh, short_labels, truth), InputError);
    Labels none = truth;
    none.ids = {-1, -1, -1};
    EXPECT_THROW(label_accuracy(mesh, truth, none), InputError);
}

}  // namespace
}  // namespace segtransfer
