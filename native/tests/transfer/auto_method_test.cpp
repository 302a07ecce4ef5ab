#include "analysis/renumbered.h"
#include "fixtures/shapes.h"
#include "segtransfer/core/errors.h"
#include "segtransfer/eval/metrics.h"
#include "segtransfer/mesh/intake.h"
#include "segtransfer/transfer/auto_method.h"
#include "segtransfer/transfer/layout.h"
#include "segtransfer/transfer/pipeline.h"
#include "segtransfer/transfer/skeleton_method.h"
#include "segtransfer/transfer/thickness.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <string>

using namespace segtransfer;

namespace {

// Two triangles of area 0.5 and one of area 2.
Mesh three_triangles() {
    Mesh m;
    m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {3, 0, 0}, {4, 0, 0},
                   {3, 1, 0}, {6, 0, 0}, {8, 0, 0}, {6, 2, 0}};
    m.triangles = {{0, 1, 2}, {3, 4, 5}, {6, 7, 8}};
    return m;
}

AutoCandidate candidate(double share_distance, double chamfer = -1, double matched = -1) {
    AutoCandidate c;
    c.ok = true;
    c.share_distance = share_distance;
    c.chamfer = chamfer;
    c.matched_share = matched;
    return c;
}

// A 4000-face figure and the same figure posed (pose 1, seed 3), as shapes and meshes.
struct PosedPair {
    fixtures::Shape source_shape, posed_shape;
    Mesh source, posed;
};

PosedPair posed_pair() {
    PosedPair pair;
    fixtures::ShapeParams p;
    p.target_faces = 4000;
    pair.source_shape = fixtures::make_shape(p);
    p.pose = 1.0;
    p.seed = 3;
    pair.posed_shape = fixtures::make_shape(p);
    Report intake_report;
    pair.source = intake_polygons(pair.source_shape.soup, {}, intake_report);
    pair.posed = intake_polygons(pair.posed_shape.soup, {}, intake_report);
    return pair;
}

// The source's labels transferred onto the posed figure with `o`; the run must succeed.
TargetResult transfer_posed(const PosedPair& pair, const TransferOptions& o) {
    Report report;
    auto results =
        transfer_labels(pair.source, pair.source_shape.labels, {&pair.posed}, o, Progress(), report);
    EXPECT_TRUE(results[0].ok) << results[0].error;
    return results[0];
}

// The posed pair transferred by `method` with two draws, no border snapping and `set` applied to
// the options.
template <class Set>
TargetResult transfer_two_draws(const PosedPair& pair, const std::string& method, Set&& set) {
    TransferOptions o;
    o.method = method;
    o.skeleton_transfer.draws = 2;
    o.border_snap.enabled = false;  // the chain's labels as the choice and the vote left them
    set(o);
    return transfer_posed(pair, o);
}

// `auto` by transfer_two_draws with every realization voting, then `set`.
template <class Set>
TargetResult auto_every_realization_voting(const PosedPair& pair, Set&& set) {
    return transfer_two_draws(pair, "auto", [&](TransferOptions& o) {
        o.skeleton_transfer.vote_temperature = 1e6;
        set(o);
    });
}

// Preparing the source with `set(options, value)` for each bad value is an input error that
// names the option.
template <class Set>
void expect_refused(const PosedPair& pair, const std::vector<double>& bad, const std::string& name,
                    Set&& set) {
    for (double value : bad) {
        TransferOptions o;
        set(o, value);
        Report report;
        try {
            PreparedSource(pair.source, pair.source_shape.labels, o, report);
            ADD_FAILURE() << name << " accepted " << value;
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find(name), std::string::npos);
        }
    }
}

}  // namespace

TEST(AutoMethod, AreaSharesAreAreaWeightedAndSparseLabelsAreFine) {
    const Mesh m = three_triangles();
    const AreaShares s = part_area_shares(m, {7, 2000000000, -1});
    ASSERT_EQ(s.size(), 2u);
    EXPECT_DOUBLE_EQ(s.at(7), 0.5 / 3.0);
    EXPECT_DOUBLE_EQ(s.at(2000000000), 0.5 / 3.0);  // the unassigned one counts in the total
    EXPECT_DOUBLE_EQ(share_distance(s, s), 0.0);
    EXPECT_DOUBLE_EQ(share_distance({{0, 1.0}}, {{1, 1.0}}), 1.0);
    const AreaShares a{{0, 0.5}, {1, 0.5}}, b{{0, 0.8}, {2, 0.2}};
    EXPECT_DOUBLE_EQ(share_distance(a, b), 0.5 * (0.3 + 0.5 + 0.2));
    EXPECT_DOUBLE_EQ(share_distance(a, b), share_distance(b, a));
}

TEST(AutoMethod, EveryRuleDecidesAndSaysWhy) {
    const AutoOptions o;
    const double loose = 2 * o.trust_chamfer, tight = o.trust_chamfer / 2;
    const double plausible_share = o.max_share_distance / 2;
    AutoCandidate failed;
    failed.error = "no skeleton";
    AutoChoice c = choose_auto(candidate(0.3, loose), failed, o, 1.0);
    EXPECT_EQ(c.method, "nearest");
    EXPECT_NE(c.reason.find("no skeleton"), std::string::npos) << c.reason;

    c = choose_auto(candidate(0.3, loose),
                    candidate(plausible_share, -1, o.min_matched_share / 2), o, 1.0);
    EXPECT_EQ(c.method, "nearest");
    EXPECT_NE(c.reason.find("labelled only"), std::string::npos) << c.reason;

    c = choose_auto(candidate(0.9, loose), candidate(o.max_share_distance + 0.01, -1, 1.0), o, 1.0);
    EXPECT_EQ(c.method, "nearest");
    EXPECT_NE(c.reason.find("differ from the source"), std::string::npos) << c.reason;

    // Far-off part areas, but the two results disagree almost everywhere on a loose fit.
    AutoCandidate disagreeing = candidate(o.max_share_distance + 0.01, -1, 1.0);
    disagreeing.agreement = o.disagreement_override / 2;
    c = choose_auto(candidate(0.1, loose), disagreeing, o, 1.0);
    EXPECT_EQ(c.method, "skeleton");
    EXPECT_NE(c.reason.find("agree on only"), std::string::npos) << c.reason;
    c = choose_auto(candidate(0.1, tight), disagreeing, o, 1.0);
    EXPECT_EQ(c.method, "nearest");

    c = choose_auto(candidate(0.3, tight), candidate(plausible_share, -1, 1.0), o, 1.0);
    EXPECT_EQ(c.method, "nearest");
    EXPECT_NE(c.reason.find("fits closely"), std::string::npos) << c.reason;

    c = choose_auto(candidate(0.3, loose), candidate(plausible_share, -1, 1.0), o, 1.0);
    EXPECT_EQ(c.method, "skeleton");
    EXPECT_NE(c.reason.find("loose"), std::string::npos) << c.reason;

    // Below the matched share the skeleton result is kept only when its part
    // thicknesses are clearly nearer the source's and areas + thicknesses no farther.
    const double few = o.min_matched_share / 2;
    AutoCandidate rigid = candidate(0.3, loose);
    rigid.thickness_distance = 0.3;
    AutoCandidate thinner = candidate(plausible_share, -1, few);
    thinner.thickness_distance = rigid.thickness_distance - 2 * o.min_thickness_gain;
    c = choose_auto(rigid, thinner, o, 1.0);
    EXPECT_EQ(c.method, "skeleton");
    EXPECT_NE(c.reason.find("clearly nearer"), std::string::npos) << c.reason;
    AutoOptions refuse = o;
    refuse.compare_below_matched = false;
    EXPECT_EQ(choose_auto(rigid, thinner, refuse, 1.0).method, "nearest");
    EXPECT_EQ(choose_auto(candidate(0.3, tight), thinner, o, 1.0).method, "nearest");
    AutoCandidate slightly = thinner;
    slightly.thickness_distance = rigid.thickness_distance - o.min_thickness_gain / 2;
    c = choose_auto(rigid, slightly, o, 1.0);
    EXPECT_EQ(c.method, "nearest");
    EXPECT_NE(c.reason.find("not clearly better"), std::string::npos) << c.reason;
    // Thinner parts but areas so much farther that the two together are worse; with the
    // thicknesses weighed ten times the same result wins.
    AutoCandidate far_areas = thinner;
    far_areas.share_distance = o.max_share_distance * 0.99;
    AutoCandidate close_rigid = rigid;
    close_rigid.share_distance = 0.0;
    EXPECT_GT(far_areas.share_distance + far_areas.thickness_distance,
              close_rigid.thickness_distance);
    EXPECT_EQ(choose_auto(close_rigid, far_areas, o, 1.0).method, "nearest");
    EXPECT_EQ(choose_auto(close_rigid, far_areas, o, 10.0).method, "skeleton");

    // On a close rigid fit a plausible skeleton result wins by the same test: thicknesses
    // clearly nearer, areas + thicknesses no farther (a body in another pose can fit closely).
    AutoCandidate tight_rigid = candidate(0.3, tight);
    tight_rigid.thickness_distance = 0.3;
    AutoCandidate matched_thinner = thinner;
    matched_thinner.matched_share = 1.0;
    c = choose_auto(tight_rigid, matched_thinner, o, 1.0);
    EXPECT_EQ(c.method, "skeleton");
    EXPECT_NE(c.reason.find("fits closely"), std::string::npos) << c.reason;
    EXPECT_NE(c.reason.find("clearly nearer"), std::string::npos) << c.reason;
    AutoOptions tight_decides = o;
    tight_decides.compare_when_tight = false;
    EXPECT_EQ(choose_auto(tight_rigid, matched_thinner, tight_decides, 1.0).method, "nearest");
    AutoCandidate matched_slightly = slightly;
    matched_slightly.matched_share = 1.0;
    c = choose_auto(tight_rigid, matched_slightly, o, 1.0);
    EXPECT_EQ(c.method, "nearest");
    EXPECT_NE(c.reason.find("not clearly better"), std::string::npos) << c.reason;
    AutoCandidate implausible = matched_thinner;
    implausible.share_distance = o.max_share_distance + 0.01;
    EXPECT_EQ(choose_auto(tight_rigid, implausible, o, 10.0).method, "nearest");
    // Few nodes matched on a close fit: the same test decides (Teddy 164 with its quads: 58 % of
    // its nodes matched, chamfer 0.079, part thicknesses 0.079 against the rigid result's 0.137).
    c = choose_auto(tight_rigid, thinner, o, 1.0);
    EXPECT_EQ(c.method, "skeleton");
    EXPECT_NE(c.reason.find("labelled only"), std::string::npos) << c.reason;
    EXPECT_NE(c.reason.find("is close"), std::string::npos) << c.reason;
    EXPECT_EQ(choose_auto(tight_rigid, thinner, tight_decides, 1.0).method, "nearest");
    EXPECT_EQ(choose_auto(tight_rigid, thinner, refuse, 1.0).method, "nearest");
    EXPECT_EQ(choose_auto(tight_rigid, slightly, o, 1.0).method, "nearest");

    // With several realizations the nearest one's part areas judge whether the chain can be
    // trusted here (the kept one was chosen by areas and thicknesses together).
    AutoCandidate realizations = candidate(o.max_share_distance + 0.01, -1, 1.0);
    realizations.least_share_distance = plausible_share;
    c = choose_auto(candidate(0.3, loose), realizations, o, 1.0);
    EXPECT_EQ(c.method, "skeleton");
    EXPECT_NE(c.reason.find("nearest realization"), std::string::npos) << c.reason;
    realizations.least_share_distance = o.max_share_distance + 0.02;
    realizations.share_distance = plausible_share;  // (cannot be below the least; the least rules)
    c = choose_auto(candidate(0.3, loose), realizations, o, 1.0);
    EXPECT_EQ(c.method, "nearest");
    EXPECT_NE(c.reason.find("nearest realization"), std::string::npos) << c.reason;
}

namespace {

// `o` with the refusal of scrambled skeleton results (max_foreign_border) off.
AutoOptions off_too(AutoOptions o) {
    o.max_foreign_border = 0.0;
    return o;
}

}  // namespace

TEST(AutoMethod, ResultsWithPartsSideBySideThatDoNotTouchOnTheSourceLose) {
    // Human 7 (chamfer 0.079): the rigid result puts a hand on a thigh, 22% of its part borders
    // between parts that do not touch on the source, against none in the skeleton result, whose
    // thicknesses are nearer the source's by less than min_thickness_gain.
    const AutoOptions o;
    AutoCandidate rigid = candidate(0.12, o.trust_chamfer * 0.99);
    rigid.thickness_distance = 0.20;
    AutoCandidate skel = candidate(o.max_share_distance * 0.7, -1, 0.93);
    skel.thickness_distance = 0.19;
    rigid.foreign_border = 0.22;
    skel.foreign_border = 0.0;
    AutoChoice c = choose_auto(rigid, skel, o, 1.0);
    EXPECT_EQ(c.method, "skeleton");
    EXPECT_NE(c.reason.find("do not touch on the source"), std::string::npos) << c.reason;
    EXPECT_NE(c.reason.find("fits closely"), std::string::npos) << c.reason;
    // by less than the gain, unknown, or with the rule off: the close fit decides
    skel.foreign_border = rigid.foreign_border - o.foreign_border_gain / 2;
    EXPECT_EQ(choose_auto(rigid, skel, o, 1.0).method, "nearest");
    skel.foreign_border = -1.0;
    EXPECT_EQ(choose_auto(rigid, skel, o, 1.0).method, "nearest");
    skel.foreign_border = 0.0;
    AutoOptions off = o;
    off.foreign_border_gain = 0.0;
    EXPECT_EQ(choose_auto(rigid, skel, off, 1.0).method, "nearest");
    // an implausible skeleton result (part areas, matched share) is not rescued by it
    AutoCandidate implausible = skel;
    implausible.share_distance = o.max_share_distance + 0.01;
    EXPECT_EQ(choose_auto(rigid, implausible, o, 1.0).method, "nearest");
    implausible = skel;
    implausible.matched_share = o.min_matched_share / 2;
    EXPECT_EQ(choose_auto(rigid, implausible, o, 1.0).method, "nearest");
    // Whatever the fit, a skeleton result most of whose borders lie between parts that do not
    // touch on the source is refused when the rigid result's share is smaller (Bust 310: 84%
    // against 35%).
    AutoCandidate loose_rigid = candidate(0.3, 2 * o.trust_chamfer);
    loose_rigid.foreign_border = 0.35;
    AutoCandidate scrambled = candidate(o.max_share_distance / 2, -1, 1.0);
    scrambled.foreign_border = 0.84;
    c = choose_auto(loose_rigid, scrambled, o, 1.0);
    EXPECT_EQ(c.method, "nearest");
    EXPECT_NE(c.reason.find("of the skeleton result's part borders"), std::string::npos) << c.reason;
    EXPECT_EQ(choose_auto(loose_rigid, scrambled, off_too(o), 1.0).method, "skeleton");
    EXPECT_TRUE(scrambled_skeleton(loose_rigid, scrambled, o));  // nor guides the rigid alignment
    EXPECT_FALSE(scrambled_skeleton(loose_rigid, scrambled, off_too(o)));
    loose_rigid.foreign_border = 0.9;  // the rigid result is no better
    EXPECT_EQ(choose_auto(loose_rigid, scrambled, o, 1.0).method, "skeleton");
    loose_rigid.foreign_border = 0.35;
    scrambled.foreign_border = o.max_foreign_border;  // at most the limit
    EXPECT_EQ(choose_auto(loose_rigid, scrambled, o, 1.0).method, "skeleton");
    // bad values are refused, naming the option
    const PosedPair pair = posed_pair();
    expect_refused(pair, {-0.1, std::numeric_limits<double>::infinity()}, "foreign_border_gain",
                   [](TransferOptions& t, double v) { t.auto_method.foreign_border_gain = v; });
    expect_refused(pair, {-0.1, std::numeric_limits<double>::quiet_NaN()}, "max_foreign_border",
                   [](TransferOptions& t, double v) { t.auto_method.max_foreign_border = v; });
    expect_refused(pair, {-0.1, 1.5, std::numeric_limits<double>::quiet_NaN()},
                   "foreign_border_min_share",
                   [](TransferOptions& t, double v) { t.auto_method.foreign_border_min_share = v; });
}

TEST(AutoMethod, AGuidedRigidCandidateMustAgreeMoreAndMeasureNoFarther) {
    AutoOptions o;
    const RealizationScore best_fit{true, 0.10, 0.20};  // judged 0.3 with weight 1
    const RealizationScore nearer{true, 0.05, 0.20}, farther{true, 0.10, 0.30};
    EXPECT_TRUE(guided_candidate_wins(0.8, 0.7, nearer, best_fit, o, 1.0));
    EXPECT_TRUE(guided_candidate_wins(0.8, 0.7, best_fit, best_fit, o, 1.0));  // as near: fine
    EXPECT_FALSE(guided_candidate_wins(0.7, 0.7, nearer, best_fit, o, 1.0));  // agreement first
    EXPECT_FALSE(guided_candidate_wins(0.8, 0.7, farther, best_fit, o, 1.0));
    // the weight: {0.0, 0.3} is judged 0.3 (as near) with weight 1, 0.6 (farther) with 2
    const RealizationScore thick{true, 0.0, 0.3};
    EXPECT_TRUE(guided_candidate_wins(0.8, 0.7, thick, best_fit, o, 1.0));
    EXPECT_FALSE(guided_candidate_wins(0.8, 0.7, thick, best_fit, o, 2.0));
    o.guide_needs_nearer_parts = false;  // agreement alone, as before
    EXPECT_TRUE(guided_candidate_wins(0.8, 0.7, farther, best_fit, o, 1.0));
}

// End to end: both methods run, the choice is reported, the labels are the chosen method's.
TEST(AutoMethod, RunsBothMethodsAndReturnsTheChosenOne) {
    const PosedPair pair = posed_pair();
    const fixtures::Shape& source_shape = pair.source_shape;
    const Mesh& source = pair.source;
    const Mesh& posed = pair.posed;
    TransferOptions options;
    options.method = "auto";
    options.border_snap.enabled = false;  // the alternatives as the vote left them (BorderSnap.*)
    Report report;
    const auto results =
        transfer_labels(source, source_shape.labels, {&source, &posed}, options, Progress(), report);
    ASSERT_EQ(results.size(), 2u);
    for (const auto& r : results) {
        ASSERT_TRUE(r.ok) << r.error;
        const auto& d = r.report.data().at("auto");
        const std::string method = d.at("method");
        ASSERT_TRUE(method == "nearest" || method == "skeleton") << method;
        EXPECT_FALSE(d.at("reason").get<std::string>().empty());
        ASSERT_EQ(r.alternatives.count("nearest"), 1u);
        ASSERT_EQ(r.alternatives.count(method), 1u);
        EXPECT_EQ(r.labels, r.alternatives.at(method));
        // Every realization of the skeleton chain, to score on a benchmark; the kept one is among
        // them (the skeleton result is it, unless a part fell back to the rigid labels).
        const auto& second = r.report.data().at("skeleton_second_opinion");
        const SkeletonTransferOptions so;
        const size_t n = realization_pairings(so.draws, so.cross_realizations).size();
        ASSERT_EQ(n, 8u);  // four draws, crossed within each spacing
        ASSERT_EQ(second.at("realizations").size(), n);
        for (const auto& name : second.at("realizations")) {
            const auto it = r.alternatives.find("skeleton realization: " + name.get<std::string>());
            ASSERT_NE(it, r.alternatives.end()) << name;
            EXPECT_EQ(it->second.size(), r.labels.size());
        }
        // The per-realization record: matched shares in [0, 1], a square agreement matrix
        // with ones on its diagonal, each realization's agreement with the rigid result.
        ASSERT_EQ(second.at("matched_share").size(), n);
        ASSERT_EQ(second.at("log10_leaf_cost").size(), n);
        ASSERT_EQ(second.at("consensus").size(), n);
        const auto& pairwise = second.at("pairwise_agreement");
        ASSERT_EQ(pairwise.size(), n);
        for (size_t i = 0; i < n; ++i) {
            const double m = second.at("matched_share")[i];
            EXPECT_TRUE(m >= 0.0 && m <= 1.0) << m;
            ASSERT_EQ(pairwise[i].size(), n);
            EXPECT_DOUBLE_EQ(pairwise[i][i].get<double>(), 1.0);
            double others = 0.0;
            for (size_t j = 0; j < n; ++j) {
                EXPECT_DOUBLE_EQ(pairwise[i][j].get<double>(), pairwise[j][i].get<double>());
                if (j != i) others += pairwise[i][j].get<double>();
            }
            EXPECT_NEAR(second.at("consensus")[i].get<double>(), others / (n - 1), 1e-12);
        }
        const auto& rigid_agreement = d.at("skeleton").at("realization_agreement");
        EXPECT_EQ(rigid_agreement.size(), n);
        const std::string chosen = second.at("chosen");
        const std::vector<int>& kept = r.alternatives.at("skeleton realization: " + chosen);
        if (!second.contains("voters")) {
            // one voter: the skeleton result is the kept realization
            EXPECT_DOUBLE_EQ(rigid_agreement.at(chosen).get<double>(),
                             d.at("skeleton").at("agreement").get<double>());
            if (!r.report.data().at("auto").contains("parts"))
                EXPECT_EQ(r.alternatives.at("skeleton"), kept);
        } else {
            // the realizations voted (skeleton_transfer.vote_temperature): the kept one first
            EXPECT_EQ(second.at("voters")[0].at("realization"), chosen);
            const Mesh& m = &r == &results[0] ? source : posed;
            if (!r.report.data().at("auto").contains("parts"))
                EXPECT_NEAR(label_agreement(m, triangle_labels_from_polygons(m, r.alternatives.at("skeleton")),
                                            triangle_labels_from_polygons(m, kept)),
                            second.at("vote_agreement_with_chosen").get<double>(), 1e-9);
        }
    }
    // Both results' foreign borders are recorded; onto itself the rigid result has none.
    for (const auto& r : results) {
        const auto& d = r.report.data().at("auto");
        for (const double f : {d.at("nearest").at("foreign_border").get<double>(),
                               d.at("skeleton").at("foreign_border").get<double>()})
            EXPECT_TRUE(f >= 0.0 && f <= 1.0) << f;
    }
    EXPECT_EQ(results[0].report.data().at("auto").at("nearest").at("foreign_border"), 0.0);
    // Onto itself the alignment is exact: nearest decides and returns the source's labels.
    EXPECT_EQ(results[0].report.data().at("auto").at("method"), "nearest");
    EXPECT_GE(label_accuracy(source, Labels{results[0].labels, source_shape.labels.names},
                             source_shape.labels),
              0.99);
}

TEST(AutoMethod, APartWithAnImplausibleAreaFallsBackToTheRigidResult) {
    const Mesh m = three_triangles();  // areas 0.5, 0.5, 2
    const AreaShares source{{0, 1.0 / 6}, {1, 1.0 / 6}, {2, 2.0 / 3}};
    const std::vector<int> rigid{0, 1, 2};
    std::vector<int> skeleton{0, 0, 2};  // part 1 is missing from the skeleton result
    AutoOptions o;
    o.max_part_ratio = 0;  // off: nothing changes
    EXPECT_TRUE(fall_back_per_part(m, source, rigid, skeleton, o).empty());
    EXPECT_EQ(skeleton, (std::vector<int>{0, 0, 2}));
    o.max_part_ratio = 2;
    const auto parts = fall_back_per_part(m, source, rigid, skeleton, o);
    EXPECT_EQ(skeleton, (std::vector<int>{0, 1, 2}));
    EXPECT_EQ(parts.at("1").at("method"), "nearest");
    EXPECT_DOUBLE_EQ(parts.at("1").at("area_ratio").get<double>(), 0.0);
    EXPECT_EQ(parts.at("0").at("method"), "skeleton");
    EXPECT_EQ(parts.at("2").at("method"), "skeleton");
}

TEST(AutoMethod, APartFallbackThatPutsThePartAreasFartherFromTheSourcesIsRefused) {
    const Mesh m = three_triangles();  // areas 0.5, 0.5, 2
    const AreaShares source{{0, 1.0 / 3}, {1, 1.0 / 6}, {2, 0.5}};
    // Part 1 is missing from the skeleton result, but the rigid result (a loose fit) puts part
    // 1 everywhere: taking its labels wherever either puts part 1 would relabel the whole mesh.
    const std::vector<int> rigid{1, 1, 1};
    const std::vector<int> skeleton{0, 0, 2};
    AutoOptions o;
    o.max_part_ratio = 2;
    std::vector<int> labels = skeleton;
    const auto parts = fall_back_per_part(m, source, rigid, labels, o);
    EXPECT_EQ(labels, skeleton);
    EXPECT_EQ(parts.at("1").at("method"), "skeleton");
    EXPECT_TRUE(parts.at("1").at("refused_fallback").get<bool>());
    EXPECT_DOUBLE_EQ(parts.at("1").at("area_ratio").get<double>(), 0.0);
    EXPECT_FALSE(parts.at("0").contains("refused_fallback"));
    // The measure can be given (the pipeline's: part areas + thicknesses): one by which the
    // fallback comes nearer lets it through.
    labels = skeleton;
    const LabelFarness prefers_rigid = [&](const std::vector<int>& l) { return l == rigid ? 0.0 : 1.0; };
    EXPECT_EQ(fall_back_per_part(m, source, rigid, labels, o, prefers_rigid).at("1").at("method"),
              "nearest");
    EXPECT_EQ(labels, rigid);
    // Without the checks the fallback goes through (the rigid result as a whole measures
    // farther here too: 0.83 from the source's part areas against the skeleton result's 0.25).
    o.fallback_needs_nearer_parts = false;
    labels = skeleton;
    EXPECT_EQ(fall_back_per_part(m, source, rigid, labels, o).at("1").at("refused_because"),
              "the rigid result measures farther from the source's parts");
    EXPECT_EQ(labels, skeleton);
    o.fallback_needs_nearer_rigid = false;
    EXPECT_EQ(fall_back_per_part(m, source, rigid, labels, o).at("1").at("method"), "nearest");
    EXPECT_EQ(labels, rigid);
}

TEST(AutoMethod, APartFallbackFromARigidResultThatMeasuresFartherThanTheSkeletonsIsRefused) {
    // The fallback itself would come nearer the source's parts (0.2 against the skeleton
    // result's 0.5), but the rigid result as a whole measures farther (0.9): its labels are no
    // safer a guess for the weak part (Bird 248 with a hole: the rigid result 0.39 accurate,
    // the skeleton result 0.97, its body 0.32 x the source's share).
    const Mesh m = three_triangles();
    const AreaShares source{{0, 1.0 / 6}, {1, 1.0 / 6}, {2, 2.0 / 3}};
    const std::vector<int> rigid{2, 1, 2};
    const std::vector<int> skeleton{0, 0, 2};  // part 1 missing; the fallback gives {0, 1, 2}
    const LabelFarness farness = [&](const std::vector<int>& l) {
        return l == rigid ? 0.9 : l == skeleton ? 0.5 : 0.2;
    };
    AutoOptions o;
    o.max_part_ratio = 2;
    std::vector<int> labels = skeleton;
    auto parts = fall_back_per_part(m, source, rigid, labels, o, farness);
    EXPECT_EQ(labels, skeleton);
    EXPECT_TRUE(parts.at("1").at("refused_fallback").get<bool>());
    EXPECT_EQ(parts.at("1").at("refused_because"),
              "the rigid result measures farther from the source's parts");
    o.fallback_needs_nearer_rigid = false;
    parts = fall_back_per_part(m, source, rigid, labels, o, farness);
    EXPECT_EQ(parts.at("1").at("method"), "nearest");
    EXPECT_EQ(labels, (std::vector<int>{0, 1, 2}));
}

TEST(SkeletonSecondOpinion, KeepsTheRealizationWhosePartAreasAndThicknessesAreNearestTheSources) {
    // The skeleton chain on both vertex numberings: the result is exactly one of the
    // realizations (source and target on canonical_order as set, both flipped, and with
    // cross_realizations the two mixed pairs), the one whose part area shares plus
    // thickness_weight x part thicknesses are nearest the source's, and the report says which
    // and every distance.
    const PosedPair pair = posed_pair();
    const fixtures::Shape& source_shape = pair.source_shape;
    const Mesh& source = pair.source;
    const Mesh& posed = pair.posed;
    const double default_matched = SkeletonTransferOptions{}.matched_weight;
    const double default_consensus = SkeletonTransferOptions{}.consensus_weight;
    auto run = [&](bool second_opinion, bool flipped, bool cross, double thickness_weight = 1.0,
                   double matched_weight = SkeletonTransferOptions{}.matched_weight,
                   double consensus_weight = SkeletonTransferOptions{}.consensus_weight) {
        TransferOptions o;
        o.method = "skeleton";
        o.border_snap.enabled = false;  // the realizations' labels as they are
        o.skeleton_transfer.second_opinion = second_opinion;
        o.skeleton_transfer.draws = 2;  // the two numberings (four draws: FourDrawsAdd... below)
        o.skeleton_transfer.consensus_weight = consensus_weight;
        o.skeleton_transfer.cross_realizations = cross;
        o.skeleton_transfer.thickness_weight = thickness_weight;
        o.skeleton_transfer.matched_weight = matched_weight;
        o.skeleton_transfer.vote_temperature = 0.0;  // the kept realization as it is (the vote: below)
        o.analysis.canonical_order = flipped != o.analysis.canonical_order;
        Report report;
        auto results = transfer_labels(source, source_shape.labels, {&posed}, o, Progress(), report);
        EXPECT_TRUE(results[0].ok) << results[0].error;
        return results[0];
    };
    const TargetResult first = run(false, false, false), second = run(false, true, false);
    const TargetResult both = run(true, false, false), four = run(true, false, true);
    const TargetResult areas = run(true, false, true, 0.0, 0.0, 0.0), thick = run(true, false, true, 10.0);
    const TargetResult matched = run(true, false, true, 1.0, 10.0);
    ASSERT_TRUE(first.ok && second.ok && both.ok && four.ok && areas.ok && thick.ok && matched.ok);
    EXPECT_FALSE(first.report.data().contains("skeleton_second_opinion"));
    const auto source_triangle_labels = triangle_labels_from_polygons(source, source_shape.labels.ids);
    const auto source_shares = part_area_shares(source, source_triangle_labels);
    auto distance_of = [&](const std::vector<int>& labels) {
        return share_distance(part_area_shares(posed, triangle_labels_from_polygons(posed, labels)),
                              source_shares);
    };
    const auto source_thickness =
        part_thickness_profile(source, triangle_thickness(source), source_triangle_labels);
    const auto posed_thickness = triangle_thickness(posed);
    auto thickness_of = [&](const std::vector<int>& labels) {
        return thickness_distance(
            source_thickness, source_shares,
            part_thickness_profile(posed, posed_thickness, triangle_labels_from_polygons(posed, labels)));
    };
    // The mixed realizations, by hand: the source analysed on one numbering, the target on the
    // other.
    TransferOptions defaults;
    auto mixed = [&](bool source_flipped) {
        auto analysis = [&](const Mesh& m, bool flipped) {
            AnalysisOptions a = defaults.analysis;
            a.canonical_order = flipped != a.canonical_order;
            Report r;
            return analyse_and_extract(m, a, defaults.skeleton, Progress(), r);
        };
        const AnalysedMesh s = analysis(source, source_flipped), t = analysis(posed, !source_flipped);
        const auto& tri = source_triangle_labels;
        const auto node_labels = majority_node_labels(s.skeleton, source, tri, NodeVertices::collapsed);
        Report r;
        return polygon_labels_from_triangles(
            posed, transfer_by_skeleton(source, s, tri, node_labels, posed, t, defaults.correspond,
                                        defaults.skeleton_transfer, Progress(), r));
    };
    const std::vector<std::vector<int>> realizations = {first.labels, second.labels, mixed(false),
                                                        mixed(true)};
    const std::vector<std::string> names = {"first", "second", "first source, second target",
                                            "second source, first target"};
    for (const TargetResult* r : {&both, &four, &areas, &thick, &matched}) {
        const auto& d = r->report.data().at("skeleton_second_opinion");
        const std::vector<double> distance = d.at("share_distance"), thickness = d.at("thickness_distance");
        const std::vector<double> shares = d.at("matched_share"), consensus = d.at("consensus");
        const size_t n = r == &both ? 2 : 4;
        const double weight = r == &areas ? 0.0 : r == &thick ? 10.0 : 1.0;
        const double matched_weight = r == &areas ? 0.0 : r == &matched ? 10.0 : default_matched;
        const double consensus_weight = r == &areas ? 0.0 : default_consensus;
        ASSERT_EQ(distance.size(), n);
        ASSERT_EQ(thickness.size(), n);
        ASSERT_EQ(shares.size(), n);
        ASSERT_EQ(consensus.size(), n);
        EXPECT_EQ(d.at("realizations").size(), n);
        auto judged = [&](size_t i) {
            return distance[i] + weight * thickness[i] - matched_weight * shares[i] +
                   consensus_weight * (1.0 - consensus[i]);
        };
        size_t best = 0;
        for (size_t i = 0; i < n; ++i) {
            EXPECT_NEAR(distance[i], distance_of(realizations[i]), 1e-9) << names[i];
            EXPECT_NEAR(thickness[i], thickness_of(realizations[i]), 1e-9) << names[i];
            EXPECT_GT(shares[i], 0.0) << names[i];
            EXPECT_LE(shares[i], 1.0) << names[i];
            if (judged(i) < judged(best)) best = i;
        }
        EXPECT_EQ(d.at("chosen"), names[best]);
        EXPECT_EQ(r->labels, realizations[best]);
        // How much of the area each realization labels as the kept one does.
        const std::vector<double> agreement = d.at("agreement");
        ASSERT_EQ(agreement.size(), n);
        for (size_t i = 0; i < n; ++i)
            EXPECT_NEAR(agreement[i],
                        label_agreement(posed, triangle_labels_from_polygons(posed, realizations[best]),
                                        triangle_labels_from_polygons(posed, realizations[i])),
                        1e-9)
                << names[i];
        EXPECT_DOUBLE_EQ(agreement[best], 1.0);
        // The stages' times count every realization.
        EXPECT_GT(r->report.seconds("transfer"), first.report.seconds("transfer") * 0.5 * n / 2);
        // `auto` would also score each realization: skeleton did not keep them as alternatives.
        EXPECT_TRUE(r->alternatives.empty());
    }
}

TEST(SkeletonSecondOpinion, DrawsArePairedWithinEachSpacing) {
    auto names = [](int draws, bool cross) {
        std::vector<std::string> out;
        for (const RealizationPairing& p : realization_pairings(draws, cross))
            out.push_back(std::to_string(p.source) + std::to_string(p.target) + " " + p.name);
        return out;
    };
    using V = std::vector<std::string>;
    EXPECT_EQ(names(1, true), (V{"00 first"}));
    EXPECT_EQ(names(2, false), (V{"00 first", "11 second"}));
    EXPECT_EQ(names(2, true), (V{"00 first", "11 second", "01 first source, second target",
                                 "10 second source, first target"}));
    EXPECT_EQ(names(3, true), (V{"00 first", "11 second", "01 first source, second target",
                                 "10 second source, first target", "22 third"}));
    EXPECT_EQ(names(4, true), (V{"00 first", "11 second", "01 first source, second target",
                                 "10 second source, first target", "22 third", "33 fourth",
                                 "23 third source, fourth target", "32 fourth source, third target"}));
    EXPECT_EQ(names(4, false), (V{"00 first", "11 second", "22 third", "33 fourth"}));
    EXPECT_EQ(realization_pairings(6, true).size(), 12u);
    EXPECT_THROW(realization_pairings(0, true), InputError);
    EXPECT_THROW(realization_pairings(7, true), InputError);
}

TEST(SkeletonSecondOpinion, FourDrawsAddBothNumberingsAtOneHopMore) {
    // skeleton_transfer.draws = 4: the realizations of two draws, then the same four with the
    // MSP traced one hop more widely spaced on both meshes (analysis.msp_skip_hops_offset + 1);
    // the kept one is the least judged of all eight. Two draws are the defaults' run.
    const PosedPair pair = posed_pair();
    auto run = [&](int draws, bool second_opinion = true, int offset = 0) {
        TransferOptions o;
        o.method = "skeleton";
        o.border_snap.enabled = false;  // the realizations' labels as they are
        o.skeleton_transfer.second_opinion = second_opinion;
        o.skeleton_transfer.draws = draws;
        o.analysis.msp_skip_hops_offset = offset;
        return transfer_posed(pair, o);
    };
    const TargetResult two = run(2), four = run(4), third = run(1, false, 1);
    const TargetResult first = run(1, false, 0);
    const auto& d2 = two.report.data().at("skeleton_second_opinion");
    const auto& d4 = four.report.data().at("skeleton_second_opinion");
    ASSERT_EQ(d2.at("realizations").size(), 4u);
    ASSERT_EQ(d4.at("realizations").size(), 8u);
    const std::vector<std::string> names = d4.at("realizations");
    EXPECT_EQ(names[4], "third");
    EXPECT_EQ(names[7], "fourth source, third target");
    const std::vector<double> sd = d4.at("share_distance"), td = d4.at("thickness_distance"),
                              ms = d4.at("matched_share");
    const std::vector<double> sd2 = d2.at("share_distance");
    for (size_t i = 0; i < 4; ++i) EXPECT_DOUBLE_EQ(sd[i], sd2[i]) << names[i];
    // The third draw is the target and the source analysed one hop more widely spaced: a
    // one-analysis run with that offset gives its labels and its part areas.
    EXPECT_FALSE(first.report.data().contains("skeleton_second_opinion"));
    const double third_distance = share_distance(
        part_area_shares(pair.posed, triangle_labels_from_polygons(pair.posed, third.labels)),
        part_area_shares(pair.source,
                         triangle_labels_from_polygons(pair.source, pair.source_shape.labels.ids)));
    EXPECT_NEAR(sd[4], third_distance, 1e-9);
    EXPECT_NE(third.report.counters().at("analysis.msp_traced_vertices"),
              first.report.counters().at("analysis.msp_traced_vertices"));
    const SkeletonTransferOptions so;
    const std::vector<double> consensus = d4.at("consensus");
    size_t best = 0;
    auto judged = [&](size_t i) {
        return sd[i] + so.thickness_weight * td[i] - so.matched_weight * ms[i] +
               so.consensus_weight * (1.0 - consensus[i]);
    };
    for (size_t i = 0; i < 8; ++i)
        if (judged(i) < judged(best)) best = i;
    EXPECT_EQ(d4.at("chosen"), names[best]);
    if (best == 4) EXPECT_EQ(four.labels, third.labels);
    // Too few or too many draws are refused with the option's name.
    for (int bad : {1, 7}) {
        TransferOptions o;
        o.method = "skeleton";
        o.skeleton_transfer.draws = bad;
        Report report;
        try {
            transfer_labels(pair.source, pair.source_shape.labels, {&pair.posed}, o, Progress(), report);
            ADD_FAILURE() << "draws " << bad << " accepted";
        } catch (const InputError& e) {
            EXPECT_NE(std::string(e.what()).find("skeleton_transfer.draws"), std::string::npos);
        }
    }
}

TEST(SkeletonSecondOpinion, WithPieceRepairTheReportListsEveryChangeAndItsGain) {
    // skeleton_transfer.repair_pieces: off, no record; on, a record of the kept realization whose
    // every change lowered the judged distance by at least min_gain; on with a min_gain no
    // change can reach, the labels of the run without it.
    const PosedPair pair = posed_pair();
    auto run = [&](bool repair, double min_gain) {
        TransferOptions o;
        o.method = "skeleton";
        o.skeleton_transfer.repair_pieces = repair;
        o.skeleton_transfer.pieces.min_gain = min_gain;
        o.skeleton_transfer.pieces.swaps = true;
        Report report;
        auto results =
            transfer_labels(pair.source, pair.source_shape.labels, {&pair.posed}, o, Progress(), report);
        EXPECT_TRUE(results[0].ok) << results[0].error;
        return results[0];
    };
    const TargetResult off = run(false, 0.02), on = run(true, 0.001), never = run(true, 1e9);
    EXPECT_FALSE(off.report.data().contains("piece_repair"));
    ASSERT_TRUE(on.report.data().contains("piece_repair"));
    for (const auto& change : on.report.data().at("piece_repair")) {
        EXPECT_LE(change.at("judged_after").get<double>(),
                  change.at("judged_before").get<double>() - 0.001);
        EXPECT_NE(change.at("from"), change.at("to"));
    }
    EXPECT_TRUE(never.report.data().at("piece_repair").empty());
    EXPECT_EQ(never.labels, off.labels);
    EXPECT_TRUE(on.report.seconds().count("piece_repair"));
}

TEST(SkeletonSecondOpinion, TheThicknessWeightDecidesBetweenAreasAndThicknesses) {
    const std::vector<RealizationScore> scores = {
        {true, 0.10, 0.50}, {true, 0.20, 0.10}, {false, 0.0, 0.0}, {true, 0.10, 0.50}};
    EXPECT_EQ(choose_realization(scores, {0.0}), 0);  // areas only; the first of equals
    EXPECT_EQ(choose_realization(scores, {1.0}), 1);  // 0.30 against 0.60
    EXPECT_EQ(choose_realization(scores, {0.2}), 0);  // 0.20 against 0.22
    EXPECT_EQ(choose_realization({{true, 0.3, 0.0}, {true, 0.3, 0.1}}, {0.0}), 0);
    EXPECT_EQ(choose_realization({{false, 0.0, 0.0}, {true, 0.9, 0.9}}, {1.0}), 1);  // failed ones never
    EXPECT_EQ(choose_realization({{false, 0.0, 0.0}}, {1.0}), -1);
    EXPECT_EQ(choose_realization({}, {1.0}), -1);
}

TEST(SkeletonSecondOpinion, TheConsensusKeepsALoneDrawFromWinningByAHair) {
    // Three realizations that agree with each other on 95 % of the area and a fourth that
    // agrees with them on 70 % and measures a little nearer the source (Chair 114 with four
    // draws: 0.285 against 0.287); a failed one (null agreements) counts for no one.
    using nlohmann::json;
    const std::vector<std::vector<json>> pairwise = {{1.0, 0.95, 0.95, 0.70, json()},
                                                     {0.95, 1.0, 0.95, 0.70, json()},
                                                     {0.95, 0.95, 1.0, 0.70, json()},
                                                     {0.70, 0.70, 0.70, 1.0, json()},
                                                     {json(), json(), json(), json(), json()}};
    const std::vector<double> consensus = realization_consensus(pairwise);
    ASSERT_EQ(consensus.size(), 5u);
    EXPECT_NEAR(consensus[0], (0.95 + 0.95 + 0.70) / 3, 1e-12);
    EXPECT_NEAR(consensus[3], 0.70, 1e-12);
    EXPECT_EQ(consensus[4], -1.0);
    EXPECT_EQ(realization_consensus({{1.0}}), std::vector<double>{-1.0});  // alone: unknown
    std::vector<RealizationScore> scores = {{true, 0.20, 0.09, 0.0},
                                            {true, 0.20, 0.087, 0.0},
                                            {true, 0.20, 0.088, 0.0},
                                            {true, 0.20, 0.085, 0.0},
                                            {false, 0.0, 0.0, 0.0}};
    for (size_t i = 0; i < scores.size(); ++i) scores[i].consensus = consensus[i];
    EXPECT_EQ(choose_realization(scores, {1.0, 0.3, 0.0}), 3);  // without it the lone one wins
    EXPECT_EQ(choose_realization(scores, {1.0, 0.3, 0.5}), 1);  // 0.287 + 0.045 against 0.285 + 0.15
    // far nearer the source, the lone one still wins
    scores[3].share_distance = 0.05;
    EXPECT_EQ(choose_realization(scores, {1.0, 0.3, 0.5}), 3);
    // an unknown consensus adds nothing
    EXPECT_EQ(choose_realization({{true, 0.30, 0.0, 0.0, -1.0}, {true, 0.30, 0.0, 0.0, 0.9}},
                                 {1.0, 0.3, 0.5}),
              0);
}

TEST(SkeletonSecondOpinion, RealizationsVoteWithWeightsThatFallWithHowFarBehindTheyMeasure) {
    // objectives (areas + thicknesses, no matched share, no consensus): 0.10 (kept), 0.12,
    // 0.30, failed, 0.10 + 1.0 (too far behind to count at 0.1)
    const std::vector<RealizationScore> scores = {
        {true, 0.10, 0.0}, {true, 0.12, 0.0}, {true, 0.30, 0.0}, {false, 0.0, 0.0}, {true, 1.10, 0.0}};
    const std::vector<Voter> voters = realization_voters(scores, 0, {1.0, 0.0, 0.0}, 0.1);
    ASSERT_EQ(voters.size(), 3u);
    EXPECT_EQ(voters[0].realization, 0);
    EXPECT_DOUBLE_EQ(voters[0].weight, 1.0);
    EXPECT_EQ(voters[1].realization, 1);
    EXPECT_NEAR(voters[1].weight, std::exp(-0.2), 1e-12);
    EXPECT_EQ(voters[2].realization, 2);
    EXPECT_NEAR(voters[2].weight, std::exp(-2.0), 1e-12);
    // the kept one need not be the first; one that measures better than the kept weighs 1
    const std::vector<Voter> from_second = realization_voters(scores, 1, {1.0, 0.0, 0.0}, 0.1);
    ASSERT_EQ(from_second.size(), 3u);
    EXPECT_EQ(from_second[0].realization, 1);
    EXPECT_DOUBLE_EQ(from_second[1].weight, 1.0);
    // temperature 0: only the kept one; no kept one: no voter
    EXPECT_EQ(realization_voters(scores, 0, {1.0, 0.0, 0.0}, 0.0).size(), 1u);
    EXPECT_TRUE(realization_voters(scores, -1, {1.0, 0.0, 0.0}, 0.1).empty());
    // vote_min_agreement: the one that agrees with the kept on 0.3 of the area does not vote,
    // the one at 0.6 does; 0 (the default) keeps both
    const std::vector<std::vector<nlohmann::json>> agreement = {{1.0, 0.3, 0.6, nullptr, 0.9}};
    const std::vector<Voter> gated = realization_voters(scores, 0, {1.0, 0.0, 0.0}, 0.1, agreement, 0.5);
    ASSERT_EQ(gated.size(), 2u);
    EXPECT_EQ(gated[1].realization, 2);
    EXPECT_EQ(realization_voters(scores, 0, {1.0, 0.0, 0.0}, 0.1, agreement, 0.0).size(), 3u);
    // The vote per triangle: two that agree outweigh the kept one only together.
    const std::vector<int> kept = {0, 0, 1, 2, -1}, a = {1, 0, 2, 2, 3}, b = {1, 0, 2, 1, 3};
    EXPECT_EQ(vote_labels({&kept, &a, &b}, {1.0, 0.6, 0.6}), (std::vector<int>{1, 0, 2, 2, 3}));
    EXPECT_EQ(vote_labels({&kept, &a, &b}, {1.0, 0.4, 0.4}), kept);
    // a tie goes to the kept one's label; -1 is a label like the others
    EXPECT_EQ(vote_labels({&kept, &a}, {1.0, 1.0}), kept);
    EXPECT_EQ(vote_labels({&a, &kept, &kept}, {1.0, 0.5, 0.5}), a);
    EXPECT_EQ(vote_labels({&kept}, {1.0}), kept);
    EXPECT_THROW(vote_labels({}, {}), InputError);
    EXPECT_THROW(vote_labels({&kept, &a}, {1.0}), InputError);
    const std::vector<int> shorter = {0, 1};
    EXPECT_THROW(vote_labels({&kept, &shorter}, {1.0, 1.0}), InputError);
    EXPECT_DOUBLE_EQ(SkeletonTransferOptions{}.vote_temperature, 0.15);
}

TEST(SkeletonSecondOpinion, TheVotedLabelsAreReportedAndTheTemperatureIsChecked) {
    // On a posed figure: with the vote, the result is the per-triangle weighted vote of the
    // realizations the report lists; auto's gates read the kept realization's part areas.
    const PosedPair pair = posed_pair();
    auto run = [&](double temperature) {
        return transfer_two_draws(pair, "skeleton", [&](TransferOptions& o) {
            o.skeleton_transfer.vote_temperature = temperature;
        });
    };
    const TargetResult off = run(0.0), hot = run(1e6);
    ASSERT_TRUE(off.ok && hot.ok);
    EXPECT_FALSE(off.report.data().at("skeleton_second_opinion").contains("voters"));
    const auto& d = hot.report.data().at("skeleton_second_opinion");
    ASSERT_TRUE(d.contains("voters"));
    const auto& voters = d.at("voters");
    ASSERT_EQ(voters.size(), 4u);  // every realization, at about weight 1 each
    EXPECT_EQ(voters[0].at("realization"), d.at("chosen"));
    EXPECT_DOUBLE_EQ(voters[0].at("weight").get<double>(), 1.0);
    for (const auto& v : voters) EXPECT_GT(v.at("weight").get<double>(), 0.999);
    // the same choice either way; the kept realization's labels are what the vote started from
    EXPECT_EQ(d.at("chosen"), off.report.data().at("skeleton_second_opinion").at("chosen"));
    const double agreement = d.at("vote_agreement_with_chosen").get<double>();
    const auto posed_tri = [&](const std::vector<int>& l) {
        return triangle_labels_from_polygons(pair.posed, l);
    };
    EXPECT_NEAR(agreement, label_agreement(pair.posed, posed_tri(hot.labels), posed_tri(off.labels)),
                1e-9);
    EXPECT_GT(agreement, 0.5);
    EXPECT_LT(agreement, 0.99);  // four realizations that differ: the vote moved triangles (0.91)
    // auto's gates read the kept realization's part areas, not the vote's
    TransferOptions o;
    o.method = "auto";
    o.skeleton_transfer.draws = 2;
    o.border_snap.enabled = false;
    o.skeleton_transfer.vote_temperature = 1e6;
    const TargetResult automatic = transfer_posed(pair, o);
    ASSERT_TRUE(automatic.ok);
    EXPECT_EQ(automatic.alternatives.at("skeleton"), hot.labels);
    const auto source_shares = part_area_shares(
        pair.source, triangle_labels_from_polygons(pair.source, pair.source_shape.labels.ids));
    const auto& kept_record = automatic.report.data().at("skeleton_second_opinion");
    const std::vector<std::string> names = kept_record.at("realizations");
    const size_t kept = std::find(names.begin(), names.end(), kept_record.at("chosen")) - names.begin();
    ASSERT_LT(kept, names.size());
    const double kept_share = kept_record.at("share_distance")[kept];
    EXPECT_DOUBLE_EQ(automatic.report.data().at("auto").at("skeleton").at("share_distance").get<double>(),
                     kept_share);
    EXPECT_NE(share_distance(part_area_shares(pair.posed, posed_tri(hot.labels)), source_shares),
              kept_share);
    expect_refused(pair, {-0.1, std::numeric_limits<double>::infinity()}, "vote_temperature",
                   [](TransferOptions& o, double v) { o.skeleton_transfer.vote_temperature = v; });
}

TEST(SkeletonSecondOpinion, TheLayoutDistanceCountsInTheChoiceAndInTheVote) {
    // nearer part areas (0.10 against 0.15) but a layout unlike the source's (0.6 against 0)
    std::vector<RealizationScore> scores = {{true, 0.10, 0.0}, {true, 0.15, 0.0}};
    scores[0].layout_distance = 0.6;
    EXPECT_EQ(choose_realization(scores, {1.0, 0.0, 0.0, 0.0}), 0);
    EXPECT_EQ(choose_realization(scores, {1.0, 0.0, 0.0, 0.5}), 1);  // 0.40 against 0.15
    EXPECT_NEAR(realization_objective(scores[0], {1.0, 0.0, 0.0, 0.5}), 0.40, 1e-12);
    const std::vector<Voter> voters = realization_voters(scores, 1, {1.0, 0.0, 0.0, 0.5}, 0.5);
    ASSERT_EQ(voters.size(), 2u);
    EXPECT_NEAR(voters[1].weight, std::exp(-0.25 / 0.5), 1e-12);
    EXPECT_DOUBLE_EQ(SkeletonTransferOptions{}.layout_weight, 0.0);
    scores[0].layout_distance = -1.0;  // not measured: adds nothing
    EXPECT_EQ(choose_realization(scores, {1.0, 0.0, 0.0, 0.5}), 0);
}

TEST(SkeletonSecondOpinion, EachRealizationsLayoutDistanceIsRecordedAndChecked) {
    // On a posed figure: the record's layout distance of every realization is that of its
    // labels against the source's; with a large weight the one of the least is kept; off, none
    // is measured.
    const PosedPair pair = posed_pair();
    auto run = [&](double weight) {
        return transfer_two_draws(pair, "auto", [&](TransferOptions& o) {
            o.skeleton_transfer.layout_weight = weight;
        });
    };
    const TargetResult result = run(100.0);
    ASSERT_TRUE(result.ok);
    const auto& d = result.report.data().at("skeleton_second_opinion");
    const std::vector<std::string> names = d.at("realizations");
    const auto source_tri =
        triangle_labels_from_polygons(pair.source, pair.source_shape.labels.ids);
    const LayoutProfile source =
        part_layout(pair.source, build_mesh_edges(pair.source), source_tri);
    const AreaShares shares = part_area_shares(pair.source, source_tri);
    const MeshEdges edges = build_mesh_edges(pair.posed);
    double least = 1e9;
    std::string least_name;
    ASSERT_EQ(names.size(), 4u);
    for (size_t i = 0; i < names.size(); ++i) {
        const auto& labels = result.alternatives.at("skeleton realization: " + names[i]);
        const auto target_tri = triangle_labels_from_polygons(pair.posed, labels);
        const double expected =
            layout_distance(source, shares, part_layout(pair.posed, edges, target_tri));
        EXPECT_NEAR(d.at("layout_distance")[i].get<double>(), expected, 1e-9) << names[i];
        EXPECT_GE(expected, 0.0);
        EXPECT_LE(expected, 2.0);
        if (expected < least - 1e-12) least = expected, least_name = names[i];
    }
    EXPECT_EQ(d.at("chosen"), least_name);
    // off (the default): not measured, null in the record
    const TargetResult off = run(0.0);
    ASSERT_TRUE(off.ok);
    for (const auto& v : off.report.data().at("skeleton_second_opinion").at("layout_distance"))
        EXPECT_TRUE(v.is_null());
    expect_refused(pair, {-0.5, std::numeric_limits<double>::infinity()}, "layout_weight",
                   [](TransferOptions& o, double v) { o.skeleton_transfer.layout_weight = v; });
}

TEST(SkeletonSecondOpinion, TheAnchoredResidualCountsInTheChoice) {
    // nearer part areas (0.10 against 0.15) but carried farther from the source (0.2 against 0)
    std::vector<RealizationScore> scores = {{true, 0.10, 0.0}, {true, 0.15, 0.0}};
    scores[0].anchored_residual = 0.2;
    scores[1].anchored_residual = 0.0;
    RealizationWeights weights{1.0, 0.0, 0.0, 0.0, 0.0};
    EXPECT_EQ(choose_realization(scores, weights), 0);
    weights.residual = 0.5;
    EXPECT_EQ(choose_realization(scores, weights), 1);  // 0.20 against 0.15
    EXPECT_NEAR(realization_objective(scores[0], weights), 0.20, 1e-12);
    scores[0].anchored_residual = -1.0;  // unknown: adds nothing
    EXPECT_EQ(choose_realization(scores, weights), 0);
    EXPECT_DOUBLE_EQ(anchored_residual_of({{"anchored_residual", 0.25}}), 0.25);
    EXPECT_DOUBLE_EQ(anchored_residual_of({{"anchored_residual", nullptr}}), -1.0);
    EXPECT_DOUBLE_EQ(anchored_residual_of(nlohmann::json::object()), -1.0);
}

TEST(SkeletonSecondOpinion, EachRealizationsResidualIsRecordedAndALargeWeightKeepsTheLeast) {
    const PosedPair pair = posed_pair();
    auto run = [&](double weight) {
        return transfer_two_draws(pair, "skeleton", [&](TransferOptions& o) {
            o.skeleton_transfer.residual_weight = weight;
        });
    };
    const TargetResult result = run(1e3);
    ASSERT_TRUE(result.ok);
    const auto& d = result.report.data().at("skeleton_second_opinion");
    const std::vector<std::string> names = d.at("realizations");
    ASSERT_EQ(names.size(), 4u);
    ASSERT_EQ(d.at("anchored_residual").size(), names.size());
    double least = 1e9;
    std::string least_name;
    for (size_t i = 0; i < names.size(); ++i) {
        const double r = d.at("anchored_residual")[i].get<double>();
        EXPECT_GT(r, 0.0) << names[i];
        if (r < least - 1e-12) least = r, least_name = names[i];
    }
    EXPECT_EQ(d.at("chosen"), least_name);
    EXPECT_DOUBLE_EQ(result.report.data().at("skeleton_transfer").at("anchored_residual").get<double>(),
                     least);
    expect_refused(pair, {-0.5, std::numeric_limits<double>::infinity()}, "residual_weight",
                   [](TransferOptions& o, double v) { o.skeleton_transfer.residual_weight = v; });
}

TEST(SkeletonSecondOpinion, TheForeignBorderShareCountsInTheChoiceAndIsRecorded) {
    // nearer part areas (0.10 against 0.15) but 40% of the borders between parts that do not
    // touch on the source: with foreign_weight 0.5, 0.30 against 0.15
    std::vector<RealizationScore> scores = {{true, 0.10, 0.0}, {true, 0.15, 0.0}};
    scores[0].foreign_border = 0.4;
    RealizationWeights weights;
    EXPECT_EQ(choose_realization(scores, weights), 0);
    weights.foreign = 0.5;
    EXPECT_EQ(choose_realization(scores, weights), 1);
    EXPECT_NEAR(realization_objective(scores[0], weights), 0.30, 1e-12);
    scores[0].foreign_border = -1.0;  // not measured: adds nothing
    EXPECT_EQ(choose_realization(scores, weights), 0);
    EXPECT_DOUBLE_EQ(SkeletonTransferOptions{}.foreign_weight, 0.0);
    // On a posed figure every realization's share is recorded (in [0, 1]) when it is weighed,
    // null when it is not.
    const PosedPair pair = posed_pair();
    for (const double weight : {0.0, 1.0}) {
        const TargetResult result = transfer_two_draws(pair, "skeleton", [&](TransferOptions& o) {
            o.skeleton_transfer.foreign_weight = weight;
        });
        ASSERT_TRUE(result.ok) << result.error;
        const auto& d = result.report.data().at("skeleton_second_opinion");
        ASSERT_EQ(d.at("foreign_border").size(), d.at("realizations").size());
        for (const auto& f : d.at("foreign_border")) {
            if (weight == 0.0) {
                EXPECT_TRUE(f.is_null());
            } else {
                ASSERT_TRUE(f.is_number());
                EXPECT_TRUE(f.get<double>() >= 0.0 && f.get<double>() <= 1.0) << f;
            }
        }
    }
    expect_refused(pair, {-0.5, std::numeric_limits<double>::infinity()}, "foreign_weight",
                   [](TransferOptions& o, double v) { o.skeleton_transfer.foreign_weight = v; });
}

TEST(SkeletonSecondOpinion, AutoReadsTheBestExplainedVotersMatchedShare) {
    // With the vote, auto's rules read the largest matched share among the voting realizations
    // (auto.matched_by_voters); the kept one's is recorded beside it. Off: the kept one's.
    const PosedPair pair = posed_pair();
    for (const bool by_voters : {true, false}) {
        const TargetResult r = auto_every_realization_voting(pair, [&](TransferOptions& o) {
            o.auto_method.matched_by_voters = by_voters;
            o.auto_method.matched_by_ownership = false;  // the shares read below: matched_share
        });
        ASSERT_TRUE(r.ok);
        const auto& so = r.report.data().at("skeleton_second_opinion");
        const std::vector<std::string> names = so.at("realizations");
        double kept = -1, best = -1;
        for (const auto& v : so.at("voters")) {
            const size_t i =
                std::find(names.begin(), names.end(), v.at("realization")) - names.begin();
            ASSERT_LT(i, names.size());
            const double m = so.at("matched_share")[i].get<double>();
            best = std::max(best, m);
            if (v.at("realization") == so.at("chosen")) kept = m;
        }
        ASSERT_GE(kept, 0.0);
        EXPECT_GT(best, kept + 0.01);  // 0.79 against 0.75 here: the two readings differ
        const auto& skel = r.report.data().at("auto").at("skeleton");
        EXPECT_NEAR(skel.at("kept_matched_share").get<double>(), kept, 1e-12);
        EXPECT_NEAR(skel.at("matched_share").get<double>(), by_voters ? best : kept, 1e-12);
    }
    EXPECT_TRUE(AutoOptions{}.matched_by_voters);
}

TEST(SkeletonSecondOpinion, AutoCountsMatchedNodesByOwnershipWhenAsked) {
    // auto.matched_by_ownership: a target node counts as matched when its source node owns a
    // labelled vertex (link nodes that nothing collapsed into count too); the rules read the
    // voters' largest such share. Off: only source nodes with labelled collapsed vertices count.
    const PosedPair pair = posed_pair();
    for (const bool by_ownership : {true, false}) {
        const TargetResult r = auto_every_realization_voting(
            pair, [&](TransferOptions& o) { o.auto_method.matched_by_ownership = by_ownership; });
        ASSERT_TRUE(r.ok);
        const auto& so = r.report.data().at("skeleton_second_opinion");
        double nodes = -1, owned = -1;
        for (size_t i = 0; i < so.at("realizations").size(); ++i) {
            const double n = so.at("matched_share")[i].get<double>();
            const double o = so.at("matched_owned_share")[i].get<double>();
            EXPECT_GE(o, n - 1e-12);  // here every node that collapsed a labelled vertex owns one
            EXPECT_LE(o, 1.0);
            nodes = std::max(nodes, n);
            owned = std::max(owned, o);
        }
        EXPECT_GT(owned, nodes + 0.05);  // the two countings differ here
        EXPECT_NEAR(r.report.data().at("auto").at("skeleton").at("matched_share").get<double>(),
                    by_ownership ? owned : nodes, 1e-12);
    }
    EXPECT_TRUE(AutoOptions{}.matched_by_ownership);
    const nlohmann::json st = {{"target_nodes", 10}, {"target_nodes_matched", 4},
                               {"target_nodes_matched_owned", 9}};
    EXPECT_DOUBLE_EQ(matched_share_of(st), 0.4);
    EXPECT_DOUBLE_EQ(matched_share_of(st, true), 0.9);
    EXPECT_DOUBLE_EQ(matched_share_of({{"target_nodes", 0}}, true), -1.0);
}

TEST(SkeletonSecondOpinion, TheMatchedShareTellsApartRealizationsWhosePartsMeasureAlike) {
    // judged distances 0.30 and 0.32; the second matched 90 % of the target's nodes, the first 40 %
    const std::vector<RealizationScore> scores = {{true, 0.20, 0.10, 0.4}, {true, 0.22, 0.10, 0.9}};
    EXPECT_EQ(choose_realization(scores, {1.0, 0.0}), 0);   // judged distance only
    EXPECT_EQ(choose_realization(scores, {1.0, 0.3}), 1);   // 0.30 - 0.12 against 0.32 - 0.27
    EXPECT_EQ(choose_realization(scores, {1.0, 0.03}), 0);  // 0.288 against 0.293: the parts decide
    // far apart in their parts, the matched share does not overrule them
    EXPECT_EQ(choose_realization({{true, 0.10, 0.05, 0.3}, {true, 0.40, 0.30, 1.0}}, {1.0, 0.3}), 0);
    // an unknown share (-1) counts as none matched, a failed realization never counts
    EXPECT_EQ(choose_realization({{true, 0.30, 0.0, -1.0}, {true, 0.31, 0.0, 0.2}}, {1.0, 0.3}), 1);
    EXPECT_EQ(choose_realization({{false, 0.0, 0.0, 1.0}, {true, 0.9, 0.9, 0.0}}, {1.0, 0.3}), 1);
    // the default in the options
    EXPECT_DOUBLE_EQ(SkeletonTransferOptions{}.matched_weight, 0.3);
}

TEST(AutoMethod, AFailedRealizationIsRecordedAsNullAndWarnedAbout) {
    // Four realizations, the third failed; the second is kept.
    const nlohmann::json matched = {{"target_nodes", 20}, {"target_nodes_matched", 15},
                                    {"log10_leaf_cost", -12.5}};
    const nlohmann::json no_nodes = {{"target_nodes", 0}};
    std::vector<RealizationRecord> runs = {
        {"first", "", {true, 0.2, 0.1, matched_share_of(matched)}, &matched},
        {"second", "", {true, 0.1, 0.05, matched_share_of(no_nodes)}, &no_nodes},
        {"first source, second target", "no skeleton node pair below t_in",
         {false, 1.0, 0.0, matched_share_of(matched)}, &matched},
        {"second source, first target", "", {true, 0.3, 0.2}, nullptr}};
    ASSERT_EQ(choose_realization({runs[0].score, runs[1].score, runs[2].score, runs[3].score}, {1.0}), 1);
    const nlohmann::json null;
    std::vector<std::vector<nlohmann::json>> pairwise = {{1.0, 0.8, null, 0.5},
                                                         {0.8, 1.0, null, 0.6},
                                                         {null, null, null, null},
                                                         {0.5, 0.6, null, 1.0}};
    Report report;
    const nlohmann::json r = second_opinion_record(runs, 1, pairwise, report);
    EXPECT_EQ(r.at("chosen"), "second");
    EXPECT_EQ(r.at("realizations").size(), 4u);
    EXPECT_EQ(r.at("agreement"), nlohmann::json(pairwise[1]));
    EXPECT_EQ(r.at("pairwise_agreement").size(), 4u);
    EXPECT_DOUBLE_EQ(r.at("share_distance")[0].get<double>(), 0.2);
    EXPECT_DOUBLE_EQ(r.at("thickness_distance")[1].get<double>(), 0.05);
    EXPECT_TRUE(r.at("share_distance")[2].is_null());
    EXPECT_TRUE(r.at("thickness_distance")[2].is_null());
    EXPECT_DOUBLE_EQ(r.at("matched_share")[0].get<double>(), 0.75);
    EXPECT_TRUE(r.at("matched_share")[1].is_null());  // no nodes
    EXPECT_TRUE(r.at("matched_share")[2].is_null());  // failed: its record is not read
    EXPECT_TRUE(r.at("matched_share")[3].is_null());  // no record
    EXPECT_DOUBLE_EQ(r.at("log10_leaf_cost")[0].get<double>(), -12.5);
    EXPECT_TRUE(r.at("log10_leaf_cost")[1].is_null());
    ASSERT_TRUE(report.has("skeleton_realization_failed"));
    int failed = 0;
    for (const Warning& w : report.warnings())
        if (w.code == "skeleton_realization_failed") {
            ++failed;
            EXPECT_NE(w.message.find("'first source, second target'"), std::string::npos) << w.message;
            EXPECT_NE(w.message.find("no skeleton node pair below t_in"), std::string::npos) << w.message;
        }
    EXPECT_EQ(failed, 1);

    // None failed: no warning; all failed: nothing to keep (the pipeline rethrows the first error).
    Report quiet;
    second_opinion_record({runs[0], runs[1]}, 0, {{1.0, 0.8}, {0.8, 1.0}}, quiet);
    EXPECT_FALSE(quiet.has("skeleton_realization_failed"));
    EXPECT_EQ(choose_realization({runs[2].score, runs[2].score}, {1.0}), -1);
}

TEST(BorderSnap, OnlyBordersTheSourceKeepsUnderSnappingAreSnappedOnTheTargets) {
    // The generated figure's parts do not all end at creases: snapping its own labels moves some
    // borders, and with a tolerance of 5 % those pairs are left alone on the targets. So on a
    // copy of the source the skeleton result moves less with that tolerance than with every pair
    // snapped (tolerance 1, the default since stop 36), against the same chain unsnapped.
    const PosedPair pair = posed_pair();
    auto onto_itself = [&](bool enabled, double tolerance, Report& report) {
        TransferOptions o;
        o.method = "skeleton";
        o.skeleton_transfer.draws = 2;
        o.border_snap.enabled = enabled;
        o.border_snap.source_tolerance = tolerance;
        const auto results = transfer_labels(pair.source, pair.source_shape.labels, {&pair.source},
                                             o, Progress(), report);
        EXPECT_TRUE(results[0].ok) << results[0].error;
        return triangle_labels_from_polygons(pair.source, results[0].labels);
    };
    const double gate = 0.05;
    EXPECT_GE(BorderSnapOptions{}.source_tolerance, 1.0);  // the default: every pair
    Report off_report, gated, every;
    const std::vector<int> off = onto_itself(false, 0.0, off_report);
    const double gated_agreement =
        label_agreement(pair.source, onto_itself(true, gate, gated), off);
    const double every_agreement = label_agreement(pair.source, onto_itself(true, 1.0, every), off);
    EXPECT_GT(gated_agreement, every_agreement + 0.005) << gated_agreement << " " << every_agreement;
    EXPECT_FALSE(off_report.data().contains("border_snap_source"));
    const auto& record = gated.data().at("border_snap_source");
    EXPECT_FALSE(record.empty());
    int snapped = 0;
    for (const auto& [pair_name, entry] : record.items()) {
        EXPECT_NE(pair_name.find(" / "), std::string::npos);
        const bool kept = entry.at("snapped");
        EXPECT_EQ(kept, entry.at("moved_share").get<double>() <= gate);
        snapped += kept;
    }
    EXPECT_EQ(gated.counter("border_snap.source_pairs_snapped"), snapped);
    EXPECT_LT(snapped, gated.counter("border_snap.source_pairs"));
    EXPECT_EQ(every.counter("border_snap.source_pairs_snapped"),
              every.counter("border_snap.source_pairs"));
    expect_refused(pair, {-0.1, std::numeric_limits<double>::quiet_NaN()}, "source_tolerance",
                   [](TransferOptions& o, double v) { o.border_snap.source_tolerance = v; });
    expect_refused(pair, {0.0, -1.0}, "border_snap.band",
                   [](TransferOptions& o, double v) { o.border_snap.band = v; });
}

// With analysis.geometric_draws every realization's analysis runs on a numbering that follows
// the geometry (canonical starts 0 and 2), so the skeleton method gives a renumbered target the
// same parts: the correspondence is the same pair for pair, and only the transfer's later stages
// (snakes, cut, snapping), which work in the target's own order, may move a border by a
// triangle. In the file's order (the default) the odd draws follow the numbering.
TEST(SkeletonSecondOpinion, GeometricDrawsGiveARenumberedTargetTheSameParts) {
    const PosedPair pair = posed_pair();
    const test::Renumbered r = test::renumbered(pair.posed, 1031);
    // Triangle of the renumbered mesh -> triangle of the posed one, by their vertices.
    std::map<std::array<int, 3>, int> by_corners;
    for (int t = 0; t < pair.posed.triangle_count(); ++t) {
        std::array<int, 3> k = pair.posed.triangles[t];
        std::sort(k.begin(), k.end());
        by_corners[k] = t;
    }
    std::vector<int> original_triangle(r.mesh.triangle_count(), -1);
    for (int t = 0; t < r.mesh.triangle_count(); ++t) {
        std::array<int, 3> k;
        for (int c = 0; c < 3; ++c) k[c] = r.original[r.mesh.triangles[t][c]];
        std::sort(k.begin(), k.end());
        const auto it = by_corners.find(k);
        ASSERT_NE(it, by_corners.end());
        original_triangle[t] = it->second;
    }
    auto agreement = [&](bool geometric) {  // area share of the same part
        TransferOptions o;
        o.method = "skeleton";
        o.analysis.geometric_draws = geometric;
        Report report;
        auto results = transfer_labels(pair.source, pair.source_shape.labels,
                                       {&pair.posed, &r.mesh}, o, Progress(), report);
        EXPECT_TRUE(results[0].ok && results[1].ok);
        const std::vector<int> a = triangle_labels_from_polygons(pair.posed, results[0].labels);
        const std::vector<int> b = triangle_labels_from_polygons(r.mesh, results[1].labels);
        double same = 0.0, total = 0.0;
        for (int t = 0; t < r.mesh.triangle_count(); ++t) {
            const double area = triangle_area(r.mesh, t);
            same += area * (b[t] == a[original_triangle[t]]);
            total += area;
        }
        return same / total;
    };
    // Measured: 1.0 with the option, 0.967 in the file's order (not asserted: that one is luck).
    EXPECT_GE(agreement(true), 0.99);
}
