// The watertight proxy: which path, that the proxy is one closed manifold piece, the labels'
// round trip, small pieces, the memory cap.

#include "analysis/test_shapes.h"
#include "fixtures/defects.h"
#include "fixtures/shapes.h"
#include "proxy/defect_intake.h"

#include "segtransfer/analysis/mesh_topology.h"
#include "segtransfer/core/errors.h"
#include "segtransfer/core/options.h"
#include "segtransfer/eval/metrics.h"
#include "segtransfer/mesh/intake.h"
#include "segtransfer/proxy/proxy.h"

#include <gtest/gtest.h>

#include <map>

namespace segtransfer {
namespace {

using proxy_tests::intake;

using fixtures::DefectKind;

// One piece, no open or non-manifold edge.
void expect_closed_manifold_piece(const Mesh& m) {
    ASSERT_GT(m.triangle_count(), 0);
    const MeshTopology topo = build_topology(m);
    EXPECT_EQ(topo.boundary_edge_count, 0);
    EXPECT_EQ(topo.nonmanifold_edge_count, 0);
    int used_components = 0;
    std::vector<char> seen(topo.component_count, 0);
    for (const auto& f : m.triangles)
        if (!seen[topo.vertex_component[f[0]]]) {
            seen[topo.vertex_component[f[0]]] = 1;
            ++used_components;
        }
    EXPECT_EQ(used_components, 1);
}

double total_area(const Mesh& m) {
    double a = 0;
    for (int t = 0; t < m.triangle_count(); ++t) a += triangle_area(m, t);
    return a;
}

// Area-weighted share of triangles where the labels agree.
double agreement(const Mesh& m, const std::vector<int>& a, const std::vector<int>& b) {
    double same = 0, all = 0;
    for (int t = 0; t < m.triangle_count(); ++t) {
        const double w = triangle_area(m, t);
        all += w;
        if (a[t] == b[t]) same += w;
    }
    return same / all;
}

struct Labelled {
    Mesh mesh;
    std::vector<int> tri;  // ground truth per triangle
    std::vector<std::string> names;
};

Labelled biped(int faces = 4000) {
    fixtures::ShapeParams p;
    p.target_faces = faces;
    const fixtures::Shape s = fixtures::make_shape(p);
    Labelled out;
    out.mesh = fixtures::to_mesh(s);
    out.tri = triangle_labels_from_polygons(out.mesh, s.labels.ids);
    out.names = s.labels.names;
    return out;
}

Labelled defective(const Labelled& clean, DefectKind kind, fixtures::DefectOptions o = {}) {
    const fixtures::DefectiveMesh d = fixtures::make_defective(clean.mesh, clean.tri, kind, o);
    Labelled out;
    out.mesh = intake(d.soup);
    out.tri = triangle_labels_from_polygons(out.mesh, d.labels);
    out.names = clean.names;
    return out;
}

int label_of(const std::vector<std::string>& names, const std::string& name) {
    for (size_t i = 0; i < names.size(); ++i)
        if (names[i] == name) return static_cast<int>(i);
    return -1;
}

TEST(Proxy, ClosedSphereNeedsNoProxy) {
    const Mesh sphere = test::sphere(1.0, 32);
    Report report;
    const Proxy p = make_proxy(sphere, {}, Progress(), report);
    EXPECT_FALSE(p.used);
    EXPECT_EQ(p.path, "input");
    EXPECT_NE(p.reason.find("one closed manifold piece"), std::string::npos) << p.reason;
    EXPECT_EQ(report.data()["proxy"]["path"], "input");
    EXPECT_TRUE(p.mesh.triangles.empty());
    // Labels pass through unchanged.
    std::vector<int> labels(sphere.triangle_count(), 1);
    EXPECT_EQ(proxy_labels_from_input(p, sphere, labels), labels);
}

// A dense closed input takes the volume proxy too (the skeleton analysis grows faster than
// linearly in the triangles), aimed at max_triangles; labels still round-trip.
TEST(Proxy, DenseClosedInputGetsACoarserVolumeProxy) {
    const Labelled b = biped(8000);
    ProxyOptions o;
    o.dense_triangles = 5000;
    o.min_triangles = 1000;
    o.max_triangles = 3000;
    Report report;
    const Proxy p = make_proxy(b.mesh, o, Progress(), report);
    ASSERT_TRUE(p.used);
    EXPECT_EQ(p.path, "volume");
    EXPECT_NE(p.reason.find("more than proxy.dense_triangles (5000)"), std::string::npos) << p.reason;
    EXPECT_LT(p.mesh.triangle_count(), 0.6 * b.mesh.triangle_count());
    const std::vector<int> back =
        input_labels_from_proxy(p, b.mesh, proxy_labels_from_input(p, b.mesh, b.tri));
    int same = 0;
    for (size_t t = 0; t < back.size(); ++t) same += back[t] == b.tri[t];
    EXPECT_GT(same, 0.95 * b.mesh.triangle_count());
    // at or below the threshold, and with 0, the input itself
    for (int dense : {0, b.mesh.triangle_count()}) {
        o.dense_triangles = dense;
        Report r;
        EXPECT_EQ(make_proxy(b.mesh, o, Progress(), r).path, "input") << dense;
    }
}

TEST(Proxy, CapsuleWithHoleGetsClosedVolumeProxy) {
    const Mesh capsule = test::capsule(0.3, 0.7, 32);
    Mesh open = capsule;
    open.triangles.clear();
    for (const auto& f : capsule.triangles) {
        const Vec3 c = (capsule.positions[f[0]] + capsule.positions[f[1]] + capsule.positions[f[2]]) / 3;
        if (c.z() < 0.85) open.triangles.push_back(f);  // the top cap is cut off
    }
    open.triangle_polygon.assign(open.triangles.size(), 0);
    for (size_t t = 0; t < open.triangles.size(); ++t) open.triangle_polygon[t] = static_cast<int>(t);
    open.polygon_count = open.triangle_count();
    Report report;
    ProxyOptions volume;  // the hole is small enough for the repaired path (tested below)
    volume.repair = false;
    const Proxy p = make_proxy(open, volume, Progress(), report);
    EXPECT_TRUE(p.used);
    EXPECT_EQ(p.path, "volume");
    EXPECT_NE(p.reason.find("open boundary edges"), std::string::npos) << p.reason;
    EXPECT_EQ(p.holes_closed, 1);
    EXPECT_TRUE(report.has("proxy_volume"));
    expect_closed_manifold_piece(p.mesh);
    // A solid capsule, not a thin shell of the open one (twice the area): its area is that of
    // the capsule grown by the half thickness the volume adds (0.75 voxel; the default voxel
    // aims at proxy.min_triangles here, coarser than voxel_ratio).
    const double r = 0.3, length = 1.4, d = 0.5 * ProxyOptions{}.min_thickness * p.voxel_size;
    const double kPi = 3.14159265358979;
    const double exact = 2 * kPi * r * length + 4 * kPi * r * r;
    const double grown = (2 * kPi * (r + d) * length + 4 * kPi * (r + d) * (r + d)) *
                         total_area(capsule) / exact;  // with the tessellation's shortfall
    EXPECT_NEAR(total_area(p.mesh), grown, 0.03 * grown);
    EXPECT_GT(p.voxel_size, ProxyOptions{}.voxel_ratio * bounding_box_diagonal(open));
    EXPECT_NEAR(p.mesh.triangle_count(), ProxyOptions{}.min_triangles,
                0.2 * ProxyOptions{}.min_triangles);
}

// The capsule with its top cap cut off (an open neckline), as CapsuleWithHoleGetsClosedVolumeProxy.
Mesh open_capsule(const Mesh& capsule, double cut_z) {
    Mesh open = capsule;
    open.triangles.clear();
    for (const auto& f : capsule.triangles) {
        const Vec3 c = (capsule.positions[f[0]] + capsule.positions[f[1]] + capsule.positions[f[2]]) / 3;
        if (c.z() < cut_z) open.triangles.push_back(f);
    }
    open.triangle_polygon.resize(open.triangles.size());
    std::iota(open.triangle_polygon.begin(), open.triangle_polygon.end(), 0);
    open.polygon_count = open.triangle_count();
    return open;
}

TEST(Proxy, SmallHoleIsRepairedWithRingsKeepingTheInputTriangles) {
    const Mesh capsule = test::capsule(0.3, 0.7, 32);
    const Mesh open = open_capsule(capsule, 0.85);
    Report report;
    const Proxy p = make_proxy(open, {}, Progress(), report);
    ASSERT_EQ(p.path, "repaired") << p.reason;
    EXPECT_NE(p.reason.find("1 holes closed"), std::string::npos) << p.reason;
    EXPECT_EQ(p.holes_closed, 1);
    EXPECT_EQ(report.data()["proxy"]["holes_closed"], 1);
    EXPECT_FALSE(report.has("proxy_volume"));
    expect_closed_manifold_piece(p.mesh);
    // Every input triangle is in the proxy as it was; the rest closes the hole.
    ASSERT_EQ(p.proxy_from_input.size(), static_cast<size_t>(p.mesh.triangle_count()));
    int copied = 0;
    for (int t = 0; t < p.mesh.triangle_count(); ++t) {
        const int from = p.proxy_from_input[t];
        if (from < 0) continue;
        ++copied;
        for (int k = 0; k < 3; ++k)
            EXPECT_EQ(p.mesh.positions[p.mesh.triangles[t][k]], open.positions[open.triangles[from][k]]);
    }
    EXPECT_EQ(copied, open.triangle_count());
    // The patch is about the cut-off cap's area (a flat disc of the neck's radius, not a spike),
    // in triangles no longer than a few of the mesh's edges (rings, not one fan of spokes).
    const double patch = total_area(p.mesh) - total_area(open);
    const double disc = 3.14159265358979 * 0.3 * 0.3;
    EXPECT_NEAR(patch, disc, 0.35 * disc);
    double mean_edge = 0.0, longest_patch_edge = 0.0;
    for (const auto& f : open.triangles)
        for (int k = 0; k < 3; ++k) mean_edge += (open.positions[f[k]] - open.positions[f[(k + 1) % 3]]).norm();
    mean_edge /= 3.0 * open.triangle_count();
    for (int t = 0; t < p.mesh.triangle_count(); ++t)
        if (p.proxy_from_input[t] < 0)
            for (int k = 0; k < 3; ++k)
                longest_patch_edge = std::max(longest_patch_edge,
                                              (p.mesh.positions[p.mesh.triangles[t][k]] -
                                               p.mesh.positions[p.mesh.triangles[t][(k + 1) % 3]]).norm());
    EXPECT_LT(longest_patch_edge, 3.0 * mean_edge);
    // Labels: copied both ways on the input's triangles.
    std::vector<int> labels(open.triangle_count());
    for (int t = 0; t < open.triangle_count(); ++t) labels[t] = open.positions[open.triangles[t][0]].z() > 0 ? 1 : 0;
    const auto on_proxy = proxy_labels_from_input(p, open, labels);
    for (int t = 0; t < p.mesh.triangle_count(); ++t) {
        if (p.proxy_from_input[t] >= 0) EXPECT_EQ(on_proxy[t], labels[p.proxy_from_input[t]]);
        else EXPECT_EQ(on_proxy[t], 1) << "the patch closes the top";
    }
    EXPECT_EQ(input_labels_from_proxy(p, open, on_proxy), labels);
}

TEST(Proxy, LargeOpeningsAndRepairOffTakeTheVolume) {
    const Mesh capsule = test::capsule(0.3, 0.7, 32);
    // Half the capsule cut away: its fan would cover far more than repair_hole_share.
    Report r1;
    const Proxy half = make_proxy(open_capsule(capsule, 0.0), {}, Progress(), r1);
    EXPECT_EQ(half.path, "volume");
    EXPECT_NE(half.reason.find("proxy.repair_hole_share"), std::string::npos) << half.reason;
    ProxyOptions strict;
    strict.repair_hole_share = 0.0;
    Report r2;
    EXPECT_EQ(make_proxy(open_capsule(capsule, 0.85), strict, Progress(), r2).path, "volume");
    ProxyOptions bad;
    bad.repair_hole_share = 1.5;
    Report r3;
    EXPECT_THROW(make_proxy(capsule, bad, Progress(), r3), InputError);
}

TEST(Proxy, FinsAreDroppedAndTheirLabelComesFromTheBody) {
    const Labelled clean = biped(3000);
    const Labelled d = defective(clean, DefectKind::NonManifold);
    Report report;
    const Proxy p = make_proxy(d.mesh, {}, Progress(), report);
    ASSERT_EQ(p.path, "repaired") << p.reason;
    EXPECT_EQ(p.fins_removed, fixtures::DefectOptions{}.fins);
    EXPECT_EQ(p.holes_closed, 0);
    EXPECT_EQ(report.data()["proxy"]["fins_removed"], p.fins_removed);
    // Without the fins it is the clean mesh, triangle for triangle.
    EXPECT_EQ(p.mesh.triangle_count(), clean.mesh.triangle_count());
    EXPECT_EQ(p.mesh.vertex_count(), clean.mesh.vertex_count());
    expect_closed_manifold_piece(p.mesh);
    const auto back = input_labels_from_proxy(p, d.mesh, proxy_labels_from_input(p, d.mesh, d.tri));
    EXPECT_GE(agreement(d.mesh, back, d.tri), 0.99);
}

TEST(Proxy, TwoOverlappingPiecesBecomeOne) {
    const Mesh body = test::sphere(0.5, 32);
    const Mesh arm = test::transformed(test::capsule(0.15, 0.4, 24),
                                       Eigen::Matrix3d::Identity(), Vec3(0, 0, 0.8), 1.0);
    const Mesh both = test::joined(body, arm);
    Report report;
    const Proxy p = make_proxy(both, {}, Progress(), report);
    EXPECT_EQ(p.path, "volume");
    EXPECT_NE(p.reason.find("2 pieces"), std::string::npos) << p.reason;
    EXPECT_EQ(p.small_piece_count(), 0);
    EXPECT_EQ(p.pieces_dropped, 0);
    expect_closed_manifold_piece(p.mesh);
}

TEST(Proxy, FarApartPiecesKeepTheLargest) {
    const Mesh a = test::sphere(0.5, 32);
    const Mesh b = test::transformed(test::sphere(0.4, 32), Eigen::Matrix3d::Identity(),
                                     Vec3(3, 0, 0), 1.0);
    const Mesh both = test::joined(a, b);
    Report report;
    const Proxy p = make_proxy(both, {}, Progress(), report);
    EXPECT_EQ(p.path, "volume");
    EXPECT_EQ(p.pieces_dropped, 1);
    EXPECT_TRUE(report.has("proxy_pieces_dropped"));
    expect_closed_manifold_piece(p.mesh);
    // Labels of the dropped piece still come back (from the nearest proxy surface).
    std::vector<int> labels(both.triangle_count(), 0);
    for (int t = a.triangle_count(); t < both.triangle_count(); ++t) labels[t] = 1;
    const auto back = input_labels_from_proxy(p, both, proxy_labels_from_input(p, both, labels));
    for (int v : back) EXPECT_GE(v, 0);
}

// Regression (corpus components_500): an object made only of small pieces has no body; every
// piece used to be relabelled from the largest one.
TEST(Proxy, ManySmallPiecesWithoutABodyAreAllKept) {
    Mesh many = test::sphere(0.1, 8);
    for (int k = 1; k < 60; ++k)
        many = test::joined(many, test::transformed(test::sphere(0.1, 8), Eigen::Matrix3d::Identity(),
                                                    Vec3(0.5 * (k % 8), 0.5 * (k / 8), 0), 1.0));
    const Proxy pieces = find_pieces(many, {});
    EXPECT_EQ(pieces.small_piece_count(), 0);
    std::vector<int> labels(many.triangle_count());
    for (int t = 0; t < many.triangle_count(); ++t) labels[t] = t % 7;
    const std::vector<int> before = labels;
    relabel_small_pieces(pieces, many, labels);
    EXPECT_EQ(labels, before);
    // With a body holding most of the area the same pieces are small ones.
    const Mesh with_body = test::joined(test::sphere(3.0, 48), many);
    EXPECT_EQ(find_pieces(with_body, {}).small_piece_count(), 60);
}

TEST(Proxy, QuadMeshWithSplitSeamsIsWelded) {
    const Labelled clean = biped(3000);
    fixtures::DefectOptions o;
    o.seam_planes = 3;
    const Labelled seams = defective(defective(clean, DefectKind::Seams, o), DefectKind::Quads);
    EXPECT_FALSE(seams.mesh.stats.is_triangle_input);
    EXPECT_GT(seams.mesh.stats.components, 1);
    Report report;
    const Proxy p = make_proxy(seams.mesh, {}, Progress(), report);
    EXPECT_EQ(p.path, "welded");
    EXPECT_GT(p.welded_vertices, 0);
    EXPECT_NE(p.reason.find("duplicated vertices"), std::string::npos) << p.reason;
    expect_closed_manifold_piece(p.mesh);
    EXPECT_FALSE(report.has("proxy_volume"));
    // The welded proxy is the input triangle for triangle: labels round-trip exactly.
    const auto back = input_labels_from_proxy(p, seams.mesh, proxy_labels_from_input(p, seams.mesh, seams.tri));
    EXPECT_EQ(back, seams.tri);

    // Forced through the volume, the same input gives a closed piece too.
    ProxyOptions volume;
    volume.mode = "volume";
    Report r2;
    const Proxy v = make_proxy(seams.mesh, volume, Progress(), r2);
    EXPECT_EQ(v.path, "volume");
    expect_closed_manifold_piece(v.mesh);
}

TEST(Proxy, LabelsRoundTripThroughTheVolume) {
    const Labelled clean = biped(4000);
    ProxyOptions volume;
    volume.mode = "volume";
    Report report;
    const Proxy p = make_proxy(clean.mesh, volume, Progress(), report);
    ASSERT_EQ(p.path, "volume");
    expect_closed_manifold_piece(p.mesh);
    const auto on_proxy = proxy_labels_from_input(p, clean.mesh, clean.tri);
    ASSERT_EQ(static_cast<int>(on_proxy.size()), p.mesh.triangle_count());
    const auto back = input_labels_from_proxy(p, clean.mesh, on_proxy);
    EXPECT_GE(agreement(clean.mesh, back, clean.tri), 0.98);
}

TEST(Proxy, EveryDefectKindGetsAClosedProxyAndRoundTrips) {
    const Labelled clean = biped(3000);
    const std::map<DefectKind, std::string> expected_path = {
        {DefectKind::Quads, "input"},  {DefectKind::Density, "input"},
        {DefectKind::Seams, "welded"}, {DefectKind::Pieces, "welded"},
        {DefectKind::Hole, "repaired"},  {DefectKind::NonManifold, "repaired"},
        {DefectKind::All, "repaired"}};
    for (DefectKind kind : fixtures::defect_kinds()) {
        SCOPED_TRACE(fixtures::defect_name(kind));
        const Labelled d = defective(clean, kind);
        Report report;
        const Proxy p = make_proxy(d.mesh, {}, Progress(), report);
        EXPECT_EQ(p.path, expected_path.at(kind)) << p.reason;
        EXPECT_EQ(report.data()["proxy"]["path"], p.path);
        if (p.used) expect_closed_manifold_piece(p.mesh);
        const auto back = input_labels_from_proxy(p, d.mesh, proxy_labels_from_input(p, d.mesh, d.tri));
        EXPECT_GE(agreement(d.mesh, back, d.tri), 0.98);
    }
}

TEST(Proxy, SmallEyesTakeTheBodyLabelAroundThem) {
    const Labelled clean = biped(3000);
    const int head = label_of(clean.names, "head");
    ASSERT_GE(head, 0);
    fixtures::DefectOptions o;
    o.piece_label = head;
    o.buttons = 0;
    const fixtures::DefectiveMesh d = fixtures::make_defective(clean.mesh, clean.tri, DefectKind::Pieces, o);
    ASSERT_GT(d.eye_polygons, 0);
    const Mesh mesh = intake(d.soup);
    // The eyes come unlabelled (or wrongly labelled): the proxy path must give them the head.
    std::vector<int> polygon_labels = d.labels;
    const int first_eye = static_cast<int>(polygon_labels.size()) - d.eye_polygons;
    for (size_t i = first_eye; i < polygon_labels.size(); ++i) polygon_labels[i] = i % 2 ? -1 : 0;
    const auto tri = triangle_labels_from_polygons(mesh, polygon_labels);
    Report report;
    const Proxy p = make_proxy(mesh, {}, Progress(), report);
    EXPECT_EQ(p.small_piece_count(), 2);
    EXPECT_EQ(report.data()["proxy"]["small_pieces"], 2);
    const auto back = input_labels_from_proxy(p, mesh, proxy_labels_from_input(p, mesh, tri));
    int eye_triangles = 0;
    for (int t = 0; t < mesh.triangle_count(); ++t)
        if (mesh.triangle_polygon[t] >= first_eye) {
            ++eye_triangles;
            EXPECT_EQ(back[t], head) << "eye triangle " << t;
        }
    EXPECT_GT(eye_triangles, 100);

    // relabel_small_pieces does the same on labels made for the input itself.
    std::vector<int> direct = tri;
    relabel_small_pieces(p, mesh, direct);
    for (int t = 0; t < mesh.triangle_count(); ++t)
        if (mesh.triangle_polygon[t] >= first_eye) {
            EXPECT_EQ(direct[t], head);
        }
}

TEST(Proxy, VolumeProxySizeFollowsTheInput) {
    // About as many proxy triangles as the input has, within [min_triangles, max_triangles]:
    // a 3k-face input gets about min_triangles, a 20k one about 20k, a 50k one max_triangles.
    ProxyOptions o;
    o.mode = "volume";
    o.min_triangles = 6000;
    o.max_triangles = 15000;
    for (const auto& [faces, aim] : std::vector<std::pair<int, int>>{{3000, 6000}, {10000, 10000}, {50000, 15000}}) {
        SCOPED_TRACE(faces);
        const Labelled b = biped(faces);
        Report report;
        const Proxy p = make_proxy(b.mesh, o, Progress(), report);
        expect_closed_manifold_piece(p.mesh);
        EXPECT_NEAR(p.target_triangles, aim, 0.05 * aim);
        EXPECT_EQ(report.data()["proxy"]["target_triangles"], p.target_triangles);
        EXPECT_NEAR(p.mesh.triangle_count(), aim, 0.2 * aim);
        const auto back = input_labels_from_proxy(p, b.mesh, proxy_labels_from_input(p, b.mesh, b.tri));
        EXPECT_GE(agreement(b.mesh, back, b.tri), 0.98);
    }
    // max_triangles = 0: the voxel is voxel_ratio x diagonal, whatever the size.
    o.max_triangles = 0;
    const Labelled small = biped(3000);
    Report r;
    const Proxy fine = make_proxy(small.mesh, o, Progress(), r);
    EXPECT_EQ(fine.target_triangles, 0);
    EXPECT_NEAR(fine.voxel_size, o.voxel_ratio * bounding_box_diagonal(small.mesh), 0.01 * fine.voxel_size);
}

TEST(Proxy, BodyWithoutSmallPiecesLeavesOutTheEyes) {
    const Labelled clean = biped(3000);
    const Labelled d = defective(clean, DefectKind::Pieces);
    const Proxy pieces = find_pieces(d.mesh, {});
    ASSERT_GT(pieces.small_piece_count(), 0);
    Mesh body;
    std::vector<int> kept;
    ASSERT_TRUE(body_without_small_pieces(pieces, d.mesh, body, kept));
    ASSERT_EQ(static_cast<int>(kept.size()), body.triangle_count());
    EXPECT_EQ(body.triangle_count(), clean.mesh.triangle_count());  // what the defect added, gone
    EXPECT_EQ(body.vertex_count(), clean.mesh.vertex_count());
    for (int t = 0; t < body.triangle_count(); ++t) {
        EXPECT_FALSE(pieces.piece_small[pieces.input_piece[kept[t]]]);
        for (int k = 0; k < 3; ++k)
            EXPECT_EQ(body.positions[body.triangles[t][k]], d.mesh.positions[d.mesh.triangles[kept[t]][k]]);
        EXPECT_LT(body.triangle_polygon[t], body.polygon_count);
    }
    // Nothing small: no copy, the input itself is the body.
    EXPECT_FALSE(body_without_small_pieces(find_pieces(clean.mesh, {}), clean.mesh, body, kept));
    EXPECT_TRUE(body.triangles.empty());
    EXPECT_TRUE(kept.empty());
}

TEST(Proxy, MemoryCapIsHonoured) {
    const Labelled clean = biped(20000);
    ProxyOptions o;
    o.mode = "volume";
    o.max_triangles = 0;  // the finest voxel, voxel_ratio x diagonal: a grid worth capping
    Report r1;
    const Proxy free = make_proxy(clean.mesh, o, Progress(), r1);
    EXPECT_FALSE(free.memory_capped);
    EXPECT_NEAR(free.voxel_size, o.voxel_ratio * bounding_box_diagonal(clean.mesh),
                0.01 * free.voxel_size);
    o.memory_mb = 0.25 * free.grid_mb;
    Report r2;
    const Proxy capped = make_proxy(clean.mesh, o, Progress(), r2);
    EXPECT_TRUE(capped.memory_capped);
    EXPECT_LE(capped.grid_mb, o.memory_mb);
    EXPECT_GT(capped.voxel_size, 1.5 * free.voxel_size);
    EXPECT_EQ(r2.data()["proxy"]["memory_capped"], true);
    expect_closed_manifold_piece(capped.mesh);
}

TEST(Proxy, ThinOpenSheetGetsAShell) {
    // An open square sheet (no inside at all) still gives a closed piece, about two sheets' area.
    Mesh sheet;
    const int n = 20;
    for (int i = 0; i <= n; ++i)
        for (int j = 0; j <= n; ++j) sheet.positions.emplace_back(double(i) / n, double(j) / n, 0.0);
    for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) {
            const int a = i * (n + 1) + j;
            sheet.triangles.push_back({a, a + n + 1, a + n + 2});
            sheet.triangles.push_back({a, a + n + 2, a + 1});
        }
    for (int t = 0; t < sheet.triangle_count(); ++t) sheet.triangle_polygon.push_back(t);
    sheet.polygon_count = sheet.triangle_count();
    Report report;
    const Proxy p = make_proxy(sheet, {}, Progress(), report);
    EXPECT_EQ(p.path, "volume");
    expect_closed_manifold_piece(p.mesh);
    EXPECT_NEAR(total_area(p.mesh), 2.0, 0.3);
}

TEST(Proxy, OptionsHaveAJsonFormAndAreChecked) {
    ProxyOptions o;
    apply_options(o, nlohmann::json{{"voxel_ratio", 0.01}, {"mode", "never"}}, "proxy");
    EXPECT_DOUBLE_EQ(o.voxel_ratio, 0.01);
    EXPECT_EQ(o.mode, "never");
    EXPECT_THROW(apply_options(o, nlohmann::json{{"voxels", 3}}, "proxy"), InputError);
    const Mesh sphere = test::sphere(1.0, 16);
    Report r;
    ProxyOptions bad;
    bad.mode = "sometimes";
    EXPECT_THROW(make_proxy(sphere, bad, Progress(), r), InputError);
    bad = {};
    bad.voxel_ratio = 0;
    EXPECT_THROW(make_proxy(sphere, bad, Progress(), r), InputError);
    bad = {};
    bad.min_triangles = 30000;  // above max_triangles
    EXPECT_THROW(make_proxy(sphere, bad, Progress(), r), InputError);
    bad = {};
    bad.max_triangles = -1;
    EXPECT_THROW(make_proxy(sphere, bad, Progress(), r), InputError);
    // "never" keeps even a broken input as it is, and says why.
    Mesh open = sphere;
    open.triangles.pop_back();
    ProxyOptions never;
    never.mode = "never";
    const Proxy p = make_proxy(open, never, Progress(), r);
    EXPECT_FALSE(p.used);
    EXPECT_NE(p.reason.find("open boundary"), std::string::npos) << p.reason;
}

TEST(Proxy, CancelledBeforeTheVolumeStops) {
    const Labelled clean = biped(2000);
    auto token = std::make_shared<CancelToken>();
    token->cancel();
    ProxyOptions o;
    o.mode = "volume";
    Report r;
    EXPECT_THROW(make_proxy(clean.mesh, o, Progress({}, token), r), CancelledError);
}

}  // namespace
}  // namespace segtransfer
