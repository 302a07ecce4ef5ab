// The defect generator: each kind makes the defect it names, and the ground truth carries over.

#include "fixtures/defects.h"
#include "fixtures/shapes.h"
#include "proxy/defect_intake.h"

#include "segtransfer/align/nearest.h"
#include "segtransfer/analysis/mesh_topology.h"
#include "segtransfer/core/errors.h"
#include "segtransfer/mesh/intake.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <set>
#include <utility>

namespace segtransfer {
namespace {

using proxy_tests::intake;

using fixtures::DefectKind;

struct Clean {
    Mesh mesh;
    std::vector<int> tri;
};

const Clean& clean_biped() {
    static const Clean c = [] {
        fixtures::ShapeParams p;
        p.target_faces = 3000;
        const fixtures::Shape s = fixtures::make_shape(p);
        Clean out;
        out.mesh = fixtures::to_mesh(s);
        out.tri = triangle_labels_from_polygons(out.mesh, s.labels.ids);
        return out;
    }();
    return c;
}

// Share of the defective mesh's area whose ground truth is the label of the nearest clean
// surface (ignores the added eyes and buttons, which sit on the surface by design).
double truth_agreement(const fixtures::DefectiveMesh& d, const Mesh& mesh) {
    const Clean& c = clean_biped();
    AlignOptions light;
    light.samples = 16;
    light.coarse_samples = 4;
    const NearestSource index(c.mesh, c.tri, light);
    const auto tri = triangle_labels_from_polygons(mesh, d.labels);
    const int first_piece = static_cast<int>(d.labels.size()) - d.eye_polygons;
    double same = 0, all = 0;
    for (int t = 0; t < mesh.triangle_count(); ++t) {
        if (mesh.triangle_polygon[t] >= first_piece) continue;
        const double a = triangle_area(mesh, t);
        all += a;
        if (c.tri[index.closest_labelled_triangle(triangle_centroid(mesh, t))] == tri[t]) same += a;
    }
    return same / all;
}

TEST(Defects, EachKindMakesItsDefectAndKeepsTheTruth) {
    const Clean& c = clean_biped();
    for (DefectKind kind : fixtures::defect_kinds()) {
        SCOPED_TRACE(fixtures::defect_name(kind));
        const fixtures::DefectiveMesh d = fixtures::make_defective(c.mesh, c.tri, kind);
        ASSERT_EQ(d.labels.size(), d.soup.sizes.size());
        const Mesh m = intake(d.soup);
        const MeshTopology topo = build_topology(m);
        const bool all = kind == DefectKind::All;
        if (kind == DefectKind::Quads || all) {
            const auto quads = std::count(d.soup.sizes.begin(), d.soup.sizes.end(), 4);
            EXPECT_GT(quads, static_cast<long>(0.6 * d.soup.sizes.size()));
        }
        if (kind == DefectKind::Hole || all) {
            EXPECT_GE(m.stats.boundary_loops, 1);
        }
        if (kind == DefectKind::Pieces) {
            EXPECT_EQ(m.stats.components, 1 + 2 + 3);  // body, 2 eyes, 3 buttons
            EXPECT_GT(d.eye_polygons, 0);
        }
        if (kind == DefectKind::Seams) {
            EXPECT_GT(m.stats.components, 1);
            EXPECT_GT(m.vertex_count(), c.mesh.vertex_count());
            EXPECT_FALSE(m.stats.closed);
        }
        if (kind == DefectKind::NonManifold || all) {
            EXPECT_GE(topo.nonmanifold_edge_count, 4);
            EXPECT_THROW(intake(d.soup, false), InputError);
        }
        if (kind == DefectKind::Density) {
            EXPECT_GT(m.triangle_count(), 2 * c.mesh.triangle_count());
            EXPECT_TRUE(m.stats.closed);
            EXPECT_TRUE(m.stats.manifold);
            EXPECT_EQ(m.stats.components, 1);
        }
        EXPECT_GE(truth_agreement(d, m), 0.995);
    }
}

TEST(Defects, DeterministicAndNamed) {
    const Clean& c = clean_biped();
    const auto a = fixtures::make_defective(c.mesh, c.tri, DefectKind::All);
    const auto b = fixtures::make_defective(c.mesh, c.tri, DefectKind::All);
    EXPECT_EQ(a.soup.indices, b.soup.indices);
    EXPECT_EQ(a.labels, b.labels);
    fixtures::DefectOptions other;
    other.seed = 7;
    EXPECT_NE(fixtures::make_defective(c.mesh, c.tri, DefectKind::All, other).soup.positions.size(),
              0u);
    for (DefectKind k : fixtures::every_defect_kind())
        EXPECT_EQ(fixtures::parse_defect(fixtures::defect_name(k)), k);
    EXPECT_THROW(fixtures::parse_defect("dents"), InputError);
    EXPECT_THROW(fixtures::make_defective(c.mesh, {1, 2}, DefectKind::Hole), InputError);
}

// The triangles of a mesh as oriented position triples (rotated to start at the smallest
// position), each with its label: what a renumbering must not change.
std::multiset<std::pair<std::array<std::array<double, 3>, 3>, int>> labelled_triangles(
    const Mesh& m, const std::vector<int>& tri) {
    std::multiset<std::pair<std::array<std::array<double, 3>, 3>, int>> out;
    for (int t = 0; t < m.triangle_count(); ++t) {
        std::array<std::array<double, 3>, 3> c;
        for (int k = 0; k < 3; ++k) {
            const Vec3& p = m.positions[m.triangles[t][k]];
            c[k] = {p.x(), p.y(), p.z()};
        }
        std::rotate(c.begin(), std::min_element(c.begin(), c.end()), c.end());
        out.insert({c, tri[t]});
    }
    return out;
}

TEST(Defects, ReorderRenumbersTheSameLabelledTriangles) {
    const Clean& c = clean_biped();
    fixtures::DefectOptions o;
    o.seed = 1004;
    const auto d = fixtures::make_defective(c.mesh, c.tri, DefectKind::Reorder, o);
    ASSERT_EQ(d.labels.size(), d.soup.sizes.size());
    EXPECT_EQ(d.eye_polygons, 0);
    const Mesh m = intake(d.soup, false);
    ASSERT_EQ(m.vertex_count(), c.mesh.vertex_count());
    ASSERT_EQ(m.triangle_count(), c.mesh.triangle_count());
    EXPECT_TRUE(m.stats.closed);
    EXPECT_EQ(m.stats.components, 1);
    // Same oriented triangles with the same labels, as a set ...
    EXPECT_TRUE(labelled_triangles(m, triangle_labels_from_polygons(m, d.labels)) ==
                labelled_triangles(c.mesh, c.tri));
    // ... but listed in another order: few vertices and triangles keep their place.
    int same_vertex = 0, same_triangle = 0;
    for (int v = 0; v < m.vertex_count(); ++v) same_vertex += m.positions[v] == c.mesh.positions[v];
    for (int t = 0; t < m.triangle_count(); ++t) same_triangle += m.triangles[t] == c.mesh.triangles[t];
    EXPECT_LT(same_vertex, m.vertex_count() / 100 + 1);
    EXPECT_LT(same_triangle, m.triangle_count() / 100 + 1);
    // Seeded: the same seed gives the same order, another seed another.
    EXPECT_EQ(fixtures::make_defective(c.mesh, c.tri, DefectKind::Reorder, o).soup.indices,
              d.soup.indices);
    o.seed = 7;
    EXPECT_NE(fixtures::make_defective(c.mesh, c.tri, DefectKind::Reorder, o).soup.indices,
              d.soup.indices);
    // Not part of All, and not among the kinds that change the mesh.
    const auto kinds = fixtures::defect_kinds();
    EXPECT_EQ(std::count(kinds.begin(), kinds.end(), DefectKind::Reorder), 0);
    EXPECT_EQ(fixtures::parse_defect("reorder"), DefectKind::Reorder);
}

TEST(Defects, HoleAroundAGivenCentre) {
    const Clean& c = clean_biped();
    fixtures::DefectOptions o;
    o.use_hole_center = true;
    for (const Vec3& p : c.mesh.positions)  // the top of the head
        if (p.z() > o.hole_center.z()) o.hole_center = p;
    const auto d = fixtures::make_defective(c.mesh, c.tri, DefectKind::Hole, o);
    const Mesh m = intake(d.soup);
    EXPECT_EQ(m.stats.boundary_loops, 1);
    EXPECT_LT(m.triangle_count(), c.mesh.triangle_count());
    // The hole is where it was asked for: every boundary vertex within the radius (+ a face).
    const double radius = o.hole_radius * bounding_box_diagonal(c.mesh);
    const MeshTopology topo = build_topology(m);
    for (int t = 0; t < m.triangle_count(); ++t)
        for (int e = 0; e < 3; ++e)
            if (topo.triangle_neighbors[t][e] < 0) {
                EXPECT_LT((m.positions[m.triangles[t][e]] - o.hole_center).norm(), 1.5 * radius);
            }
}

}  // namespace
}  // namespace segtransfer
