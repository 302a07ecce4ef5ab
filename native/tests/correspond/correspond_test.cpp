// The correspondence stage on hand-built figures (fast) and on generated shapes.

#include "analysis/renumbered.h"
#include "correspond/correspond_checks.h"
#include "correspond/synthetic.h"

#include "segtransfer/core/errors.h"
#include "segtransfer/correspond/correspond.h"
#include "segtransfer/correspond/internal.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <cstdio>

using namespace segtransfer;
using namespace segtransfer::correspond_detail;

namespace {

Correspondence match(const test::Figure& a, const test::Figure& b, Report& report,
                     const CorrespondOptions& o = {}) {
    return match_skeletons(a.skeleton, a.functions, b.skeleton, b.functions, o, Progress(), report);
}

// Each limb of creature() is one link, in the order it was built; a correspondence of two
// creatures should pair link i with link i.
int links_on_themselves(const Correspondence& c) {
    int ok = 0;
    for (size_t l = 0; l < c.source_link_match.size(); ++l)
        ok += c.source_link_match[l].size() == 1 && c.source_link_match[l][0] == static_cast<int>(l);
    return ok;
}

}  // namespace

TEST(NodeCost, TwoTerminalsCostEpsilonTimesTheirAgdDifference) {
    const test::Figure f = test::creature();
    const SkeletonGraph g = build_graph(f.skeleton, f.functions);
    const int head = f.skeleton.links[1].nodes.back(), tail = f.skeleton.links[6].nodes.back();
    const double c = node_cost(g, {head}, g, {tail}, 0.01);
    EXPECT_NEAR(c, 0.01 * std::abs(g.node_agd[head] - g.node_agd[tail]), 1e-12);  // eqs. 4.1-4.3
    EXPECT_DOUBLE_EQ(node_cost(g, {0}, g, {0}, 0.01), 0.0);
}

TEST(NodeCost, SubSkeletonSizesAddUpAndLoopsShare) {
    const test::Figure f = test::creature();
    const SkeletonGraph g = build_graph(f.skeleton, f.functions);
    const std::vector<double> sizes = subskeleton_sizes(g, {0}, external_links(g, {0}));
    ASSERT_EQ(sizes.size(), 4u);  // torso, neck, two arms
    double sum = 0;
    for (double s : sizes) sum += s;
    EXPECT_NEAR(sum, 1.0, 1e-9);
    EXPECT_GT(sizes[0], sizes[1]);  // the torso side holds legs and tail
    EXPECT_NEAR(struct_cost({0.5, 0.3}, {0.5}, 0.01), 0.01 + 0.09, 1e-12);
}

TEST(LinkMatching, ReflectionsOfASpreadConfigurationAreRejected) {
    const std::vector<Vec3> p = {Vec3::UnitX(), Vec3::UnitY(), Vec3::UnitZ()};
    const Eigen::Matrix3d rot = Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
    std::vector<Vec3> q, mirrored;
    for (const Vec3& v : p) q.push_back(rot.transpose() * v), mirrored.push_back(rot.transpose() * Vec3(v.x(), -v.y(), v.z()));
    Eigen::Matrix3d r;
    ASSERT_TRUE(fit_rotation(p, q, Eigen::Matrix3d::Zero(), 0.1, r));
    EXPECT_LT((r - rot).norm(), 1e-9);
    EXPECT_FALSE(fit_rotation(p, mirrored, Eigen::Matrix3d::Zero(), 0.1, r));
    // Coplanar vectors cannot tell a reflection from a rotation: the nearest rotation is used.
    const std::vector<Vec3> flat = {Vec3::UnitX(), Vec3::UnitY()};
    const std::vector<Vec3> flat_mirror = {Vec3::UnitX(), -Vec3::UnitY()};
    ASSERT_TRUE(fit_rotation(flat, flat_mirror, Eigen::Matrix3d::Zero(), 0.1, r));
    EXPECT_NEAR(r.determinant(), 1.0, 1e-9);
}

TEST(LinkClustering, AlikeVolumeDescriptorsGroup) {
    Eigen::VectorXd arm(4), arm2(4), neck(4);
    arm << 1, 0.9, 0.8, 0.7;
    arm2 << 1.02, 0.88, 0.8, 0.72;
    neck << 2, 2.2, 3, 3;
    const std::vector<int> id = cluster_links({arm, neck, arm2}, 0.25);
    EXPECT_EQ(id[0], id[2]);
    EXPECT_NE(id[0], id[1]);
}

TEST(Correspond, RotatedCopyMatchesEveryLinkToItself) {
    const test::Figure a = test::creature(1.3, 0.8);
    const Eigen::Matrix3d rot = Eigen::AngleAxisd(2.0, Vec3(0.3, -0.5, 1).normalized()).toRotationMatrix();
    const test::Figure b = test::creature(1.3, 0.8, true, rot);
    Report report;
    const Correspondence c = match(a, b, report);
    EXPECT_EQ(links_on_themselves(c), 7) << correspondence_to_json(a.skeleton, b.skeleton, c).dump();
    EXPECT_TRUE(c.unmatched_source_links.empty());
    EXPECT_GE(c.tree_nodes_explored, 1);
    EXPECT_FALSE(c.stopped_early);
}

TEST(Correspond, LeftAndRightDoNotSwapOnAMirroredLookingTarget) {
    // The target's left arm is as long as the source's left arm; the tail turns left on both.
    const test::Figure a = test::creature(1.35, 0.9);
    const test::Figure b = test::creature(1.35, 0.9, true, Eigen::AngleAxisd(M_PI, Vec3::UnitZ()).toRotationMatrix());
    Report report;
    const Correspondence c = match(a, b, report);
    ASSERT_EQ(c.source_link_match[2].size(), 1u);
    EXPECT_EQ(c.source_link_match[2][0], 2);  // left arm -> left arm
    EXPECT_EQ(c.source_link_match[4][0], 4);  // left leg -> left leg
}

TEST(Correspond, APartMissingOnTheTargetStaysUnmatched) {
    const test::Figure a = test::creature(1.0, 0.5, true);
    const test::Figure b = test::creature(1.0, 0.5, false);
    Report report;
    const Correspondence c = match(a, b, report);
    EXPECT_TRUE(c.source_link_match[6].empty());  // the tail
    EXPECT_NE(std::find(c.unmatched_source_links.begin(), c.unmatched_source_links.end(), 6),
              c.unmatched_source_links.end());
    EXPECT_TRUE(c.unmatched_target_links.empty());
    for (int l = 0; l < 6; ++l) EXPECT_EQ(c.source_link_match[l], std::vector<int>{l}) << l;
}

TEST(Correspond, ASkeletonWithALoopIsMatched) {
    // A chair-like frame: a square loop with four legs, on both sides (one slightly bent).
    auto chair = [](double bend) {
        std::vector<test::Limb> limbs = {
            {0, Vec3(1, 0, 0), 0.05}, {1, Vec3(1, 1, 0), 0.05}, {2, Vec3(0, 1, 0), 0.05},
            {0, Vec3(0, 1, 0), 0.05},  // closes the loop at node 3's end? (a second link to (0,1,0))
            {0, Vec3(0, 0, -1), 0.04}, {1, Vec3(1 + bend, 0, -1), 0.04},
            {2, Vec3(1, 1, -1), 0.04}, {3, Vec3(0, 1, -1), 0.04}};
        return test::make_figure(Vec3::Zero(), 0.08, limbs);
    };
    const test::Figure a = chair(0.0), b = chair(0.2);
    Report report;
    const Correspondence c = match(a, b, report);
    EXPECT_FALSE(c.link_pairs.empty());
    EXPECT_EQ(c.source_node_match.size(), static_cast<size_t>(a.skeleton.node_count()));
}

TEST(Correspond, EmptySkeletonIsReportedNotFatal) {
    const test::Figure a = test::creature();
    test::Figure empty;
    Report report;
    const Correspondence c = match(a, empty, report);
    EXPECT_TRUE(report.has("correspond_empty_skeleton"));
    EXPECT_EQ(c.unmatched_source_links.size(), a.skeleton.links.size());
}

TEST(Correspond, BoundsStopTheSearchAndSaySo) {
    const test::Figure a = test::creature(1.2, 0.3), b = test::creature(1.0, 0.6);
    CorrespondOptions o;
    o.max_tree_nodes = 1;
    Report report;
    const Correspondence c = match(a, b, report, o);
    EXPECT_TRUE(c.stopped_early);
    EXPECT_TRUE(report.has("correspond_stopped_early"));
    EXPECT_FALSE(c.link_pairs.empty());  // still a complete candidate
}

TEST(Correspond, NoStartPairBelowTinStillMatches) {
    const test::Figure a = test::creature(), b = test::creature(1.1);
    CorrespondOptions o;
    o.t_in = 0.0;
    Report report;
    const Correspondence c = match(a, b, report, o);
    EXPECT_TRUE(report.has("correspond_no_start_below_t_in"));
    EXPECT_EQ(links_on_themselves(c), 7);
}

TEST(Correspond, ClusterMismatchFallsBackToAllCorrespondences) {
    // Source arms alike (one cluster); target arms of very different thickness (two clusters).
    const test::Figure a = test::creature();
    std::vector<test::Limb> limbs = {{0, Vec3(-1.0, 0, 0), 0.3},          {0, Vec3(0.5, 0, 0.4), 0.2},
                                     {0, Vec3(0.2, 0.9, -0.5), 0.6, 8}, {0, Vec3(0.2, -0.9, -0.5), 0.05},
                                     {1, Vec3(-1.1, 0.4, -1.0), 0.12},   {1, Vec3(-1.1, -0.4, -1.0), 0.12},
                                     {1, Vec3(-1.8, 0, 0.3), 0.05}};
    const test::Figure b = test::make_figure(Vec3::Zero(), 0.3, limbs);
    Report report;
    const Correspondence c = match(a, b, report);
    EXPECT_TRUE(report.has("correspond_cluster_fallback"));
    EXPECT_FALSE(c.link_pairs.empty());
}

// The source's left leg forks at the knee into the lower leg and a short spur (a bent knee's
// contraction fork); the target's leg is one link. Matched link for link, the source's thigh
// (hip to knee) would stand for the target's whole leg and every label along it would slide
// towards the foot; with the lengths compared, the knee is passed and foot meets foot.
TEST(Correspond, ASpurAtOneKneeIsPassedWhenTheLegLengthsDisagree) {
    const Vec3 hip(-1.0, 0, 0), foot(-1.1, 0.4, -1.0), knee = 0.5 * (hip + foot);
    std::vector<test::Limb> limbs = {
        {0, Vec3(-1.0, 0, 0), 0.3},                      // 0 torso to the hip (node 1)
        {0, Vec3(0.5, 0, 0.4), 0.2},                     // 1 neck + head
        {0, Vec3(0.2, 0.9, -0.5), 0.1},                  // 2 left arm
        {0, Vec3(0.2, -0.9, -0.5), 0.1},                 // 3 right arm
        {1, knee, 0.12, 4},                              // 4 left thigh, ends at the knee (node 5)
        {1, Vec3(-1.1, -0.4, -1.0), 0.12},               // 5 right leg
        {1, Vec3(-1.8, 0, 0.3), 0.05},                   // 6 tail
        {5, foot, 0.12, 4},                              // 7 left lower leg
        {5, knee + Vec3(0.15, 0.0, 0.05), 0.08, 2}};     // 8 the spur
    const test::Figure a = test::make_figure(Vec3::Zero(), 0.3, limbs);
    const test::Figure b = test::creature();  // left leg = link 4, one link hip to foot
    ASSERT_EQ(a.skeleton.links.size(), 9u);
    auto foot_meets_foot = [&](const CorrespondOptions& o) {
        Report report;
        const Correspondence c = match(a, b, report, o);
        const int source_foot = a.skeleton.links[7].nodes.back();
        const int target_foot = b.skeleton.links[4].nodes.back();
        for (const KeyNodePair& p : c.key_pairs)
            if (std::find(p.source.begin(), p.source.end(), source_foot) != p.source.end())
                return std::find(p.target.begin(), p.target.end(), target_foot) != p.target.end() &&
                       c.source_link_match[4] == std::vector<int>{4} &&
                       c.source_link_match[7] == std::vector<int>{4} && c.source_link_match[8].empty();
        return false;
    };
    CorrespondOptions o;
    EXPECT_TRUE(foot_meets_foot(o));
    o.max_length_ratio = 0.0;  // link for link, as the thesis: the knee takes the foot's place
    EXPECT_FALSE(foot_meets_foot(o));
    o.max_length_ratio = 1.5;
    o.spur_length = 0.5;  // the spur is too long to be passed for the lengths' sake
    EXPECT_FALSE(foot_meets_foot(o));
    Report report;
    o.max_length_ratio = 0.5;  // below 1 every pair would disagree
    EXPECT_THROW(match(a, b, report, o), InputError);
    o.max_length_ratio = 1.5;
    o.spur_length = -1.0;
    EXPECT_THROW(match(a, b, report, o), InputError);
}

// A bird whose right wing was cut short and capped (a hole closed by the proxy): its MSP
// profile now groups it with the head and tail, while the target's four limbs (head and tail as
// thin as its wings) form one group and a short belly spur another. Only cluster-respecting correspondences leave the lone left
// wing one partner, the spur; with cluster_violation the others are compared too (the two
// sides' cluster sizes differ: 1 + 3 against 4 + 1), at (1 + cluster_violation) x their cost,
// and each wing meets a wing.
TEST(Correspond, AWingThatLeftItsGroupStillMeetsAWingWithClusterViolation) {
    // Target: four alike limbs (one group; the wings raised, so that no rotation swaps them) and
    // a belly spur (another).
    const std::vector<test::Limb> target = {{0, Vec3(0, 1.0, 0.3), 0.1, 10},   // 1 left wing
                                            {0, Vec3(0, -1.0, 0.3), 0.1, 10},  // 2 right wing
                                            {0, Vec3(0.9, 0, 0.05), 0.1, 9},   // 3 head
                                            {0, Vec3(-0.9, 0, 0), 0.1, 9},     // 4 tail
                                            {0, Vec3(0.05, 0, -0.3), 0.03, 2}};  // 5 belly spur
    // Source: the right wing cut short and thick like the short head and tail.
    const std::vector<test::Limb> source = {{0, Vec3(0, 1.0, 0.3), 0.1, 10},
                                            {0, Vec3(0, -0.6, 0.18), 0.15, 6},
                                            {0, Vec3(0.6, 0, 0.05), 0.16, 6},
                                            {0, Vec3(-0.6, 0, 0), 0.15, 6}};
    const test::Figure a = test::make_figure(Vec3::Zero(), 0.3, source), b = test::make_figure(Vec3::Zero(), 0.3, target);
    auto wings_meet_wings = [&](const CorrespondOptions& o) {
        Report report;
        const Correspondence c = match(a, b, report, o);
        return c.source_link_match[0] == std::vector<int>{0} && c.source_link_match[1] == std::vector<int>{1};
    };
    CorrespondOptions o;
    o.cluster_violation = 0.0;
    EXPECT_FALSE(wings_meet_wings(o));
    o.cluster_violation = 1.0;
    EXPECT_TRUE(wings_meet_wings(o));
    EXPECT_TRUE(wings_meet_wings(CorrespondOptions{}));  // the default, 3
    Report report;
    o.cluster_violation = -1.0;
    EXPECT_THROW(match(a, b, report, o), InputError);
}

// The legs fork low in the source's body and high in the target's: the link from the body's
// centre to the foot runs 0.2 at body thickness on the source, 0.5 on the target, then 1.0 of
// leg on both. By length fraction the target's crotch meets a source node well down the thigh;
// with radius_along_links the drop from body to leg meets the drop.
TEST(Correspond, TheDropFromBodyToLegMeetsTheDropWithRadiusAlongLinks) {
    auto figure = [](double stub) {
        return test::make_figure(Vec3::Zero(), 0.3,
                                 {{0, Vec3(0, 0, -stub), 0.3, static_cast<int>(std::lround(stub / 0.1))},  // 1 body
                                  {1, Vec3(0, 0, -stub - 1.0), 0.1, 10},                                   // 2 leg
                                  {0, Vec3(0.1, 0, 0.8), 0.2, 8},                                          // 3 head
                                  {0, Vec3(0, 0.8, 0.2), 0.1, 8},                                          // 4 left arm
                                  {0, Vec3(0, -0.7, 0.3), 0.1, 8}});                                       // 5 right arm
    };
    const test::Figure a = figure(0.2), b = figure(0.5);
    auto crotch = [](const test::Figure& f, double stub) {  // the node at the end of the body stub
        int best = -1;
        for (int n = 0; n < f.skeleton.node_count(); ++n)
            if (best < 0 || (f.skeleton.nodes[n].position - Vec3(0, 0, -stub)).norm() <
                                (f.skeleton.nodes[best].position - Vec3(0, 0, -stub)).norm())
                best = n;
        return best;
    };
    const int sa = crotch(a, 0.2), tb = crotch(b, 0.5);
    auto miss = [&](const CorrespondOptions& o) {  // how far from the source's crotch the target's lands
        Report report;
        const Correspondence c = match(a, b, report, o);
        EXPECT_GE(c.target_node_match[tb], 0);
        return (a.skeleton.nodes[c.target_node_match[tb]].position - a.skeleton.nodes[sa].position).norm();
    };
    CorrespondOptions o;
    EXPECT_GT(miss(o), 0.15);  // by length fraction: 0.5 / 1.5 of the source's 1.2, 0.2 down the thigh
    o.radius_along_links = 1.0;
    EXPECT_LE(miss(o), 0.1);
    Report report;
    o.radius_along_links = -1.0;
    EXPECT_THROW(match(a, b, report, o), InputError);
}

TEST(Correspond, JsonHasBothSkeletonsPairsAndCosts) {
    const test::Figure a = test::creature(), b = test::creature(1.1, 0.2);
    Report report;
    const Correspondence c = match(a, b, report);
    const nlohmann::json j = correspondence_to_json(a.skeleton, b.skeleton, c);
    for (const char* key : {"source", "target", "node_pairs", "key_node_pairs", "link_pairs",
                            "unmatched", "costs", "tree_nodes_explored", "stopped_early"})
        EXPECT_TRUE(j.contains(key)) << key;
    EXPECT_EQ(j["node_pairs"][0].size(), 2u);
    EXPECT_EQ(j["source"]["nodes"].size(), static_cast<size_t>(a.skeleton.node_count()));
    const nlohmann::json o = CorrespondOptions{};
    EXPECT_DOUBLE_EQ(o["t_n"].get<double>(), 0.02);
    EXPECT_DOUBLE_EQ(o["t_d"].get<double>(), 0.05);
}

// Generated shapes: pose, proportion and resolution changes against one source; the share of
// source links matched to the link of the same part, and left/right swaps on the asymmetric
// shape. Prints the figures (docs/benchmarks.md quotes them).
TEST(CorrespondShapes, LinksOverPoseProportionAndResolution) {
    int links = 0, right = 0, swaps = 0;
    for (int body = 0; body < 2; ++body) {
        const fixtures::ShapeParams base =
            test::shapes_source(body ? fixtures::Body::Quadruped : fixtures::Body::Biped);
        const test::Prepared src = test::prepare(base);
        for (int v = 0; v < 4; ++v) {
            const fixtures::ShapeParams p = test::shapes_variant(base, v);
            const test::Prepared tgt = test::prepare(p);
            Report report;
            const Correspondence c = match_skeletons(src.skeleton, src.functions, tgt.skeleton,
                                                     tgt.functions, CorrespondOptions{}, Progress(), report);
            const test::LinkScore s = test::score_links(src, tgt, c);
            links += s.links, right += s.right, swaps += s.swaps;
            std::printf("%s variant %d: %d/%d links right, %d swaps, %d tree nodes, %.1f ms |%s\n",
                        fixtures::body_name(base.body), v, s.right, s.links, s.swaps,
                        c.tree_nodes_explored, 1000 * c.seconds, s.text.c_str());
        }
    }
    std::printf("generated shapes: %d/%d links right (%.1f %%), %d swaps\n", right, links,
                100.0 * right / std::max(1, links), swaps);
    // The goal is 95 % (issue 11); measured today far below it (docs/benchmarks.md). This floor
    // only catches a collapse.
    EXPECT_GE(right, 0.5 * links);
}

TEST(CorrespondShapes, NoLeftRightSwapOnPosedAsymmetricBipeds) {
    fixtures::ShapeParams base;
    base.fine_names = true;
    base.target_faces = 4000;
    base.asymmetric = true;
    const test::Prepared src = test::prepare(base);
    int swaps = 0, links = 0, right = 0;
    for (int v = 0; v < 3; ++v) {
        fixtures::ShapeParams p = base;
        p.seed = 31 + v;
        p.pose = 0.4 + 0.3 * v;
        const test::Prepared tgt = test::prepare(p);
        Report report;
        const Correspondence c = match_skeletons(src.skeleton, src.functions, tgt.skeleton,
                                                 tgt.functions, CorrespondOptions{}, Progress(), report);
        const test::LinkScore s = test::score_links(src, tgt, c);
        swaps += s.swaps, links += s.links, right += s.right;
        std::printf("asymmetric biped pose %.1f: %d/%d right, %d swaps |%s\n", p.pose, s.right,
                    s.links, s.swaps, s.text.c_str());
    }
    EXPECT_EQ(swaps, 0);
}

TEST(CorrespondShapes, RenumberingTheTargetChangesNoPair) {
    // With analysis.canonical_order the analysis and the skeleton follow the geometry, and the
    // node means are summed in value order: a renumbered target gives the same correspondence,
    // pair for pair.
    fixtures::ShapeParams base;
    base.target_faces = 4000;
    const test::Prepared src = test::prepare(base);
    fixtures::ShapeParams p = base;
    p.seed = 22;
    p.pose = 0.5;
    const Mesh target = fixtures::to_mesh(fixtures::make_shape(p));
    const test::Renumbered r = test::renumbered(target, 1022);
    Report report;
    AnalysisOptions canonical;
    canonical.canonical_order = true;
    const SurfaceFunctions fa = analyse_surface(target, canonical, Progress(), report);
    const Skeleton sa = extract_skeleton(target, fa, SkeletonOptions{}, Progress(), report);
    const SurfaceFunctions fb = analyse_surface(r.mesh, canonical, Progress(), report);
    const Skeleton sb = extract_skeleton(r.mesh, fb, SkeletonOptions{}, Progress(), report);
    CorrespondOptions o;
    o.max_seconds = 1e9;  // only the deterministic bounds
    const Correspondence a = match_skeletons(src.skeleton, src.functions, sa, fa, o, Progress(), report);
    const Correspondence b = match_skeletons(src.skeleton, src.functions, sb, fb, o, Progress(), report);
    EXPECT_EQ(a.node_pairs, b.node_pairs);
    EXPECT_EQ(a.target_node_match, b.target_node_match);
    EXPECT_EQ(a.source_link_match, b.source_link_match);
    EXPECT_EQ(a.log10_leaf_cost, b.log10_leaf_cost);
}

// The quadruped's hip and shoulder junctions each form a cluster with the junction next to them
// on both sides (the torso contracts to a short stub between two junctions); with
// pair_cluster_links the stub is matched to the target's stub, in the direction the legs give
// (the source stub's end at the hind legs meets the target stub's end at the hind legs); without
// it the stub stays unmatched, as in the thesis. The stubs are shorter than a radius here, so
// the skeletons are made without junction merging (which would make each pair one junction);
// the PSB torso stubs are mostly longer than that (docs/stages/skeleton.md, step 5b).
TEST(CorrespondShapes, ATorsoStubInsideAClusterPairIsMatchedToTheTargetsStub) {
    fixtures::ShapeParams base;
    base.fine_names = true;
    base.target_faces = 8000;
    base.body = fixtures::Body::Quadruped;
    SkeletonOptions unmerged;
    unmerged.junction_merge = 0.0;
    const test::Prepared src = test::prepare(base, unmerged);
    fixtures::ShapeParams p = base;
    p.seed = 22;
    p.pose = 1.0;
    const test::Prepared tgt = test::prepare(p, unmerged);
    const int torso = src.shape.find_part("torso");
    auto stub = [&](const test::Prepared& x) {  // the shortest torso link between two junctions
        int found = -1;
        for (size_t l = 0; l < x.skeleton.links.size(); ++l) {
            const auto& n = x.skeleton.links[l].nodes;
            if (x.skeleton.is_junction(n.front()) && x.skeleton.is_junction(n.back()) &&
                test::path_part(x, n) == torso &&
                (found < 0 || x.skeleton.link_length(static_cast<int>(l)) < x.skeleton.link_length(found)))
                found = static_cast<int>(l);
        }
        return found;
    };
    const int s_stub = stub(src), t_stub = stub(tgt);
    ASSERT_GE(s_stub, 0);
    ASSERT_GE(t_stub, 0);
    CorrespondOptions o;
    Report report;
    const Correspondence on = match_skeletons(src.skeleton, src.functions, tgt.skeleton, tgt.functions, o,
                                              Progress(), report);
    ASSERT_EQ(on.source_link_match[s_stub], std::vector<int>{t_stub});
    // Direction: the node pairs along the stub put the source's hind end on the target's hind end.
    const int hind = src.shape.find_part("leg_upper_back_left");
    ASSERT_GE(hind, 0);
    auto end_near = [&](const test::Prepared& x, int link) {  // the stub's end nearer the hind legs
        const auto& n = x.skeleton.links[link].nodes;
        Vec3 c = Vec3::Zero();
        int k = 0;
        for (int m = 0; m < x.skeleton.node_count(); ++m)
            if (x.node_part[m] == hind) c += x.skeleton.nodes[m].position, ++k;
        c /= std::max(1, k);
        return (x.skeleton.nodes[n.front()].position - c).norm() < (x.skeleton.nodes[n.back()].position - c).norm()
                   ? n.front()
                   : n.back();
    };
    const int s_hind = end_near(src, s_stub), t_hind = end_near(tgt, t_stub);
    bool hind_meets_hind = false;
    for (const LinkPair& lp : on.link_pairs)
        if (lp.source_links == std::vector<int>{s_stub}) {
            const bool s_first = lp.source_nodes.front() == s_hind, t_first = lp.target_nodes.front() == t_hind;
            hind_meets_hind = s_first == t_first;
            EXPECT_EQ(lp.from_pair, lp.to_pair);
        }
    EXPECT_TRUE(hind_meets_hind);
    o.pair_cluster_links = false;
    const Correspondence off = match_skeletons(src.skeleton, src.functions, tgt.skeleton, tgt.functions, o,
                                               Progress(), report);
    EXPECT_TRUE(off.source_link_match[s_stub].empty());
}
