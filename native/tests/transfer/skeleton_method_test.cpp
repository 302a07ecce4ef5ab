#include "fixtures/shapes.h"

#include "segtransfer/core/errors.h"
#include "segtransfer/core/options.h"
#include "segtransfer/correspond/correspond.h"
#include "segtransfer/eval/metrics.h"
#include "segtransfer/mesh/intake.h"
#include "segtransfer/transfer/skeleton_method.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <utility>
#include <vector>

using namespace segtransfer;

namespace {

struct Side {
    fixtures::Shape shape;
    Mesh mesh;
    AnalysedMesh analysed;
    std::vector<int> triangle_labels;
    std::vector<int> node_labels;
};

Side prepare(const fixtures::ShapeParams& params, const AnalysisOptions& analysis = {}) {
    Side s;
    s.shape = fixtures::make_shape(params);
    s.mesh = fixtures::to_mesh(s.shape);
    Report report;
    s.analysed = analyse_and_extract(s.mesh, analysis, SkeletonOptions{}, Progress(), report);
    s.triangle_labels = triangle_labels_from_polygons(s.mesh, s.shape.labels.ids);
    s.node_labels = majority_node_labels(s.analysed.skeleton, s.mesh, s.triangle_labels,
                                         NodeVertices::collapsed);
    return s;
}

fixtures::ShapeParams figure(int faces, uint32_t seed = 0, double pose = 0.0) {
    fixtures::ShapeParams p;
    p.target_faces = faces;
    p.seed = seed;
    p.pose = pose;
    return p;
}

//! The chapter-5 refinement (refine_boundaries, off by default) places boundaries at MSP
//! gradient maxima and along the MSP's cutting regions; it is checked on the MSP traced at every
//! vertex, as the thesis computes it. With the default spacing (a quarter of the vertices traced
//! on these 4k-vertex figures, the rest averaged) the self-transfer below reaches 0.965, not 0.99
//! (docs/stages/transfer.md, "Assembled method: measured").
AnalysisOptions every_vertex_traced() {
    AnalysisOptions o;
    o.msp_skip_hops = 0;
    return o;
}

double accuracy(const Side& target, const std::vector<int>& triangle_labels) {
    Labels candidate{polygon_labels_from_triangles(target.mesh, triangle_labels), target.shape.labels.names};
    return label_accuracy(target.mesh, candidate, target.shape.labels);
}

std::vector<int> transfer(const Side& s, const Side& t, const SkeletonTransferOptions& o, Report& report) {
    return transfer_by_skeleton(s.mesh, s.analysed, s.triangle_labels, s.node_labels, t.mesh,
                                t.analysed, CorrespondOptions{}, o, Progress(), report);
}

}  // namespace

TEST(SkeletonMethod, TransferOfAFigureOntoItselfReturnsItsOwnLabels) {
    const Side s = prepare(figure(8000), every_vertex_traced());
    SkeletonTransferOptions o;
    o.refine_boundaries = true;
    o.anchored_labels = false;
    Report report;
    const auto labels = transfer(s, s, o, report);
    EXPECT_GE(accuracy(s, labels), 0.99) << report.to_json().dump();
    // Node-owner labels alone do not get there (the test would pass without the refinement).
    SkeletonTransferOptions off;
    off.refine_boundaries = false;
    off.anchored_labels = false;
    Report r_off;
    EXPECT_LT(accuracy(s, transfer(s, s, off, r_off)), 0.97);
    // The refinement ran: most boundaries were carried over.
    EXPECT_TRUE(report.data()["skeleton_transfer"]["refined"].get<bool>());
    EXPECT_GE(report.counter("skeleton_transfer.boundaries_transferred"),
              0.7 * report.counter("skeleton_transfer.boundaries"));
}

TEST(SkeletonMethod, RefinedBoundariesBeatNodeOwnerLabelsOnPosedFigures) {
    // On these generated figures the MSP-gradient maxima of 5.3 do not correspond between poses
    // (the ratio inference moves boundaries off), so the refinement is checked with the plain
    // link ratio (docs/stages/transfer.md, "Assembled method: measured").
    const Side s = prepare(figure(8000), every_vertex_traced());
    for (const auto& [seed, pose] : std::vector<std::pair<uint32_t, double>>{{3, 0.5}, {1, 0.3}}) {
        const Side t = prepare(figure(8000, seed, pose), every_vertex_traced());
        SkeletonTransferOptions on, off;
        on.refine_boundaries = true;
        on.volumetric_ratio = false;
        on.anchored_labels = off.anchored_labels = false;
        off.refine_boundaries = false;
        Report r_on, r_off;
        const double a_on = accuracy(t, transfer(s, t, on, r_on));
        const double a_off = accuracy(t, transfer(s, t, off, r_off));
        EXPECT_FALSE(r_off.data()["skeleton_transfer"]["refined"].get<bool>());
        EXPECT_GT(a_on, a_off + 0.01) << "seed " << seed << ": refined " << a_on << " node-owner " << a_off;
    }
}

TEST(SkeletonMethod, ASourcePartMissingOnTheTargetIsListedAndTheRestCompletes) {
    const Side s = prepare(figure(6000));
    fixtures::ShapeParams p = figure(6000, 1);
    p.tail = false;
    const Side t = prepare(p);
    const auto& names = s.shape.labels.names;
    const int tail = static_cast<int>(std::find(names.begin(), names.end(), "tail") - names.begin());
    ASSERT_LT(tail, static_cast<int>(names.size()));
    Report report;
    const auto labels = transfer(s, t, SkeletonTransferOptions{}, report);
    ASSERT_EQ(static_cast<int>(labels.size()), t.mesh.triangle_count());
    const auto missing = report.data()["skeleton_transfer"]["source_parts_without_counterpart"];
    EXPECT_NE(std::find(missing.begin(), missing.end(), tail), missing.end()) << missing.dump();
    EXPECT_TRUE(report.has("skeleton_part_missing"));
    EXPECT_EQ(std::count(labels.begin(), labels.end(), tail), 0);
    // Every boundary is accounted for: transferred, or skipped with a reason.
    for (const auto& b : report.data()["skeleton_transfer"]["boundaries"])
        if (!b["transferred"].get<bool>()) EXPECT_FALSE(b["reason"].get<std::string>().empty());
}

TEST(SkeletonMethod, WithoutTheSourceTriangleLabelsTheNodeOwnerLabelsAreUsedAndReported) {
    const Side s = prepare(figure(4000));
    Report report;
    SkeletonTransferOptions options;
    options.refine_boundaries = true;  // asked for, but impossible without the labels
    const auto labels = transfer_by_skeleton(s.mesh, s.analysed, s.node_labels, s.mesh, s.analysed,
                                             CorrespondOptions{}, options, Progress(), report);
    EXPECT_TRUE(report.has("skeleton_refine_needs_labels"));
    EXPECT_FALSE(report.data()["skeleton_transfer"]["refined"].get<bool>());
    EXPECT_GT(accuracy(s, labels), 0.8);
}

TEST(SkeletonMethod, ABadHomeShareIsAnInputError) {
    const Side s = prepare(figure(2000));
    SkeletonTransferOptions o;
    o.home_share = 1.5;
    Report report;
    EXPECT_THROW(transfer(s, s, o, report), InputError);
}

TEST(AnchoredLabels, TransferOfAFigureOntoItselfReturnsItsOwnLabelsWithNoResidual) {
    const Side s = prepare(figure(8000));
    SkeletonTransferOptions o;
    o.anchored_labels = true;
    Report report;
    const auto labels = transfer(s, s, o, report);
    EXPECT_GE(accuracy(s, labels), 0.99);
    // Every vertex lands on itself: no distance to the source surface.
    EXPECT_LT(report.data()["skeleton_transfer"]["anchored_residual"].get<double>(), 1e-3);
    EXPECT_GT(report.counter("anchored.carried"), 0.9 * s.mesh.vertex_count());
}

TEST(AnchoredLabels, BeatNodeOwnerLabelsOnPosedFigures) {
    const Side s = prepare(figure(8000), every_vertex_traced());
    for (const auto& [seed, pose] : std::vector<std::pair<uint32_t, double>>{{3, 0.5}, {1, 0.3}}) {
        const Side t = prepare(figure(8000, seed, pose), every_vertex_traced());
        SkeletonTransferOptions on, off;
        on.anchored_labels = true;
        off.anchored_labels = false;
        Report r_on, r_off;
        const double a_on = accuracy(t, transfer(s, t, on, r_on));
        const double a_off = accuracy(t, transfer(s, t, off, r_off));
        EXPECT_GT(a_on, a_off + 0.01) << "seed " << seed << ": anchored " << a_on << " node-owner " << a_off;
        EXPECT_FALSE(r_off.data()["skeleton_transfer"].contains("anchored_residual"));
    }
}

TEST(AnchoredLabels, AWrongCorrespondenceLeavesALargeResidual) {
    const Side s = prepare(figure(6000));
    const Side t = prepare(figure(6000, 2, 0.4));
    Report report;
    const Correspondence right = match_skeletons(s.analysed.skeleton, s.analysed.functions,
                                                 t.analysed.skeleton, t.analysed.functions,
                                                 CorrespondOptions{}, Progress(), report);
    // The same matched target nodes, each paired with the source node of another one.
    Correspondence wrong = right;
    std::vector<int> matched;
    for (int n = 0; n < t.analysed.skeleton.node_count(); ++n)
        if (right.target_node_match[n] >= 0) matched.push_back(n);
    ASSERT_GT(matched.size(), 10u);
    for (size_t i = 0; i < matched.size(); ++i)
        wrong.target_node_match[matched[i]] =
            right.target_node_match[matched[(i + matched.size() / 2) % matched.size()]];
    auto residual = [&](const Correspondence& c) {
        return anchored_labels(s.mesh, s.analysed.functions.topology, s.analysed.skeleton,
                               s.triangle_labels, t.mesh, t.analysed.skeleton, c,
                               AnchoredOptions{}, report)
            .residual;
    };
    const double r_right = residual(right), r_wrong = residual(wrong);
    EXPECT_LT(r_right, 0.1);
    EXPECT_GT(r_wrong, 2.0 * r_right) << "right " << r_right << " wrong " << r_wrong;
}

TEST(AnchoredLabels, NearlyCollinearFitsWidenOnlyWhenAsked) {
    // The figure's limbs are straight: a fit of 2 hops on a limb has its nodes on a line.
    const Side s = prepare(figure(6000));
    const Side t = prepare(figure(6000, 3, 0.5));
    for (const double spread : {0.0, 0.5}) {
        SkeletonTransferOptions o;
        o.anchored_labels = true;
        o.anchored.fit_hops = 2;
        o.anchored.min_fit_spread = spread;
        Report self, posed;
        EXPECT_GE(accuracy(s, transfer(s, s, o, self)), 0.99) << spread;
        const double a = accuracy(t, transfer(s, t, o, posed));
        EXPECT_GE(a, 0.8) << spread;
        if (spread > 0.0) {
            EXPECT_GT(self.counter("anchored.widened_fits"), 0) << spread;
            EXPECT_GT(posed.counter("anchored.widened_fits"), 0) << spread;
        } else {
            EXPECT_EQ(self.counter("anchored.widened_fits"), 0);
            EXPECT_EQ(posed.counter("anchored.widened_fits"), 0);
        }
    }
}

TEST(AnchoredLabels, BadOptionsAreInputErrors) {
    const Side s = prepare(figure(2000));
    for (int k = 0; k < 5; ++k) {
        SkeletonTransferOptions o;
        o.anchored_labels = true;
        if (k == 0) o.anchored.search_hops = -1;
        if (k == 1) o.anchored.prior_weight = -1.0;
        if (k == 2) o.anchored.max_scale = 0.5;
        if (k == 3) o.anchored.min_fit_spread = 1.5;
        if (k == 4) o.anchored.min_fit_spread = -0.1;
        Report report;
        EXPECT_THROW(transfer(s, s, o, report), InputError) << k;
    }
}

TEST(AnchoredLabels, NestedOptionsMergeFieldByField) {
    SkeletonTransferOptions o;
    o.anchored.fit_hops = 7;  // e.g. from a preset
    apply_options(o, nlohmann::json::parse(R"({"anchored": {"search_hops": 2}})"), "skeleton_transfer");
    EXPECT_EQ(o.anchored.search_hops, 2);
    EXPECT_EQ(o.anchored.fit_hops, 7);  // kept, not reset to the default
    try {
        apply_options(o, nlohmann::json::parse(R"({"anchored": {"nope": 1}})"), "skeleton_transfer");
        ADD_FAILURE() << "an unknown nested key was accepted";
    } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("skeleton_transfer.anchored.nope"), std::string::npos) << e.what();
    }
    EXPECT_THROW(apply_options(o, nlohmann::json::parse(R"({"anchored": 3})"), "skeleton_transfer"), InputError);
}
