#include "analysis/renumbered.h"
#include "analysis/test_shapes.h"

#include "fixtures/shapes.h"
#include "segtransfer/analysis/agd.h"
#include "segtransfer/analysis/canonical_order.h"
#include "segtransfer/analysis/feature.h"
#include "segtransfer/analysis/msp_gradient.h"
#include "segtransfer/analysis/surface_functions.h"
#include "segtransfer/core/errors.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

using namespace segtransfer;

TEST(Agd, SampledIsWithinTwoPercentOfExact) {
    const Mesh m = test::stepped_rod(0.4, 0.8, 2.0, 0.5, 32);
    ASSERT_LT(m.vertex_count(), 3000);
    const MeshTopology topo = build_topology(m);
    std::vector<double> exact = compute_agd_exact(m, topo, Progress());
    std::vector<double> sampled = compute_agd(m, topo, AnalysisOptions{}.agd_samples, Progress());
    normalise_unit_range(exact);
    normalise_unit_range(sampled);
    double worst = 0.0;
    for (int v = 0; v < m.vertex_count(); ++v) worst = std::max(worst, std::abs(exact[v] - sampled[v]));
    RecordProperty("agd_max_error", std::to_string(worst));
    EXPECT_LE(worst, 0.02);
}

TEST(Agd, CentreIsLowestAndTipsHighest) {
    const Mesh m = test::capsule(0.5, 3.0, 32);
    Report report;
    const SurfaceFunctions f = analyse_surface(m, AnalysisOptions{}, Progress(), report);
    int lo = 0, hi = 0;
    for (int v = 0; v < m.vertex_count(); ++v) {
        if (f.agd[v] < f.agd[lo]) lo = v;
        if (f.agd[v] > f.agd[hi]) hi = v;
    }
    EXPECT_LT(std::abs(m.positions[lo].z()), 0.3);
    EXPECT_GT(std::abs(m.positions[hi].z()), 3.2);
    EXPECT_DOUBLE_EQ(f.agd[lo], 0.0);
    EXPECT_DOUBLE_EQ(f.agd[hi], 1.0);
}

TEST(MspGradient, PeaksWhereTheRadiusChanges) {
    const Mesh m = test::stepped_rod(0.5, 1.0, 4.0, 0.5, 48);
    Report report;
    const SurfaceFunctions f = analyse_surface(m, AnalysisOptions{}, Progress(), report);
    double flat = 0.0, step = 0.0;
    for (int v = 0; v < m.vertex_count(); ++v) {
        const double z = m.positions[v].z();
        if (std::abs(z) < 0.15) step = std::max(step, f.msp_gradient[v]);
        if (std::abs(z - 2.5) < 0.5 || std::abs(z + 2.5) < 0.5) flat = std::max(flat, f.msp_gradient[v]);
    }
    EXPECT_GT(step, 5.0 * flat);
    EXPECT_GT(step, 0.1);
}

TEST(MspGradient, DoesNotChangeWithScale) {
    const Mesh m = test::stepped_rod(0.5, 1.0, 2.0, 0.5, 32);
    const Mesh big = test::transformed(m, Eigen::Matrix3d::Identity(), Vec3::Zero(), 4.0);
    Report r1, r2;
    const SurfaceFunctions a = analyse_surface(m, AnalysisOptions{}, Progress(), r1);
    const SurfaceFunctions b = analyse_surface(big, AnalysisOptions{}, Progress(), r2);
    for (int v = 0; v < m.vertex_count(); ++v)
        EXPECT_NEAR(a.msp_gradient[v], b.msp_gradient[v], 1e-6 * (1.0 + a.msp_gradient[v]));
}

// Large meshes evaluate the gradient at spaced vertices and fill in the rest: where the ball
// spans many edges that must stay close to the gradient evaluated everywhere. (On the rounded
// ends, where the MSP of neighbouring vertices jumps, single vertices differ by up to a fifth
// of the peak; the 99th percentile is taken over the rod's sides.)
TEST(MspGradient, SpacedEvaluationFollowsTheFullOne) {
    const Mesh m = test::stepped_rod(0.5, 1.0, 2.0, 0.5, 96);
    const MeshTopology topo = build_topology(m);
    Report report;
    const SurfaceFunctions f = analyse_surface(m, AnalysisOptions{}, Progress(), report);
    const double radius = 10.0 * topo.mean_edge_length;
    const std::vector<double> full = compute_msp_gradient(m, topo, f.msp, radius, Progress(), 0);
    const double peak = *std::max_element(full.begin(), full.end());
    ASSERT_GT(peak, 0.1);
    auto step_peak = [&](const std::vector<double>& g) {
        double best = 0.0;
        for (int v = 0; v < m.vertex_count(); ++v)
            if (std::abs(m.positions[v].z()) < 0.5) best = std::max(best, g[v]);
        return best;
    };
    for (int hops : {1, 2}) {
        const std::vector<double> spaced = compute_msp_gradient(m, topo, f.msp, radius, Progress(), hops);
        std::vector<double> errors;
        double mean_error = 0.0;
        for (int v = 0; v < m.vertex_count(); ++v) {
            mean_error += std::abs(spaced[v] - full[v]) / m.vertex_count();
            if (std::abs(m.positions[v].z()) < 2.0) errors.push_back(std::abs(spaced[v] - full[v]));
        }
        std::sort(errors.begin(), errors.end());
        EXPECT_LT(mean_error, 0.02 * peak) << hops << " hops";
        EXPECT_LT(errors[errors.size() * 99 / 100], 0.1 * peak) << hops << " hops";
        EXPECT_NEAR(step_peak(spaced), step_peak(full), 0.1 * step_peak(full)) << hops << " hops";
    }
}

TEST(Feature, SharpBoxEdgesAreOneAndFacesZero) {
    const Mesh m = test::box(1.0, 1.0, 1.0, 6);
    const MeshTopology topo = build_topology(m);
    const DihedralFeature f = compute_dihedral_feature(m, topo);
    for (int v = 0; v < m.vertex_count(); ++v) {
        const Vec3 p = m.positions[v].cwiseAbs();
        const int on_faces = (p.x() > 0.999) + (p.y() > 0.999) + (p.z() > 0.999);
        if (on_faces == 1) {
            EXPECT_NEAR(f.feature[v], 0.0, 1e-9);
        }
        if (on_faces >= 2) {
            EXPECT_GT(f.feature[v], 0.2);
            EXPECT_GT(f.concavity[v], 0.0) << "a box is convex";
        }
        EXPECT_LE(f.feature[v], 1.0);
    }
}

TEST(Analysis, ReportsSecondsAndRefusesAnEmptyMesh) {
    Report report;
    EXPECT_THROW(analyse_surface(Mesh{}, AnalysisOptions{}, Progress(), report), InputError);
    const Mesh m = test::sphere(1.0, 24);
    const SurfaceFunctions f = analyse_surface(m, AnalysisOptions{}, Progress(), report);
    EXPECT_EQ(f.msp.size(), m.positions.size());
    EXPECT_GT(report.seconds("analysis.msp"), 0.0);
    AnalysisOptions bad;
    bad.slice_directions = 0;
    EXPECT_THROW(analyse_surface(m, bad, Progress(), report), InputError);
}

TEST(Analysis, CancelledBeforeItStarts) {
    auto token = std::make_shared<CancelToken>();
    token->cancel();
    Report report;
    EXPECT_THROW(analyse_surface(test::sphere(1.0, 24), AnalysisOptions{}, Progress({}, token), report),
                 CancelledError);
}

TEST(Analysis, RenumberingTheMeshChangesNoValue) {
    // With `canonical_order`. 10k vertices: the MSP is traced at every other vertex
    // (msp_skip_hops by size), a choice that follows the vertex order without it.
    fixtures::ShapeParams p;
    p.target_faces = 20000;
    const Mesh m = fixtures::to_mesh(fixtures::make_shape(p));
    ASSERT_GT(m.vertex_count(), 8000);
    const test::Renumbered r = test::renumbered(m, 1003);
    ASSERT_EQ(r.mesh.vertex_count(), m.vertex_count());
    std::vector<double> msp_by_start;
    for (const int start : {0, 1, 2}) {
        Report report;
        AnalysisOptions o;
        o.canonical_order = true;
        o.canonical_start = start;
        const SurfaceFunctions a = analyse_surface(m, o, Progress(), report);
        const SurfaceFunctions b = analyse_surface(r.mesh, o, Progress(), report);
        EXPECT_TRUE(a.canonical && b.canonical);
        EXPECT_EQ(a.canonical_start, start);
        int differ = 0;
        for (int v = 0; v < r.mesh.vertex_count(); ++v) {
            const int o = r.original[v];
            ASSERT_GE(o, 0);
            differ += a.msp[o] != b.msp[v] || a.msp_inscribed[o] != b.msp_inscribed[v] ||
                      a.msp_gradient[o] != b.msp_gradient[v] || a.agd_raw[o] != b.agd_raw[v] ||
                      a.feature[o] != b.feature[v] || a.normals[o] != b.normals[v];
        }
        EXPECT_EQ(differ, 0) << "start " << start;  // bit for bit
        msp_by_start.insert(msp_by_start.end(), a.msp.begin(), a.msp.end());
    }
    // The starts are other samplings (other traced vertices): other MSP values.
    const auto third = static_cast<std::ptrdiff_t>(msp_by_start.size() / 3);
    EXPECT_FALSE(std::equal(msp_by_start.begin(), msp_by_start.begin() + third,
                            msp_by_start.begin() + third));
    EXPECT_FALSE(std::equal(msp_by_start.begin(), msp_by_start.begin() + third,
                            msp_by_start.begin() + 2 * third));
    AnalysisOptions bad;
    bad.canonical_order = true;
    bad.canonical_start = 3;
    Report report;
    EXPECT_THROW(analyse_surface(m, bad, Progress(), report), InputError);
}

TEST(Analysis, AnEarlierAnalysisGivesTheSameValuesAtAnotherSpacing) {
    // The second opinion's later draws: the same numbering, the MSP more widely spaced; what
    // does not depend on the MSP comes from the earlier analysis, and every value is what a
    // whole analysis gives. The renumbered mesh: canonical_order renumbers it.
    fixtures::ShapeParams p;
    p.target_faces = 6000;
    const Mesh m = test::renumbered(fixtures::to_mesh(fixtures::make_shape(p)), 1004).mesh;
    for (const bool canonical : {false, true}) {
        AnalysisOptions first;
        first.canonical_order = canonical;
        AnalysisOptions later = first;
        later.msp_skip_hops_offset = 1;
        Report report, whole_report, reused_report;
        const SurfaceFunctions earlier = analyse_surface(m, first, Progress(), report);
        const SurfaceFunctions whole = analyse_surface(m, later, Progress(), whole_report);
        const SurfaceFunctions reused = analyse_surface(m, later, Progress(), reused_report, &earlier);
        EXPECT_NE(whole.msp, earlier.msp);  // another spacing: other values
        EXPECT_EQ(reused.msp, whole.msp);   // bit for bit
        EXPECT_EQ(reused.msp_depth, whole.msp_depth);
        EXPECT_EQ(reused.msp_inscribed, whole.msp_inscribed);
        EXPECT_EQ(reused.msp_gradient, whole.msp_gradient);
        EXPECT_EQ(reused.agd_raw, whole.agd_raw);
        EXPECT_EQ(reused.agd, whole.agd);
        EXPECT_EQ(reused.feature, whole.feature);
        EXPECT_EQ(reused.concavity, whole.concavity);
        EXPECT_EQ(reused.normals, whole.normals);
        EXPECT_EQ(reused.vertex_areas, whole.vertex_areas);
        EXPECT_EQ(reused.topology.vertex_neighbors, whole.topology.vertex_neighbors);
        EXPECT_EQ(reused.canonical, canonical);
        EXPECT_EQ(reused_report.seconds("analysis.agd"), 0.0);  // not computed again
        EXPECT_GT(whole_report.seconds("analysis.agd"), 0.0);
        AnalysisOptions other = later;
        other.canonical_order = !canonical;
        EXPECT_THROW(analyse_surface(m, other, Progress(), reused_report, &earlier), std::logic_error);
    }
}

TEST(CanonicalOrder, RenumberedMeshesGetTheSameNumbering) {
    const Mesh m = test::capsule(0.5, 3.0, 16);
    const test::Renumbered r = test::renumbered(m, 5);
    const CanonicalOrder om = canonical_order(m), orr = canonical_order(r.mesh);
    EXPECT_FALSE(orr.identity);
    const Mesh a = renumber_mesh(m, om), b = renumber_mesh(r.mesh, orr);
    EXPECT_EQ(a.positions, b.positions);
    EXPECT_EQ(a.triangles, b.triangles);
    EXPECT_TRUE(canonical_order(a).identity);
    // Orientation kept: every triangle's normal is the original triangle's.
    for (int i = 0; i < a.triangle_count(); ++i)
        EXPECT_LT((triangle_normal(a, i) - triangle_normal(m, om.triangle[i])).norm(), 1e-12);
    // Values go there and back.
    std::vector<int> ids(m.vertex_count());
    for (int v = 0; v < m.vertex_count(); ++v) ids[v] = v;
    EXPECT_EQ(to_mesh_order(to_canonical_order(ids, om), om), ids);
}

TEST(CanonicalOrder, TheOtherStartsAreIndependentOfTheFileToo) {
    // Start 1 numbers from the vertex farthest by edge paths from start 0's first vertex: on a
    // capsule along z, start 0 begins at one cap's pole, start 1 at the other's.
    const Mesh m = test::capsule(0.5, 3.0, 16);
    const test::Renumbered r = test::renumbered(m, 6);
    const CanonicalOrder o0 = canonical_order(m, 0), o1 = canonical_order(m, 1);
    const Vec3 first0 = m.positions[o0.vertex.front()], first1 = m.positions[o1.vertex.front()];
    EXPECT_GT(std::abs(first0.z() - first1.z()), 3.5);  // the two poles, 4 apart
    EXPECT_NEAR(first0.z() + first1.z(), 0.0, 1e-9);
    EXPECT_NE(o0.vertex, o1.vertex);
    const CanonicalOrder r1 = canonical_order(r.mesh, 1);
    const Mesh a = renumber_mesh(m, o1), b = renumber_mesh(r.mesh, r1);
    EXPECT_EQ(a.positions, b.positions);
    EXPECT_EQ(a.triangles, b.triangles);
    // Start 2: start 0's vertices shuffled, the same for the renumbered mesh; neighbours in it
    // are no longer neighbours on the surface (a random numbering's mean step).
    const CanonicalOrder o2 = canonical_order(m, 2), r2 = canonical_order(r.mesh, 2);
    EXPECT_EQ(renumber_mesh(m, o2).positions, renumber_mesh(r.mesh, r2).positions);
    EXPECT_EQ(renumber_mesh(m, o2).triangles, renumber_mesh(r.mesh, r2).triangles);
    std::vector<int> sorted2 = o2.vertex, sorted0 = o0.vertex;
    std::sort(sorted2.begin(), sorted2.end());
    std::sort(sorted0.begin(), sorted0.end());
    EXPECT_EQ(sorted2, sorted0);  // a permutation
    auto mean_step = [&](const CanonicalOrder& o) {
        double s = 0.0;
        for (size_t i = 1; i < o.vertex.size(); ++i)
            s += (m.positions[o.vertex[i]] - m.positions[o.vertex[i - 1]]).norm();
        return s / static_cast<double>(o.vertex.size() - 1);
    };
    EXPECT_GT(mean_step(o2), 3.0 * mean_step(o0));  // 2.66 against 0.58
}
