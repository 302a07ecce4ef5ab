#include "analysis/renumbered.h"
#include "analysis/test_shapes.h"
#include "skeleton/skeleton_checks.h"

#include "fixtures/shapes.h"
#include "segtransfer/analysis/surface_functions.h"
#include "segtransfer/core/errors.h"
#include "segtransfer/mesh/intake.h"
#include "segtransfer/mesh/io.h"
#include "segtransfer/skeleton/skeleton.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>

using namespace segtransfer;

namespace {

struct Result {
    SurfaceFunctions f;
    Skeleton s;
    Report report;
};

Result run(const Mesh& m, const SkeletonOptions& options = {},
           const AnalysisOptions& analysis = {}) {
    Result r;
    r.f = analyse_surface(m, analysis, Progress(), r.report);
    r.s = extract_skeleton(m, r.f, options, Progress(), r.report);
    return r;
}

}  // namespace

TEST(Skeleton, CapsuleIsOneChainAlongTheAxis) {
    const Mesh m = test::capsule(0.5, 3.0, 48);
    const Result r = run(m);
    const test::SkeletonSummary sum = test::summarise(r.s);
    EXPECT_EQ(sum.terminals, 2);
    EXPECT_EQ(sum.junctions, 0);
    EXPECT_EQ(sum.loops, 0);
    EXPECT_EQ(r.s.component_count(), 1);
    EXPECT_TRUE(test::every_vertex_owned_once(r.s, m.vertex_count()));
    for (const auto& n : r.s.nodes) {
        EXPECT_LT(std::hypot(n.position.x(), n.position.y()), 0.1) << n.position.transpose();
        EXPECT_NEAR(n.radius, 0.5, 0.2);
    }
    double lo = 1e9, hi = -1e9;
    for (int n = 0; n < r.s.node_count(); ++n)
        if (r.s.is_terminal(n)) lo = std::min(lo, r.s.nodes[n].position.z()), hi = std::max(hi, r.s.nodes[n].position.z());
    EXPECT_LT(lo, -2.5);
    EXPECT_GT(hi, 2.5);
}

TEST(Skeleton, BipedTerminalsAreItsExtremities) {
    fixtures::ShapeParams p;
    p.target_faces = 20000;
    const fixtures::Shape shape = fixtures::make_shape(p);
    const Mesh m = fixtures::to_mesh(shape);
    const Result r = run(m);
    const test::ShapeCheck c = test::check_against_shape(r.s, r.f, m, shape);
    std::printf("%s\n", c.text.c_str());
    EXPECT_EQ(r.s.component_count(), 1);
    EXPECT_TRUE(test::every_vertex_owned_once(r.s, m.vertex_count()));
    // Known shortfall: the head carries both ears and ends at their junction, so the head part
    // itself may have no terminal (docs/stages/skeleton.md).
    EXPECT_LE(c.extremities_without_terminal, 1) << c.text;
    EXPECT_EQ(c.terminals_not_at_extremity, 0) << c.text;
    EXPECT_GE(c.inside_fraction, 0.95) << c.text;
    // Each limb branches off within one local radius of where its axis meets its parent's.
    EXPECT_LE(c.worst_axis_junction_ratio, 1.0) << c.text;
}

TEST(Skeleton, QuadrupedWithoutEarsHasATerminalInEveryExtremity) {
    fixtures::ShapeParams p;
    p.body = fixtures::Body::Quadruped;
    p.ears = false;
    p.pose = 0.5;
    p.target_faces = 10000;
    const fixtures::Shape shape = fixtures::make_shape(p);
    const Mesh m = fixtures::to_mesh(shape);
    const Result r = run(m);
    const test::ShapeCheck c = test::check_against_shape(r.s, r.f, m, shape);
    std::printf("%s\n", c.text.c_str());
    EXPECT_EQ(r.s.component_count(), 1);
    EXPECT_TRUE(test::every_vertex_owned_once(r.s, m.vertex_count()));
    EXPECT_EQ(c.extremities_without_terminal, 0) << c.text;
    EXPECT_EQ(c.terminals_not_at_extremity, 0) << c.text;
    EXPECT_GE(c.inside_fraction, 0.95) << c.text;
    // Each limb branches off within one local radius of where its axis meets its parent's.
    EXPECT_LE(c.worst_axis_junction_ratio, 1.0) << c.text;
}

// Step 5b: the generated quadruped's head leaves its two ears' junctions less than a radius
// apart (and its hips and shoulders a junction pair each). Merged, no link between two
// junctions is shorter than the larger of their radii; every vertex is still owned once and
// every extremity keeps its terminal. With no merge allowed the bound is reported.
TEST(Skeleton, JunctionsLessThanARadiusApartBecomeOne) {
    fixtures::ShapeParams p;
    p.body = fixtures::Body::Quadruped;
    p.fine_names = true;
    p.target_faces = 8000;
    const fixtures::Shape shape = fixtures::make_shape(p);
    const Mesh m = fixtures::to_mesh(shape);
    auto shortest_junction_link = [](const Skeleton& s) {  // length / the larger radius
        double best = std::numeric_limits<double>::infinity();
        for (int l = 0; l < static_cast<int>(s.links.size()); ++l) {
            const auto& n = s.links[l].nodes;
            if (n.front() == n.back() || !s.is_junction(n.front()) || !s.is_junction(n.back())) continue;
            best = std::min(best, s.link_length(l) / std::max(s.nodes[n.front()].radius, s.nodes[n.back()].radius));
        }
        return best;
    };
    SkeletonOptions off;
    off.junction_merge = 0.0;
    const Result apart = run(m, off);
    const Result merged = run(m);
    const test::SkeletonSummary a = test::summarise(apart.s), b = test::summarise(merged.s);
    std::printf("apart: %d junctions, shortest junction link %.2f radii; merged: %d junctions (%g merges), %.2f\n",
                a.junctions, shortest_junction_link(apart.s), b.junctions,
                merged.report.counter("skeleton.junctions_merged"), shortest_junction_link(merged.s));
    EXPECT_LT(shortest_junction_link(apart.s), 1.0);
    EXPECT_GE(shortest_junction_link(merged.s), 1.0);
    EXPECT_GT(merged.report.counter("skeleton.junctions_merged"), 0.0);
    EXPECT_LT(b.junctions, a.junctions);
    EXPECT_EQ(b.terminals, a.terminals);
    EXPECT_EQ(merged.s.component_count(), 1);
    EXPECT_TRUE(test::every_vertex_owned_once(merged.s, m.vertex_count()));
    const test::ShapeCheck c = test::check_against_shape(merged.s, merged.f, m, shape);
    EXPECT_EQ(c.extremities_without_terminal, 0) << c.text;
    EXPECT_FALSE(merged.report.has("skeleton_merge_bound"));

    SkeletonOptions bounded;
    bounded.junction_merge_rounds = 0;
    const Result stopped = run(m, bounded);
    EXPECT_TRUE(stopped.report.has("skeleton_merge_bound"));
    EXPECT_EQ(test::summarise(stopped.s).junctions, a.junctions);
}

// PSB Vase 361 (five loops: its handles) has two junctions less than a radius apart on a loop.
// A link on a cycle is not merged (the loop keeps the shape its handle gave it): the skeleton
// is the one made without merging.
TEST(Skeleton, PsbJunctionsOnALoopAreNotMerged) {
    const std::string psb = std::string(SEGTRANSFER_SOURCE_DIR) + "/build/psb";
    if (!std::filesystem::exists(psb + "/off/361.off"))
        GTEST_SKIP() << "benchmark not unpacked in " << psb << " (see ../shared/psb/README.md)";
    Report report;
    const Mesh m = intake_polygons(read_mesh_file(psb + "/off/361.off"), IntakeOptions{}, report);
    SkeletonOptions off;
    off.junction_merge = 0.0;
    const Result apart = run(m, off);
    const Result merged = run(m);
    EXPECT_EQ(merged.report.counter("skeleton.junctions_merged"), 0.0);
    const test::SkeletonSummary a = test::summarise(apart.s), b = test::summarise(merged.s);
    EXPECT_EQ(a.loops, 5);
    EXPECT_EQ(b.loops, a.loops);
    EXPECT_EQ(b.junctions, a.junctions);
    EXPECT_EQ(merged.s.links.size(), apart.s.links.size());
}

TEST(Skeleton, JsonRoundTripAndBadInput) {
    const Mesh m = test::capsule(0.5, 2.0, 24);
    const Result r = run(m);
    const Skeleton back = skeleton_from_json(skeleton_to_json(r.s));
    ASSERT_EQ(back.node_count(), r.s.node_count());
    EXPECT_EQ(back.links.size(), r.s.links.size());
    EXPECT_EQ(back.node_neighbors, r.s.node_neighbors);
    EXPECT_THROW(skeleton_from_json(nlohmann::json::parse(R"({"nodes": 3})")), InputError);
    Report report;
    SurfaceFunctions other = r.f;
    other.msp.pop_back();
    EXPECT_THROW(extract_skeleton(m, other, SkeletonOptions{}, Progress(), report), InputError);
    SkeletonOptions negative;
    negative.junction_merge = -1.0;
    EXPECT_THROW(extract_skeleton(m, r.f, negative, Progress(), report), InputError);
    negative = SkeletonOptions{};
    negative.junction_merge_rounds = -1;
    EXPECT_THROW(extract_skeleton(m, r.f, negative, Progress(), report), InputError);
}

TEST(Skeleton, SeveralPiecesGiveOneSkeletonPieceEach) {
    const Mesh m = test::joined(test::capsule(0.5, 2.0, 24),
                                test::transformed(test::sphere(0.3, 16), Eigen::Matrix3d::Identity(),
                                                  Vec3(3.0, 0.0, 0.0), 1.0));
    const Result r = run(m);
    EXPECT_EQ(r.s.component_count(), 2);
    EXPECT_TRUE(test::every_vertex_owned_once(r.s, m.vertex_count()));
    EXPECT_FALSE(r.report.has("skeleton_components"));
}

TEST(Skeleton, OpenTubeAndFlatPlateGiveASkeleton) {
    const Mesh tube = test::cylinder(0.5, 2.0, 24, /*caps=*/false);
    const Result a = run(tube);
    EXPECT_EQ(a.s.component_count(), 1);
    EXPECT_TRUE(a.report.has("msp_open_contour"));
    EXPECT_TRUE(test::every_vertex_owned_once(a.s, tube.vertex_count()));
    const Mesh plate = test::box(2.0, 2.0, 0.05, 12);
    const Result b = run(plate);
    EXPECT_EQ(b.s.component_count(), 1);
    EXPECT_TRUE(test::every_vertex_owned_once(b.s, plate.vertex_count()));
}

TEST(Skeleton, RenumberingTheMeshGivesTheSameSkeleton) {
    // With analysis.canonical_order the contraction's collapse order, its ties and the node
    // numbering follow the geometry, not the file's order: a renumbered mesh has the same
    // skeleton, node for node.
    fixtures::ShapeParams p;
    p.target_faces = 20000;
    const Mesh m = fixtures::to_mesh(fixtures::make_shape(p));
    const test::Renumbered r = test::renumbered(m, 1003);
    AnalysisOptions canonical;
    canonical.canonical_order = true;
    const Result a = run(m, {}, canonical), b = run(r.mesh, {}, canonical);
    ASSERT_EQ(a.s.node_count(), b.s.node_count());
    ASSERT_EQ(a.s.links.size(), b.s.links.size());
    for (int n = 0; n < a.s.node_count(); ++n) {
        EXPECT_EQ(a.s.nodes[n].position, b.s.nodes[n].position);
        EXPECT_EQ(a.s.nodes[n].radius, b.s.nodes[n].radius);
        std::vector<int> owned;
        for (int v : b.s.nodes[n].vertices) owned.push_back(r.original[v]);
        std::sort(owned.begin(), owned.end());
        EXPECT_EQ(owned, a.s.nodes[n].vertices);
        EXPECT_EQ(a.s.node_neighbors[n], b.s.node_neighbors[n]);
    }
    for (size_t l = 0; l < a.s.links.size(); ++l) EXPECT_EQ(a.s.links[l].nodes, b.s.links[l].nodes);
    EXPECT_TRUE(test::every_vertex_owned_once(b.s, r.mesh.vertex_count()));
}

namespace {

// The same surface with every triangle split in four at its edge midpoints; the midpoints are
// numbered after the vertices in the order of their sorted edges (as tools/resolution_check.py
// numbers them).
Mesh midpoint_subdivided(const Mesh& m) {
    Mesh out;
    out.positions = m.positions;
    std::map<std::pair<int, int>, int> mid;
    for (const auto& t : m.triangles)
        for (int k = 0; k < 3; ++k) mid.emplace(std::minmax(t[k], t[(k + 1) % 3]), 0);
    for (auto& [edge, index] : mid) {
        index = static_cast<int>(out.positions.size());
        out.positions.push_back(0.5 * (m.positions[edge.first] + m.positions[edge.second]));
    }
    auto at = [&](int a, int b) { return mid.at(std::minmax(a, b)); };
    for (const auto& t : m.triangles) {
        const int ab = at(t[0], t[1]), bc = at(t[1], t[2]), ca = at(t[2], t[0]);
        out.triangles.push_back({t[0], ab, ca});
        out.triangles.push_back({ab, t[1], bc});
        out.triangles.push_back({ca, bc, t[2]});
        out.triangles.push_back({ab, bc, ca});
    }
    out.polygon_count = static_cast<int>(out.triangles.size());
    for (int i = 0; i < out.polygon_count; ++i) out.triangle_polygon.push_back(i);
    return out;
}

}  // namespace

TEST(Skeleton, FinerTriangulationOfTheSameSurfaceKeepsTheTopology) {
    fixtures::ShapeParams p;
    p.target_faces = 4000;
    p.pose = 0.4;
    const std::vector<Mesh> shapes{test::cylinder(0.5, 2.0, 32), test::box(1.0, 0.6, 3.0, 12),
                                   fixtures::to_mesh(fixtures::make_shape(p))};
    for (size_t i = 0; i < shapes.size(); ++i) {
        const test::SkeletonSummary a = test::summarise(run(shapes[i]).s);
        const test::SkeletonSummary b = test::summarise(run(midpoint_subdivided(shapes[i])).s);
        EXPECT_EQ(a.terminals, b.terminals) << "shape " << i;
        EXPECT_EQ(a.junctions, b.junctions) << "shape " << i;
        EXPECT_EQ(a.loops, b.loops) << "shape " << i;
    }
}

TEST(Skeleton, PsbBluntEndIsNotForkedAtAFinerTriangulation) {
    // At a blunt end the node before the tip may own the extremity vertex. The extremity step
    // added a terminal there and forked the branch's end in two: PSB Plier 208 had 1 junction
    // and 4 terminals, split 1 -> 4 2 and 5 (a fork of two branches 0.05 long at one handle's
    // end). The step now leaves an extremity alone when the branch's own terminal is within
    // extremity_reach x its radius of the new tip. This is one case: over 60 PSB targets the
    // junction and terminal counts still change on 33 when split (docs/stages/skeleton.md).
    // Since the MSP is traced at a quarter of the vertices on every mesh above 1000 vertices
    // (stop 30), the pivot's crossing is two junctions 9 nodes apart on the original (6k
    // vertices) and one junction of degree 4 on the subdivided copy: the same crossing, not
    // the fork checked here, so the junctions are only bounded.
    const std::string psb = std::string(SEGTRANSFER_SOURCE_DIR) + "/build/psb";
    if (!std::filesystem::exists(psb + "/off/208.off"))
        GTEST_SKIP() << "benchmark not unpacked in " << psb << " (see ../shared/psb/README.md)";
    Report report;
    const Mesh m = intake_polygons(read_mesh_file(psb + "/off/208.off"), IntakeOptions{}, report);
    const test::SkeletonSummary a = test::summarise(run(m).s);
    const test::SkeletonSummary b = test::summarise(run(midpoint_subdivided(m)).s);
    EXPECT_EQ(a.terminals, 4);
    EXPECT_EQ(b.terminals, a.terminals);
    for (const auto& s : {a, b}) {
        EXPECT_GE(s.junctions, 1);
        EXPECT_LE(s.junctions, 2);
    }
}

TEST(Skeleton, AnalysingAndExtractingTogetherGivesWhatOneAfterTheOtherGives) {
    // analyse_and_extract runs the shrink and contraction while the MSP gradient, AGD and
    // feature are computed; the functions and the skeleton must be those of analyse_surface
    // followed by extract_skeleton, in either numbering and with an earlier analysis reused.
    fixtures::ShapeParams p;
    p.target_faces = 6000;
    p.pose = 0.4;
    const Mesh m = fixtures::to_mesh(fixtures::make_shape(p));
    for (const bool canonical : {false, true}) {
        AnalysisOptions o;
        o.canonical_order = canonical;
        Report apart_report;
        const SurfaceFunctions f = analyse_surface(m, o, Progress(), apart_report);
        const Skeleton apart = extract_skeleton(m, f, SkeletonOptions{}, Progress(), apart_report);
        AnalysisOptions spaced = o;
        spaced.msp_skip_hops_offset = 1;
        Report later_report;
        const SurfaceFunctions g = analyse_surface(m, spaced, Progress(), later_report, &f);
        const Skeleton later = extract_skeleton(m, g, SkeletonOptions{}, Progress(), later_report);
        for (const bool reuse : {false, true}) {
            Report report;
            const SurfaceSkeleton together = analyse_and_extract(
                m, reuse ? spaced : o, SkeletonOptions{}, Progress(), report, reuse ? &f : nullptr);
            const SurfaceFunctions& want_f = reuse ? g : f;
            const Skeleton& want = reuse ? later : apart;
            const std::string what = std::string(canonical ? "canonical" : "file order") +
                                     (reuse ? ", earlier analysis reused" : "");
            EXPECT_EQ(together.functions.msp, want_f.msp) << what;
            EXPECT_EQ(together.functions.msp_gradient, want_f.msp_gradient) << what;
            EXPECT_EQ(together.functions.agd, want_f.agd) << what;
            EXPECT_EQ(together.functions.feature, want_f.feature) << what;
            ASSERT_EQ(together.skeleton.node_count(), want.node_count()) << what;
            for (int n = 0; n < want.node_count(); ++n) {
                EXPECT_EQ(together.skeleton.nodes[n].position, want.nodes[n].position) << what;
                EXPECT_EQ(together.skeleton.nodes[n].vertices, want.nodes[n].vertices) << what;
            }
            ASSERT_EQ(together.skeleton.links.size(), want.links.size()) << what;
            for (size_t l = 0; l < want.links.size(); ++l)
                EXPECT_EQ(together.skeleton.links[l].nodes, want.links[l].nodes) << what;
            EXPECT_GT(report.seconds("analysis_and_skeleton"), 0.0) << what;
            EXPECT_GT(report.seconds("skeleton.contract"), 0.0) << what;
            EXPECT_EQ(report.counter("skeleton.collapses"),
                      (reuse ? later_report : apart_report).counter("skeleton.collapses"))
                << what;
        }
    }
}

TEST(Skeleton, AnalysingAndExtractingTogetherCanBeCancelled) {
    fixtures::ShapeParams p;
    p.target_faces = 4000;
    const Mesh m = fixtures::to_mesh(fixtures::make_shape(p));
    auto token = std::make_shared<CancelToken>();
    token->cancel();
    Report report;
    EXPECT_THROW(analyse_and_extract(m, AnalysisOptions{}, SkeletonOptions{}, Progress({}, token), report),
                 CancelledError);
    // A cancellation while the contraction runs beside the analysis: the contraction checks the
    // token too, and both tasks end before the call returns.
    int calls = 0;
    auto late = std::make_shared<CancelToken>();
    const Progress cancel_at_gradient(
        [&](double, const std::string& what) {
            ++calls;
            if (what == "MSP gradient") late->cancel();
        },
        late);
    EXPECT_THROW(analyse_and_extract(m, AnalysisOptions{}, SkeletonOptions{}, cancel_at_gradient, report),
                 CancelledError);
    EXPECT_GT(calls, 0);
}

// Step 7's hand-over (docs/stages/skeleton.md, "Nodes that own no vertex"): by default a
// terminal keeps every vertex the contraction gave it and a junction hands its vertices to
// three nodes of each link; with hand_over 0 and terminals_hand_over, the ends hand theirs to
// any inner node of their links nearer to them, so fewer nodes own nothing, every vertex still
// has one owner, and the topology is the same.
TEST(Skeleton, HandingOverEveryLinksVerticesLeavesFewerNodesWithout) {
    fixtures::ShapeParams p;
    p.target_faces = 4000;
    p.pose = 0.4;
    const Mesh m = fixtures::to_mesh(fixtures::make_shape(p));
    SkeletonOptions owners, all;  // the collapse nodes own (no spread), as the hand-over left them
    owners.spread_ownership = all.spread_ownership = false;
    all.hand_over = 0;
    all.terminals_hand_over = true;
    const Result a = run(m, owners), b = run(m, all);
    auto empty = [](const Skeleton& s) {
        int n = 0;
        for (const auto& node : s.nodes) n += node.vertices.empty();
        return n;
    };
    EXPECT_GT(empty(a.s), 0);
    EXPECT_LT(empty(b.s), empty(a.s) / 2);
    const test::SkeletonSummary sa = test::summarise(a.s), sb = test::summarise(b.s);
    EXPECT_EQ(sa.terminals, sb.terminals);
    EXPECT_EQ(sa.junctions, sb.junctions);
    std::vector<int> owner(m.vertex_count(), 0);
    for (const auto& node : b.s.nodes)
        for (int v : node.vertices) ++owner[v];
    EXPECT_EQ(std::count(owner.begin(), owner.end(), 1), m.vertex_count());
}

TEST(Skeleton, SpreadingOwnershipKeepsTheGeometryAndTheCollapsedVertices) {
    fixtures::ShapeParams p;
    p.target_faces = 4000;
    p.pose = 0.4;
    const Mesh m = fixtures::to_mesh(fixtures::make_shape(p));
    SkeletonOptions collapse_owners;
    collapse_owners.spread_ownership = false;
    const Result a = run(m, collapse_owners), b = run(m);
    ASSERT_EQ(a.s.node_count(), b.s.node_count());
    EXPECT_TRUE(a.s.collapsed.empty());
    ASSERT_EQ(b.s.collapsed.size(), b.s.nodes.size());
    int empty_a = 0, empty_b = 0;
    for (int n = 0; n < a.s.node_count(); ++n) {
        // same nodes, positions, radii and links; the collapse is what the owners were
        EXPECT_NEAR((a.s.nodes[n].position - b.s.nodes[n].position).norm(), 0.0, 1e-12);
        EXPECT_DOUBLE_EQ(a.s.nodes[n].radius, b.s.nodes[n].radius);
        EXPECT_EQ(a.s.node_neighbors[n], b.s.node_neighbors[n]);
        EXPECT_EQ(b.s.collapsed_of(n), a.s.nodes[n].vertices);
        EXPECT_EQ(a.s.collapsed_of(n), a.s.nodes[n].vertices);
        empty_a += a.s.nodes[n].vertices.empty();
        empty_b += b.s.nodes[n].vertices.empty();
    }
    for (int v = 0; v < m.vertex_count(); ++v) EXPECT_EQ(b.s.collapsed_into(v), a.s.vertex_node[v]);
    EXPECT_GT(empty_a, 0);
    EXPECT_LT(empty_b, empty_a / 4);
    std::vector<int> owner(m.vertex_count(), 0);
    for (const auto& node : b.s.nodes)
        for (int v : node.vertices) ++owner[v];
    EXPECT_EQ(std::count(owner.begin(), owner.end(), 1), m.vertex_count());
    // both relations survive the JSON; without a spread it holds the owners only
    const Skeleton back = skeleton_from_json(skeleton_to_json(b.s));
    EXPECT_EQ(back.collapsed, b.s.collapsed);
    EXPECT_EQ(back.collapse_node, b.s.collapse_node);
    EXPECT_EQ(back.vertex_node, b.s.vertex_node);
    EXPECT_FALSE(skeleton_to_json(a.s)["nodes"][0].contains("collapsed_vertices"));
    EXPECT_TRUE(skeleton_from_json(skeleton_to_json(a.s)).collapsed.empty());
}
