// Several analyses per mesh, the correspondences between them and the consensus that keeps one
// (correspond/realizations.h): what `segtransfer match` and the Python module's match return.

#include "correspond/correspond_checks.h"
#include "correspond/synthetic.h"

#include "segtransfer/core/errors.h"
#include "segtransfer/correspond/realizations.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace segtransfer;

namespace {

// A mesh whose vertex i is node i of the figure (the synthetic figures own one vertex a node).
Mesh node_mesh(const test::Figure& f) {
    Mesh m;
    for (const auto& n : f.skeleton.nodes) m.positions.push_back(n.position);
    return m;
}

// The draws of a generated shape, each with the node parts score_links reads.
std::vector<test::Prepared> prepared_draws(const fixtures::ShapeParams& params, int draws,
                                           std::vector<SurfaceSkeleton>& analysed) {
    test::Prepared base;
    base.shape = fixtures::make_shape(params);
    base.mesh = fixtures::to_mesh(base.shape);
    Report report;
    analysed = analyse_draws(base.mesh, AnalysisOptions{}, SkeletonOptions{}, draws, Progress(), report);
    std::vector<int> triangle_part(base.mesh.triangle_count());
    for (int t = 0; t < base.mesh.triangle_count(); ++t)
        triangle_part[t] = base.shape.face_part[base.mesh.triangle_polygon[t]];
    std::vector<test::Prepared> out;
    for (const SurfaceSkeleton& a : analysed) {
        test::Prepared p = base;
        p.functions = a.functions;
        p.skeleton = a.skeleton;
        p.node_part = majority_node_labels(p.skeleton, p.mesh, triangle_part, NodeVertices::owned);
        out.push_back(std::move(p));
    }
    return out;
}

}  // namespace

TEST(Realizations, CarriedPositionsFollowTheMatchAndFillUnmatchedNodesFromNeighbours) {
    const test::Figure f = test::creature();
    const Mesh m = node_mesh(f);
    Report report;
    Correspondence c = match_skeletons(f.skeleton, f.functions, f.skeleton, f.functions,
                                       CorrespondOptions{}, Progress(), report);
    const int n = f.skeleton.node_count();
    std::vector<Vec3> carried = carried_positions(m, f.skeleton, f.skeleton, c, n);
    for (int v = 0; v < n; ++v) {
        const int s = c.target_node_match[v];
        if (s >= 0) EXPECT_LT((carried[v] - m.positions[s]).norm(), 1e-12) << "node " << v;
    }
    // A terminal left unmatched takes its neighbour's place on the source.
    const int tip = f.skeleton.links[1].nodes.back();
    ASSERT_EQ(f.skeleton.degree(tip), 1);
    const int next = f.skeleton.node_neighbors[tip][0];
    ASSERT_GE(c.target_node_match[next], 0);
    c.target_node_match[tip] = -1;
    carried = carried_positions(m, f.skeleton, f.skeleton, c, n);
    EXPECT_LT((carried[tip] - m.positions[c.target_node_match[next]]).norm(), 1e-12);
    // Nothing matched: nowhere.
    std::fill(c.target_node_match.begin(), c.target_node_match.end(), -1);
    carried = carried_positions(m, f.skeleton, f.skeleton, c, n);
    for (const Vec3& p : carried) EXPECT_FALSE(std::isfinite(p.x()));
}

TEST(Realizations, AgreementIsTheAreaCarriedToWithinTheDistance) {
    const double nan = std::nan("");
    const std::vector<Vec3> a = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0), Vec3(nan, 0, 0)};
    const std::vector<Vec3> b = {Vec3(0, 0.05, 0), Vec3(1, 0.5, 0), Vec3(nan, 0, 0), Vec3(3, 0, 0)};
    const std::vector<double> areas = {1.0, 2.0, 3.0, 4.0};
    EXPECT_DOUBLE_EQ(carried_agreement(a, b, areas, 0.1), 0.1);   // the first vertex only
    EXPECT_DOUBLE_EQ(carried_agreement(a, b, areas, 0.6), 0.3);   // and the second
    EXPECT_DOUBLE_EQ(carried_agreement(a, a, areas, 1e-9), 0.6);  // unknown never agrees
}

TEST(Realizations, DrawOptionsFlipTheNumberingAndWidenTheSpacing) {
    AnalysisOptions base;
    base.msp_skip_hops_offset = 0;
    EXPECT_EQ(draw_analysis_options(base, 0).canonical_order, base.canonical_order);
    EXPECT_EQ(draw_analysis_options(base, 1).canonical_order, !base.canonical_order);
    EXPECT_EQ(draw_analysis_options(base, 2).canonical_order, base.canonical_order);
    EXPECT_EQ(draw_analysis_options(base, 3).msp_skip_hops_offset, 1);
    EXPECT_EQ(draw_analysis_options(base, 5).msp_skip_hops_offset, 2);
    // geometric_draws: both numberings canonical (start 0, then the shuffled start 2); never
    // the file's order.
    AnalysisOptions geometric;
    geometric.geometric_draws = true;
    for (int k = 0; k < 6; ++k) {
        const AnalysisOptions o = draw_analysis_options(geometric, k);
        EXPECT_TRUE(o.canonical_order) << k;
        EXPECT_EQ(o.canonical_start, k % 2 == 0 ? 0 : 2) << k;
        EXPECT_EQ(o.msp_skip_hops_offset, k / 2) << k;
    }
}

TEST(Realizations, TheRealizationTheOthersAgreeWithMostIsKept) {
    fixtures::ShapeParams sp;
    sp.target_faces = 2000;
    fixtures::ShapeParams tp = sp;
    tp.seed = 22;
    tp.pose = 0.5;
    std::vector<SurfaceSkeleton> s, t;
    const auto src = prepared_draws(sp, 4, s);
    const auto tgt = prepared_draws(tp, 4, t);
    Report report;
    const RealizationsMatch m =
        match_realizations(src[0].mesh, s, tgt[0].mesh, t, CorrespondOptions{}, Progress(), report);
    ASSERT_EQ(m.realizations.size(), 8u);
    for (const MatchRealization& r : m.realizations) {
        EXPECT_GE(r.consensus, 0.0);
        EXPECT_LE(r.consensus, 1.0);
        EXPECT_LE(r.consensus, m.kept().consensus);
    }
    const nlohmann::json& d = report.data().at("match_realizations");
    EXPECT_EQ(d.at("names").size(), 8u);
    EXPECT_EQ(d.at("chosen"), m.kept().pairing.name);
    EXPECT_EQ(report.counter("correspond.realizations"), 8.0);
    // The first realization is the single analysis of each mesh, as match_skeletons gives it.
    const Correspondence one = match_skeletons(s[0].skeleton, s[0].functions, t[0].skeleton,
                                               t[0].functions, CorrespondOptions{}, Progress(), report);
    EXPECT_EQ(m.realizations[0].correspondence.node_pairs, one.node_pairs);
    // Without the cross pairings: four; one draw: one, kept.
    CorrespondOptions o;
    o.match_cross_realizations = false;
    EXPECT_EQ(match_realizations(src[0].mesh, s, tgt[0].mesh, t, o, Progress(), report).realizations.size(), 4u);
    const std::vector<SurfaceSkeleton> s1(s.begin(), s.begin() + 1), t1(t.begin(), t.begin() + 1);
    const RealizationsMatch single = match_realizations(src[0].mesh, s1, tgt[0].mesh, t1, o, Progress(), report);
    ASSERT_EQ(single.realizations.size(), 1u);
    EXPECT_EQ(single.kept().correspondence.node_pairs, one.node_pairs);
    EXPECT_EQ(single.kept().consensus, 1.0);
}

TEST(Realizations, BadOptionsAreInputErrors) {
    const test::Figure f = test::creature();
    Report report;
    std::vector<SurfaceSkeleton> s(1);
    s[0].skeleton = f.skeleton;
    s[0].functions = f.functions;
    const Mesh m = node_mesh(f);
    CorrespondOptions o;
    o.consensus_distance = 0.0;
    EXPECT_THROW(match_realizations(m, s, m, s, o, Progress(), report), InputError);
    EXPECT_THROW(match_realizations(m, s, m, {}, CorrespondOptions{}, Progress(), report), InputError);
    EXPECT_THROW(analyse_draws(m, AnalysisOptions{}, SkeletonOptions{}, 0, Progress(), report), InputError);
    EXPECT_THROW(analyse_draws(m, AnalysisOptions{}, SkeletonOptions{}, 7, Progress(), report), InputError);
}

// Issue 11's generated shapes (CorrespondShapes.LinksOverPoseProportionAndResolution's eight
// pairs), the kept realization against the first (the single analysis of each mesh).
TEST(CorrespondShapes, TheKeptRealizationGetsAtLeastTheLinksTheFirstDoes) {
    int links = 0, links_kept = 0, right_first = 0, right_kept = 0, swaps_kept = 0;
    for (int body = 0; body < 2; ++body) {
        const fixtures::ShapeParams base =
            test::shapes_source(body ? fixtures::Body::Quadruped : fixtures::Body::Biped);
        std::vector<SurfaceSkeleton> s;
        const auto src = prepared_draws(base, 4, s);
        for (int v = 0; v < 4; ++v) {
            const fixtures::ShapeParams p = test::shapes_variant(base, v);
            std::vector<SurfaceSkeleton> t;
            const auto tgt = prepared_draws(p, 4, t);
            Report report;
            const RealizationsMatch m =
                match_realizations(src[0].mesh, s, tgt[0].mesh, t, CorrespondOptions{}, Progress(), report);
            const MatchRealization& first = m.realizations[0];
            const MatchRealization& kept = m.kept();
            const test::LinkScore a = test::score_links(src[first.pairing.source], tgt[first.pairing.target],
                                                        first.correspondence);
            const test::LinkScore b = test::score_links(src[kept.pairing.source], tgt[kept.pairing.target],
                                                        kept.correspondence);
            links += a.links, links_kept += b.links, right_first += a.right, right_kept += b.right;
            swaps_kept += b.swaps;
            std::printf("%s variant %d: first %d/%d, kept '%s' %d/%d (%d swaps)%s\n",
                        fixtures::body_name(base.body), v, a.right, a.links, kept.pairing.name.c_str(),
                        b.right, b.links, b.swaps, b.text.c_str());
        }
    }
    std::printf("generated shapes: first %d/%d, kept %d/%d links right, %d swaps\n", right_first,
                links, right_kept, links_kept, swaps_kept);
    EXPECT_GE(right_kept, right_first);
}
