#include "analysis/test_shapes.h"

#include "segtransfer/analysis/mesh_topology.h"
#include "segtransfer/core/errors.h"
#include "segtransfer/transfer/auto_method.h"
#include "segtransfer/transfer/border_snap.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using namespace segtransfer;

namespace {

// A thick rod (radius 1, z in [0, 2]) and a thin one (radius 0.5, z in [2, 4]) joined by a flat
// step at z = 2, whose inner edge is a concave crease; closed by poles at both ends.
Mesh step_rod(int segments) {
    std::vector<std::pair<double, double>> profile = {{0.0, 0.0}};
    const double h = 2.0 * M_PI * 0.5 / segments;
    const int thick = static_cast<int>(std::round(2.0 / h));
    for (int i = 0; i <= thick; ++i) profile.push_back({2.0 * i / thick, 1.0});
    profile.push_back({2.0, 0.75});
    const int thin = static_cast<int>(std::round(2.0 / h));
    for (int i = 0; i <= thin; ++i) profile.push_back({2.0 + 2.0 * i / thin, 0.5});
    profile.push_back({4.0, 0.0});
    return test::revolve(profile, segments);
}

// Part 0 below `z` (by triangle centroid), part 1 above.
std::vector<int> split_at(const Mesh& m, double z) {
    std::vector<int> out(m.triangle_count());
    for (int t = 0; t < m.triangle_count(); ++t) out[t] = triangle_centroid(m, t).z() < z ? 0 : 1;
    return out;
}

}  // namespace

TEST(BorderSnap, ABorderNearACreaseMovesOntoIt) {
    const Mesh m = step_rod(48);
    const MeshTopology topo = build_topology(m);
    const std::vector<int> truth = split_at(m, 2.0 + 1e-9);
    const std::vector<int> carried = split_at(m, 2.12);  // 0.12 up the thin rod
    BorderSnapOptions options;
    options.enabled = true;
    Report report;
    const std::vector<int> snapped = snap_borders(m, topo, carried, options, report);
    EXPECT_LT(label_agreement(m, carried, truth), 0.985);
    EXPECT_GT(label_agreement(m, snapped, truth), 0.999);
    EXPECT_EQ(report.counter("border_snap.pairs"), 1.0);
    EXPECT_GT(report.counter("border_snap.moved_area_share"), 0.01);
    // staying weighs more than any cut: nothing moves
    options.stay_weight = 1e6;
    EXPECT_EQ(snap_borders(m, topo, carried, options, report), carried);
}

TEST(BorderSnap, ABorderOnAPlainRodOrOnTheCreaseStaysWhereItIs) {
    const Mesh rod = test::cylinder(0.5, 2.0, 48);
    const MeshTopology rod_topo = build_topology(rod);
    BorderSnapOptions options;
    options.enabled = true;
    Report report;
    const std::vector<int> plain = split_at(rod, 0.3);
    EXPECT_GT(label_agreement(rod, snap_borders(rod, rod_topo, plain, options, report), plain),
              0.995);
    const Mesh m = step_rod(48);
    const std::vector<int> on_crease = split_at(m, 2.0 + 1e-9);
    EXPECT_EQ(snap_borders(m, build_topology(m), on_crease, options, report), on_crease);
}

TEST(BorderSnap, ABorderNearAHolesRimDoesNotEscapeIntoTheHole) {
    // An open rod, its border 0.1 below the top rim: without the rim kept, the cheapest cut
    // would give the strip above the border away and end the part at the hole for free.
    const Mesh rod = test::cylinder(0.5, 2.0, 48, false);
    const MeshTopology topo = build_topology(rod);
    ASSERT_GT(topo.boundary_edge_count, 0);
    const std::vector<int> labels = split_at(rod, 1.9);
    BorderSnapOptions options;
    Report report;
    const std::vector<int> out = snap_borders(rod, topo, labels, options, report);
    auto top_area = [&](const std::vector<int>& l) {
        double area = 0.0;
        for (int t = 0; t < rod.triangle_count(); ++t)
            if (l[t] == 1) area += triangle_area(rod, t);
        return area;
    };
    // straightened onto a ring of edges, not given away
    EXPECT_GT(top_area(out), 0.7 * top_area(labels));
    EXPECT_GT(label_agreement(rod, out, labels), 0.98);
}

TEST(BorderSnap, UnlabelledTrianglesAndBadInputAreHandled) {
    const Mesh m = step_rod(32);
    const MeshTopology topo = build_topology(m);
    std::vector<int> labels = split_at(m, 2.12);
    for (int t = 0; t < 20; ++t) labels[t] = -1;  // about the bottom pole
    BorderSnapOptions options;
    Report report;
    const std::vector<int> out = snap_borders(m, topo, labels, options, report);
    for (int t = 0; t < 20; ++t) EXPECT_EQ(out[t], -1);
    EXPECT_THROW(snap_borders(m, topo, std::vector<int>(3, 0), options, report), InputError);
    for (const double band : {0.0, -1.0, std::numeric_limits<double>::quiet_NaN()}) {
        BorderSnapOptions bad;
        bad.band = band;
        EXPECT_THROW(snap_borders(m, topo, labels, bad, report), InputError) << band;
    }
    BorderSnapOptions bad;
    bad.convex_factor = 1.5;
    EXPECT_THROW(snap_borders(m, topo, labels, bad, report), InputError);
    bad = {};
    bad.stay_weight = -1.0;
    EXPECT_THROW(snap_borders(m, topo, labels, bad, report), InputError);
}
