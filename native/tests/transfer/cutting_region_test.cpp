#include "analysis/test_shapes.h"
#include "fixtures/shapes.h"
#include "transfer/transfer_checks.h"

#include "segtransfer/transfer/association.h"
#include "segtransfer/transfer/boundaries.h"
#include "segtransfer/transfer/cutting_region.h"
#include "segtransfer/transfer/cylinder_param.h"
#include "segtransfer/transfer/skeleton_method.h"

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

using namespace segtransfer;

namespace {

// Per-triangle labels: 1 where the centroid lies on the +normal side of the plane.
std::vector<int> plane_labels(const Mesh& m, const Vec3& point, const Vec3& normal) {
    std::vector<int> out(m.triangle_count());
    for (int t = 0; t < m.triangle_count(); ++t)
        out[t] = (triangle_centroid(m, t) - point).dot(normal) > 0.0 ? 1 : 0;
    return out;
}

Skeleton skeleton_of(const Mesh& m, const std::vector<std::vector<Vec3>>& chains) {
    return test::polyline_skeleton(m, chains, 0.1);
}

double jaccard(const std::vector<int>& a, const std::vector<int>& b) {
    std::set<int> sa(a.begin(), a.end()), sb(b.begin(), b.end()), u = sa;
    u.insert(sb.begin(), sb.end());
    int common = 0;
    for (int x : sa) common += sb.count(x) ? 1 : 0;
    return u.empty() ? 0.0 : static_cast<double>(common) / u.size();
}

const Eigen::Matrix3d kTurn =
    (Eigen::AngleAxisd(0.9, Vec3(1, 2, -1).normalized()) * Eigen::AngleAxisd(0.4, Vec3::UnitZ()))
        .toRotationMatrix();

}  // namespace

TEST(ConsistentFrames, CarryATiltedNormalThroughARotationOfTheSkeleton) {
    // A three-armed star; the target is the same star turned, scaled and moved.
    const Mesh m = test::sphere(0.3, 16);
    const std::vector<std::vector<Vec3>> star = {
        {Vec3(0, 0, 0), Vec3(2, 0, 0)}, {Vec3(0, 0, 0), Vec3(0, 1.5, 0)}, {Vec3(0, 0, 0), Vec3(-1, -1, 0.5)}};
    std::vector<std::vector<Vec3>> moved;
    const Vec3 shift(3, -1, 2);
    for (const auto& chain : star) {
        moved.push_back({});
        for (const Vec3& p : chain) moved.back().push_back(1.4 * (kTurn * p) + shift);
    }
    const Skeleton s = skeleton_of(m, star), t = skeleton_of(m, moved);
    std::vector<SkeletonPath> sp, tp;
    for (size_t l = 0; l < 3; ++l) {
        sp.push_back(make_skeleton_path(s, s.links[l].nodes));
        tp.push_back(make_skeleton_path(t, t.links[l].nodes));
    }
    CuttingRegionOptions o;
    const FramePair f = consistent_frames(s, sp[0], 0.6, t, tp[0], 0.6, {{sp[1], tp[1]}, {sp[2], tp[2]}}, o);
    EXPECT_TRUE(f.constrained);
    EXPECT_LT((f.target.origin - (1.4 * (kTurn * f.source.origin) + shift)).norm(), 1e-9);
    EXPECT_LT((f.target.axes - kTurn * f.source.axes).norm(), 1e-6);
    const Vec3 n = Vec3(0.5, 0.7, -0.2).normalized();
    EXPECT_LT((transfer_normal(n, f) - kTurn * n).norm(), 1e-6);
    // Without the other arms the roll about the link is free: the smallest rotation is used
    // and the result says so.
    const FramePair g = consistent_frames(s, sp[0], 0.6, t, tp[0], 0.6, {}, o);
    EXPECT_FALSE(g.constrained);
    EXPECT_LT((g.target.axes.col(0) - kTurn * g.source.axes.col(0)).norm(), 1e-6);
}

TEST(CuttingRegion, RingOnACapsuleIsABandAroundItsBoundary) {
    const Mesh m = test::capsule(0.5, 2.0, 64);
    const MeshTopology topo = build_topology(m);
    Report report;
    const auto labels = plane_labels(m, Vec3(0, 0, 0.4), Vec3::UnitZ());
    const BoundarySet bs = extract_boundaries(m, topo, labels, BoundaryOptions{}, report);
    ASSERT_EQ(bs.boundaries.size(), 1u);
    const Boundary& b = bs.boundaries[0];
    const Skeleton s = skeleton_of(m, {{Vec3(0, 0, -2.4), Vec3(0, 0, 2.4)}});
    const SkeletonPath path = make_skeleton_path(s, s.links[0].nodes);
    const double ratio = path_ratio_of(s, path, b.plane.centroid);
    const FramePair f = consistent_frames(s, path, ratio, s, path, ratio, {}, CuttingRegionOptions{});
    const RayMesh rm(m, topo);
    const CuttingRegion r = source_cutting_region(rm, s, path, f.source.origin, f.source, b,
                                                  CuttingRegionOptions{}, report, "boundary 0");
    ASSERT_TRUE(r.ok) << report.to_json().dump();
    EXPECT_EQ(r.samples.size(), 16u);
    // Mid-limb, the samples are where the plane meets the surface: on the ring.
    for (const Vec3& p : r.samples) {
        EXPECT_NEAR(p.z(), b.plane.centroid.z(), 2.0 * topo.mean_edge_length);
        EXPECT_NEAR(std::hypot(p.x(), p.y()), 0.5, 0.02);
    }
    // The band holds the loop and its one ring, stays near it, and is a cylinder.
    std::set<int> band(r.triangles.begin(), r.triangles.end());
    for (int v : b.loop)
        for (int k = topo.vertex_triangle_start[v]; k < topo.vertex_triangle_start[v + 1]; ++k)
            EXPECT_TRUE(band.count(topo.vertex_triangles[k]));
    for (int t : r.triangles) EXPECT_LT(std::abs(triangle_centroid(m, t).z() - 0.4), 0.3);
    EXPECT_LT(r.triangles.size(), m.triangles.size() / 4);
    const CylinderParam p = parameterize_cylinder(m, r.triangles, -1, CylinderOptions{}, report);
    EXPECT_TRUE(p.ok) << report.to_json().dump();
}

TEST(CuttingRegion, TargetBandOfATurnedScaledCopyIsTheImageOfTheSourceBand) {
    // A tilted boundary on a bent-free capsule; the target is the capsule turned about an axis
    // across it (so the smallest rotation of the link direction is the turn itself) and scaled.
    const Mesh m = test::capsule(0.5, 2.0, 64);
    const Eigen::Matrix3d turn = Eigen::AngleAxisd(1.2, Vec3::UnitX()).toRotationMatrix();
    const double scale = 1.3;
    const Mesh tm = test::transformed(m, turn, Vec3(1, 2, 3), scale);
    const MeshTopology stopo = build_topology(m), ttopo = build_topology(tm);
    Report report;
    const Vec3 tilt = Vec3(0, std::sin(0.5), std::cos(0.5));
    const BoundarySet bs = extract_boundaries(m, stopo, plane_labels(m, Vec3(0, 0, 0.5), tilt),
                                              BoundaryOptions{}, report);
    ASSERT_EQ(bs.boundaries.size(), 1u);
    const Boundary& b = bs.boundaries[0];
    const Vec3 a0(0, 0, -2.4), a1(0, 0, 2.4);
    const Skeleton s = skeleton_of(m, {{a0, a1}});
    const Skeleton t = skeleton_of(tm, {{scale * (turn * a0) + Vec3(1, 2, 3), scale * (turn * a1) + Vec3(1, 2, 3)}});
    const SkeletonPath sp = make_skeleton_path(s, s.links[0].nodes), tp = make_skeleton_path(t, t.links[0].nodes);
    const BoundaryLink bl = locate_on_link(b.plane, s, 0);
    ASSERT_TRUE(bl.crossed);
    const double ratio = path_ratio_of(s, sp, bl.point.position);
    CuttingRegionOptions o;
    const FramePair f = consistent_frames(s, sp, ratio, t, tp, ratio, {}, o);
    const Vec3 nt = transfer_normal(b.plane.normal, f);
    EXPECT_LT((nt - turn * b.plane.normal).norm(), 1e-6);
    const RayMesh srm(m, stopo), trm(tm, ttopo);
    const CuttingRegion sr = source_cutting_region(srm, s, sp, f.source.origin, f.source, b, o, report, "b");
    ASSERT_TRUE(sr.ok) << report.to_json().dump();
    const CuttingRegion tr = target_cutting_region(trm, t, tp, f.target.origin, nt, f.target, sr, scale,
                                                   sr.expansion * scale, o, report, "b");
    ASSERT_TRUE(tr.ok) << report.to_json().dump();
    // Same triangulation: the target band holds the image of the source boundary and its one
    // ring (dual paths between the samples may take other, equally short, routes on this
    // regular mesh, so the bands are not identical).
    auto held = [&](const CuttingRegion& r) {
        const std::set<int> band(r.triangles.begin(), r.triangles.end());
        int in = 0, all = 0;
        for (int v : b.loop)
            for (int k = stopo.vertex_triangle_start[v]; k < stopo.vertex_triangle_start[v + 1]; ++k)
                ++all, in += band.count(stopo.vertex_triangles[k]) ? 1 : 0;
        return static_cast<double>(in) / all;
    };
    EXPECT_GT(held(tr), 0.95);
    EXPECT_GT(jaccard(sr.triangles, tr.triangles), 0.7);
    // The untilted normal gives a band that misses much of the tilted boundary.
    const CuttingRegion wrong = target_cutting_region(trm, t, tp, f.target.origin, turn * Vec3::UnitZ(),
                                                      f.target, sr, scale, sr.expansion * scale, o,
                                                      report, "b");
    ASSERT_TRUE(wrong.ok);
    EXPECT_LT(held(wrong), 0.8);
}

TEST(CuttingRegion, BentTubeBoundaryAtTheBendGivesABand) {
    // A tube bent by 90 degrees (open ends), the boundary across the bend.
    std::vector<Vec3> centre;
    for (int i = 0; i <= 20; ++i) centre.push_back(Vec3(0, 0, -2.0 + 2.0 * i / 20));
    for (int i = 1; i <= 30; ++i) {
        const double a = 0.5 * M_PI * i / 30;
        centre.push_back(Vec3(1.0 - std::cos(a), 0, std::sin(a)));
    }
    for (int i = 1; i <= 20; ++i) centre.push_back(Vec3(1.0 + 2.0 * i / 20, 0, 1.0));
    const int seg = 48;
    const double r = 0.3;
    Mesh m;
    for (size_t i = 0; i < centre.size(); ++i) {
        const Vec3 tangent = (centre[std::min(i + 1, centre.size() - 1)] - centre[i == 0 ? 0 : i - 1]).normalized();
        const Vec3 u = Vec3::UnitY(), w = tangent.cross(u).normalized();
        for (int k = 0; k < seg; ++k) {
            const double a = 2.0 * M_PI * k / seg;
            m.positions.push_back(centre[i] + r * (std::cos(a) * w + std::sin(a) * u));
        }
    }
    for (int i = 0; i + 1 < static_cast<int>(centre.size()); ++i)
        for (int k = 0; k < seg; ++k) {
            const int a = i * seg + k, b = i * seg + (k + 1) % seg, c = a + seg, d = b + seg;
            m.triangles.push_back({a, b, d});
            m.triangles.push_back({a, d, c});
        }
    m.triangle_polygon.resize(m.triangles.size());
    for (size_t t = 0; t < m.triangles.size(); ++t) m.triangle_polygon[t] = static_cast<int>(t);
    m.polygon_count = m.triangle_count();
    const MeshTopology topo = build_topology(m);
    // Label by the ring index: the boundary sits in the middle of the bend.
    std::vector<int> labels(m.triangle_count());
    for (int t = 0; t < m.triangle_count(); ++t) labels[t] = m.triangles[t][0] / seg >= 35 ? 1 : 0;
    Report report;
    const BoundarySet bs = extract_boundaries(m, topo, labels, BoundaryOptions{}, report);
    ASSERT_EQ(bs.boundaries.size(), 1u);
    const Skeleton s = skeleton_of(m, {centre});
    const SkeletonPath path = make_skeleton_path(s, s.links[0].nodes);
    const double ratio = path_ratio_of(s, path, bs.boundaries[0].plane.centroid);
    const FramePair f = consistent_frames(s, path, ratio, s, path, ratio, {}, CuttingRegionOptions{});
    const RayMesh rm(m, topo);
    const CuttingRegion cr = source_cutting_region(rm, s, path, f.source.origin, f.source,
                                                   bs.boundaries[0], CuttingRegionOptions{}, report, "b");
    ASSERT_TRUE(cr.ok) << report.to_json().dump();
    const CylinderParam p = parameterize_cylinder(m, cr.triangles, -1, CylinderOptions{}, report);
    EXPECT_TRUE(p.ok);
    // It stays on the bend: no triangle of the straight ends' far halves.
    for (int t : cr.triangles) {
        const int ring = m.triangles[t][0] / seg;
        EXPECT_GT(ring, 10);
        EXPECT_LT(ring, 60);
    }
}

TEST(CuttingRegion, AtJunctionsOfAGeneratedFigureTheBandsStayNearTheirBoundaries) {
    fixtures::ShapeParams params;
    params.target_faces = 6000;
    const fixtures::Shape shape = fixtures::make_shape(params);
    const Mesh m = fixtures::to_mesh(shape);
    Report report;
    const AnalysedMesh a =
        analyse_and_extract(m, AnalysisOptions{}, SkeletonOptions{}, Progress(), report);
    const auto& topo = a.functions.topology;
    std::vector<int> labels(m.triangle_count());
    for (int t = 0; t < m.triangle_count(); ++t) labels[t] = shape.labels.ids[m.triangle_polygon[t]];
    const BoundarySet bs = extract_boundaries(m, topo, labels, BoundaryOptions{}, report);
    ASSERT_GE(bs.boundaries.size(), 8u);
    const auto links = associate_boundaries(bs.boundaries, a.skeleton, AssociationOptions{}, report);
    const RayMesh rm(m, topo);
    int ok = 0, reduced = 0;
    for (size_t i = 0; i < bs.boundaries.size(); ++i) {
        const Boundary& b = bs.boundaries[i];
        const int l = links[i].point.link;
        if (l < 0) continue;
        const SkeletonPath path = make_skeleton_path(a.skeleton, a.skeleton.links[l].nodes);
        const double ratio = path_ratio_of(a.skeleton, path, links[i].point.position);
        const FramePair f = consistent_frames(a.skeleton, path, ratio, a.skeleton, path, ratio, {},
                                              CuttingRegionOptions{});
        const CuttingRegion r = source_cutting_region(rm, a.skeleton, path, f.source.origin, f.source, b,
                                                      CuttingRegionOptions{}, report,
                                                      "boundary " + std::to_string(i));
        if (!r.ok) continue;
        ++ok;
        reduced += std::count_if(r.choice.begin(), r.choice.end(), [](int c) { return c != 0; }) > 0;
        // Every band triangle is near the boundary: within its in-plane radius plus the
        // expansion (a plane through a junction that kept its whole intersection would reach
        // across the torso).
        double worst = 0.0;
        for (int t : r.triangles) {
            double near = 1e300;
            for (int v : b.loop) near = std::min(near, (triangle_centroid(m, t) - m.positions[v]).norm());
            worst = std::max(worst, near);
        }
        EXPECT_LT(worst, b.plane.radius + 2.0 * r.expansion + 2.0 * topo.mean_edge_length)
            << "boundary " << i << " labels " << b.label_a << "/" << b.label_b;
    }
    EXPECT_GE(ok, static_cast<int>(0.7 * bs.boundaries.size())) << report.to_json().dump();
    // At the junctions some rays were replaced by the boundary-guided points P_b / P_c.
    EXPECT_GE(reduced, 1);
}
