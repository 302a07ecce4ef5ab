// The skeleton stages on small random meshes: analysis (MSP, gradient, AGD, feature), curve
// skeleton extraction and skeleton correspondence of a source and a target, then the node
// labels and the correspondence score. Each mesh is either a lumpy closed sphere drawn from the
// bytes (past intake) or a polygon soup (mostly refused by intake, or non-manifold); options
// are drawn small so one input runs in milliseconds. Bad-input errors are fine.
#include "fuzz_common.h"
#include "fuzz_soup.h"

#include "segtransfer/analysis/surface_functions.h"
#include "segtransfer/correspond/correspond.h"
#include "segtransfer/mesh/intake.h"
#include "segtransfer/skeleton/skeleton.h"

#include <algorithm>

namespace {

using namespace segtransfer;

PolygonSoup draw_mesh(FuzzedDataProvider& in) {
    switch (in.ConsumeIntegralInRange<int>(0, 3)) {
        case 0: return fuzz::draw_soup(in, 24, 30, false);
        case 1: return fuzz::draw_soup(in, 16, 20, true);
        default: return fuzz::draw_blob(in);
    }
}

void check_skeleton(const Skeleton& s, const Mesh& mesh) {
    if (static_cast<int>(s.node_neighbors.size()) != s.node_count())
        fuzz::finding("skeleton", "node_neighbors has the wrong length");
    if (static_cast<int>(s.vertex_node.size()) != mesh.vertex_count())
        fuzz::finding("skeleton", "vertex_node has the wrong length");
    for (int n : s.vertex_node)
        if (n < -1 || n >= s.node_count()) fuzz::finding("skeleton", "vertex_node out of range");
    for (const auto& l : s.links)
        for (int n : l.nodes)
            if (n < 0 || n >= s.node_count()) fuzz::finding("skeleton", "link node out of range");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    FuzzedDataProvider in(data, size);
    IntakeOptions intake;
    intake.allow_non_manifold = in.ConsumeBool();
    intake.drop_zero_area = in.ConsumeBool();
    AnalysisOptions analysis;
    analysis.slice_directions = in.ConsumeIntegralInRange<int>(1, 8);
    analysis.gradient_radius = in.ConsumeIntegralInRange<int>(0, 10) * 0.01;
    analysis.agd_samples = in.ConsumeIntegralInRange<int>(0, 8);
    analysis.msp_skip_hops = in.ConsumeIntegralInRange<int>(-1, 2);
    SkeletonOptions skeleton;
    skeleton.node_spacing = in.ConsumeIntegralInRange<int>(1, 20) * 0.01;
    skeleton.prune_rounds = in.ConsumeIntegralInRange<int>(0, 8);
    skeleton.extremity_reach = in.ConsumeIntegralInRange<int>(0, 3) * 0.6;
    skeleton.junction_merge = in.ConsumeIntegralInRange<int>(0, 4) * 1.0;
    skeleton.junction_merge_rounds = in.ConsumeIntegralInRange<int>(0, 3);
    CorrespondOptions correspond;
    correspond.k = in.ConsumeIntegralInRange<int>(1, 10);
    correspond.max_tree_nodes = in.ConsumeIntegralInRange<int>(1, 60);
    correspond.max_seconds = 0.5;
    correspond.max_branches = in.ConsumeIntegralInRange<int>(1, 3);
    correspond.agd_along_links = in.ConsumeBool();
    const PolygonSoup source_soup = draw_mesh(in);
    const PolygonSoup target_soup = draw_mesh(in);
    fuzz::expect_clean([&] {
        Report report;
        const Mesh source = intake_polygons(source_soup, intake, report);
        const Mesh target = intake_polygons(target_soup, intake, report);
        const SurfaceFunctions fs = analyse_surface(source, analysis, {}, report);
        const SurfaceFunctions ft = analyse_surface(target, analysis, {}, report);
        for (const auto* f : {&fs, &ft}) {
            const std::size_t n = f == &fs ? source.positions.size() : target.positions.size();
            if (f->msp.size() != n || f->agd.size() != n || f->msp_gradient.size() != n)
                fuzz::finding("analysis", "a per-vertex function has the wrong length");
        }
        const Skeleton ss = extract_skeleton(source, fs, skeleton, {}, report);
        const Skeleton st = extract_skeleton(target, ft, skeleton, {}, report);
        check_skeleton(ss, source);
        check_skeleton(st, target);
        const Correspondence c = match_skeletons(ss, fs, st, ft, correspond, {}, report);
        if (static_cast<int>(c.source_node_match.size()) != ss.node_count() ||
            static_cast<int>(c.target_node_match.size()) != st.node_count())
            fuzz::finding("correspond", "node matches have the wrong length");
        for (int m : c.source_node_match)
            if (m < -1 || m >= st.node_count()) fuzz::finding("correspond", "matched target node out of range");
        std::vector<int> source_triangles(source.triangles.size());
        for (std::size_t t = 0; t < source_triangles.size(); ++t)
            source_triangles[t] = in.ConsumeIntegralInRange<int>(-1, 3);
        std::vector<int> target_triangles(target.triangles.size(), 0);
        const auto ls = majority_node_labels(ss, source, source_triangles, NodeVertices::owned);
        const auto lt = majority_node_labels(st, target, target_triangles, NodeVertices::owned);
        (void)score_correspondence(ss, st, c, ls, lt);
        (void)correspondence_to_json(ss, st, c);
    });
    return 0;
}
