#include "fixtures/broken_meshes.h"
#include "mesh/test_files.h"
#include "segtransfer/core/errors.h"
#include "segtransfer/mesh/intake.h"
#include "segtransfer/mesh/triangulate.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

using namespace segtransfer;
using segtransfer::testing_files::intake;
namespace fx = segtransfer::fixtures;

namespace {

// The InputError message of intake on `soup`, or "" when it was accepted.
std::string intake_error(const PolygonSoup& soup, IntakeOptions options = {}) {
    Report report;
    try {
        intake_polygons(soup, options, report);
    } catch (const InputError& e) {
        return e.what();
    }
    return "";
}

// Checks a planar polygon in z = 0 triangulated into n - 2 counter-clockwise triangles that
// exactly tile it: each has positive area and the areas add up to the polygon's.
void expect_tiles_polygon(const PolygonSoup& soup) {
    const Mesh mesh = intake(soup);
    const int n = soup.sizes[0];
    ASSERT_EQ(mesh.triangle_count(), n - 2);
    double total = 0;
    for (int t = 0; t < mesh.triangle_count(); ++t) {
        const auto& f = mesh.triangles[t];
        const Vec3 cross = (mesh.positions[f[1]] - mesh.positions[f[0]])
                               .cross(mesh.positions[f[2]] - mesh.positions[f[0]]);
        EXPECT_GT(cross.z(), 0) << "triangle " << t << " is flipped or degenerate";
        total += 0.5 * cross.z();
        EXPECT_EQ(mesh.triangle_polygon[t], 0);
    }
    EXPECT_NEAR(total, fx::planar_polygon_area(soup), 1e-9 * fx::planar_polygon_area(soup));
}

}  // namespace

TEST(IntakeStats, TetrahedronIsClosedGenusZero) {
    Report report;
    const Mesh mesh = intake(fx::tetrahedron(), report);
    EXPECT_EQ(mesh.triangle_count(), 4);
    EXPECT_EQ(mesh.stats.components, 1);
    EXPECT_EQ(mesh.stats.genus, 0);
    EXPECT_EQ(mesh.stats.euler, 2);
    EXPECT_EQ(mesh.stats.boundary_edges, 0);
    EXPECT_EQ(mesh.stats.boundary_loops, 0);
    EXPECT_TRUE(mesh.stats.closed);
    EXPECT_TRUE(mesh.stats.manifold);
    EXPECT_TRUE(mesh.stats.is_triangle_input);
    EXPECT_TRUE(report.warnings().empty());
    EXPECT_EQ(report.counter("components"), 1);
    EXPECT_EQ(report.counter("genus"), 0);
    EXPECT_EQ(report.counter("boundary_loops"), 0);
}

TEST(IntakeStats, TorusHasGenusOne) {
    Report report;
    const Mesh mesh = intake(fx::torus(12, 8), report);
    EXPECT_EQ(mesh.triangle_count(), 2 * 96);
    EXPECT_EQ(mesh.stats.genus, 1);
    EXPECT_EQ(mesh.stats.euler, 0);
    EXPECT_TRUE(mesh.stats.closed);
    EXPECT_FALSE(mesh.stats.is_triangle_input);
    EXPECT_EQ(report.counter("genus"), 1);
}

TEST(IntakeStats, OpenSquareHasOneBoundaryLoop) {
    Report report;
    const Mesh mesh = intake(fx::open_square(), report);
    EXPECT_EQ(mesh.stats.boundary_loops, 1);
    EXPECT_EQ(mesh.stats.boundary_edges, 8);
    EXPECT_EQ(mesh.stats.genus, 0);
    EXPECT_EQ(mesh.stats.euler, 1);
    EXPECT_FALSE(mesh.stats.closed);
    EXPECT_TRUE(report.has("open_mesh"));
    EXPECT_FALSE(report.has("several_components"));
}

TEST(IntakeStats, TwoComponentsAreCountedAndWarned) {
    Report report;
    const Mesh mesh = intake(fx::two_components(), report);
    EXPECT_EQ(mesh.stats.components, 2);
    EXPECT_EQ(mesh.stats.genus, 0);
    EXPECT_EQ(mesh.stats.euler, 4);
    EXPECT_TRUE(report.has("several_components"));
    EXPECT_EQ(report.counter("components"), 2);
}

TEST(IntakeStats, TwoToriSumTheirGenus) {
    PolygonSoup a = fx::torus(10, 6);
    const PolygonSoup b = fx::torus(10, 6);
    const int offset = static_cast<int>(a.positions.size());
    for (const Vec3& p : b.positions) a.positions.push_back(p + Vec3(4, 0, 0));
    for (int i : b.indices) a.indices.push_back(i + offset);
    a.sizes.insert(a.sizes.end(), b.sizes.begin(), b.sizes.end());
    EXPECT_EQ(intake(a).stats.genus, 2);
}

TEST(IntakeStats, LargeGridHasOneLoopAndNoGenus) {
    const Mesh mesh = intake(fx::triangle_grid(200));
    EXPECT_EQ(mesh.triangle_count(), 80000);
    EXPECT_EQ(mesh.stats.boundary_loops, 1);
    EXPECT_EQ(mesh.stats.boundary_edges, 800);
    EXPECT_EQ(mesh.stats.genus, 0);
    EXPECT_EQ(mesh.stats.components, 1);
}

TEST(IntakeStats, IsolatedVerticesAreCountedNotRefused) {
    PolygonSoup soup = fx::tetrahedron();
    soup.positions.push_back(Vec3(9, 9, 9));
    Report report;
    const Mesh mesh = intake(soup, report);
    EXPECT_EQ(mesh.stats.isolated_vertices, 1);
    EXPECT_EQ(mesh.stats.components, 1);
    EXPECT_TRUE(report.has("isolated_vertices"));
}

TEST(IntakeStats, InconsistentOrientationIsWarned) {
    PolygonSoup soup = fx::tetrahedron();
    std::swap(soup.indices[0], soup.indices[1]);  // flip face 0
    Report report;
    intake(soup, report);
    EXPECT_TRUE(report.has("inconsistent_orientation"));
}

TEST(IntakeTriangulate, QuadCubeKeepsTrianglePolygonMap) {
    const PolygonSoup soup = fx::cube_quads();
    const Mesh mesh = intake(soup);
    ASSERT_EQ(mesh.triangle_count(), 12);
    EXPECT_EQ(mesh.polygon_count, 6);
    std::vector<int> per_polygon(6, 0);
    for (int t = 0; t < 12; ++t) {
        const int p = mesh.triangle_polygon[t];
        ++per_polygon[p];
        // Every triangle uses only its polygon's corners and faces the polygon's way.
        for (int v : mesh.triangles[t]) {
            const auto first = soup.indices.begin() + 4 * p;
            EXPECT_NE(std::find(first, first + 4, v), first + 4);
        }
        const Vec3 n = polygon_normal(soup.positions, soup.indices.data() + 4 * p, 4);
        EXPECT_GT(triangle_normal(mesh, t).dot(n), 0.99 * n.norm());
    }
    for (int count : per_polygon) EXPECT_EQ(count, 2);
    for (double a : polygon_areas(mesh)) EXPECT_NEAR(a, 1.0, 1e-12);
    EXPECT_TRUE(mesh.stats.closed);
    EXPECT_EQ(mesh.stats.genus, 0);
}

// Two triangles of a closed mesh paired into a quad around a vertex of valence three (what a
// quad-dominant export does): its shorter diagonal a-c is an edge of the mesh already, and
// splitting along it would put that edge in four triangles. Intake splits along v-b instead.
TEST(IntakeTriangulate, QuadWhoseShortDiagonalIsAnEdgeAlreadyKeepsTheMeshManifold) {
    // A tetrahedron v a b c (a and c close, v and b far apart) whose faces v a b and v b c come
    // as the quad (v, a, b, c); the other faces are v c a and a c b.
    PolygonSoup soup;
    soup.positions = {Vec3(0, 0, 2), Vec3(-0.3, 1, 0), Vec3(0, 0, -2), Vec3(0.3, 1, 0)};
    soup.indices = {0, 1, 2, 3, /**/ 0, 3, 1, /**/ 1, 3, 2};
    soup.sizes = {4, 3, 3};
    Report report;
    const Mesh mesh = intake(soup, report);
    EXPECT_EQ(report.counter("quads_resplit"), 1);
    EXPECT_TRUE(mesh.stats.closed);
    EXPECT_TRUE(mesh.stats.manifold);
    for (int t = 0; t < mesh.triangle_count(); ++t)
        if (mesh.triangle_polygon[t] == 0) {
            const auto& f = mesh.triangles[t];
            EXPECT_TRUE(std::find(f.begin(), f.end(), 0) != f.end() && std::find(f.begin(), f.end(), 2) != f.end())
                << "the quad is split along v-b, not along the existing edge a-c";
        }
    // The same quad alone keeps its shorter diagonal a-c.
    PolygonSoup plain = soup;
    plain.indices = {0, 1, 2, 3};
    plain.sizes = {4};
    Report plain_report;
    const Mesh m = intake(plain, plain_report);
    EXPECT_EQ(plain_report.counter("quads_resplit"), 0);
    for (const auto& f : m.triangles)
        EXPECT_TRUE(std::find(f.begin(), f.end(), 1) != f.end() && std::find(f.begin(), f.end(), 3) != f.end());
}

TEST(IntakeTriangulate, NonConvexDartQuadUsesTheInsideDiagonal) {
    PolygonSoup soup;
    soup.positions = {Vec3(0, 0, 0), Vec3(2, 1, 0), Vec3(0, 2, 0), Vec3(0.5, 1, 0)};
    soup.indices = {0, 1, 2, 3};
    soup.sizes = {4};
    expect_tiles_polygon(soup);
}

TEST(IntakeTriangulate, Star200GonTilesExactly) {
    const PolygonSoup star = fx::nonconvex_ngon(200);
    EXPECT_GT(fx::planar_polygon_area(star), 0);
    expect_tiles_polygon(star);
}

// Ear tests look only at the non-convex corners near the ear (a grid): a large star, many of
// whose corners are non-convex, and a large convex polygon still tile exactly.
TEST(IntakeTriangulate, Star20000GonTilesExactly) {
    expect_tiles_polygon(fx::nonconvex_ngon(20000));
    // its 20,000 long edges side by side exceed the crossing check's budget: said, not hidden
    Report report;
    (void)intake(fx::nonconvex_ngon(20000), report);
    EXPECT_TRUE(report.has("polygon_crossing_unchecked"));
    EXPECT_FALSE(report.has("polygon_not_simple"));
    Report small;
    (void)intake(fx::nonconvex_ngon(200), small);
    EXPECT_FALSE(small.has("polygon_crossing_unchecked"));
}

TEST(IntakeTriangulate, Convex20000GonTilesExactly) {
    expect_tiles_polygon(fx::circle_polygon(20000));
}

// A comb of 2,000 teeth: long thin ears next to runs of collinear corners, and a polygon box
// far wider than tall (the grid must not put every corner in one row of cells).
TEST(IntakeTriangulate, Comb2000TeethTilesExactly) {
    expect_tiles_polygon(fx::comb_polygon(2000));
}

TEST(IntakeTriangulate, Comb201GonWithCollinearRunsTilesExactly) {
    const PolygonSoup comb = fx::comb_polygon(33);
    ASSERT_EQ(comb.sizes[0], 201);
    EXPECT_NEAR(fx::planar_polygon_area(comb), 4 * 33, 1e-9);
    expect_tiles_polygon(comb);
}

TEST(IntakeTriangulate, SquareWithCollinearCornersHasNoZeroAreaTriangles) {
    PolygonSoup soup;
    const int per_side = 10;
    for (int side = 0; side < 4; ++side)
        for (int i = 0; i < per_side; ++i) {
            const double s = static_cast<double>(i) / per_side;
            const Vec3 p[] = {Vec3(s, 0, 0), Vec3(1, s, 0), Vec3(1 - s, 1, 0), Vec3(0, 1 - s, 0)};
            soup.positions.push_back(p[side]);
        }
    soup.sizes = {4 * per_side};
    for (int i = 0; i < 4 * per_side; ++i) soup.indices.push_back(i);
    expect_tiles_polygon(soup);
}

TEST(IntakeTriangulate, TiltedStarIsTriangulatedInItsOwnPlane) {
    PolygonSoup star = fx::nonconvex_ngon(60);
    const Eigen::Matrix3d r =
        Eigen::AngleAxisd(0.7, Vec3(1, 2, 3).normalized()).toRotationMatrix();
    for (Vec3& p : star.positions) p = r * p + Vec3(10, -3, 2);
    const Mesh mesh = intake(star);
    ASSERT_EQ(mesh.triangle_count(), 58);
    const Vec3 normal = r * Vec3(0, 0, 1);
    double total = 0;
    for (int t = 0; t < mesh.triangle_count(); ++t) {
        EXPECT_GT(triangle_normal(mesh, t).dot(normal), 0.999);
        total += triangle_area(mesh, t);
    }
    EXPECT_NEAR(total, fx::planar_polygon_area(fx::nonconvex_ngon(60)), 1e-9);
}

TEST(IntakeTriangulate, ClockwisePolygonKeepsItsWinding) {
    PolygonSoup star = fx::nonconvex_ngon(40);
    std::reverse(star.indices.begin(), star.indices.end());
    const Mesh mesh = intake(star);
    for (int t = 0; t < mesh.triangle_count(); ++t)
        EXPECT_LT(triangle_normal(mesh, t).z(), -0.999);
}

TEST(IntakeErrors, NoFaces) {
    PolygonSoup soup;
    soup.positions = {Vec3(0, 0, 0)};
    EXPECT_EQ(intake_error(soup), "mesh has no faces");
}

TEST(IntakeErrors, IndexOutOfRangeNamesFaceAndIndex) {
    PolygonSoup soup = fx::cube_quads();
    soup.indices[4 * 3 + 1] = 90;
    EXPECT_EQ(intake_error(soup), "face 3 has vertex index 90 out of range (mesh has 8 vertices)");
    soup.indices[4 * 3 + 1] = -1;
    EXPECT_NE(intake_error(soup).find("face 3 has vertex index -1 out of range"), std::string::npos);
}

TEST(IntakeErrors, NonFiniteCoordinateNamesVertex) {
    PolygonSoup soup = fx::tetrahedron();
    soup.positions[3].y() = std::numeric_limits<double>::quiet_NaN();
    const std::string message = intake_error(soup);
    EXPECT_NE(message.find("vertex 3 has a non-finite coordinate"), std::string::npos) << message;
    EXPECT_NE(message.find("nan"), std::string::npos) << message;
    soup.positions[3].y() = -std::numeric_limits<double>::infinity();
    EXPECT_NE(intake_error(soup).find("-inf"), std::string::npos);
}

TEST(IntakeErrors, RepeatedVertexNamesFace) {
    PolygonSoup soup = fx::cube_quads();
    soup.indices[4 * 5 + 2] = soup.indices[4 * 5];
    EXPECT_EQ(intake_error(soup), "face 5 repeats vertex 1");
    PolygonSoup star = fx::nonconvex_ngon(50);  // the sorted path for large polygons
    star.indices[30] = 2;
    EXPECT_EQ(intake_error(star), "face 0 repeats vertex 2");
}

TEST(IntakeErrors, ZeroAreaFaceNamesFace) {
    PolygonSoup soup = fx::tetrahedron();
    soup.positions.push_back(Vec3(2, 0, 0));  // on the line through vertices 0 and 1
    soup.indices.insert(soup.indices.end(), {0, 1, 4});
    soup.sizes.push_back(3);
    EXPECT_EQ(intake_error(soup), "face 4 has zero area");
}

TEST(IntakeErrors, TooFewCornersNamesFace) {
    PolygonSoup soup = fx::tetrahedron();
    soup.indices.insert(soup.indices.end(), {0, 1});
    soup.sizes.push_back(2);
    EXPECT_EQ(intake_error(soup), "face 4 has 2 corners (needs at least 3)");
}

TEST(IntakeErrors, SizesAndIndicesDisagree) {
    PolygonSoup soup = fx::tetrahedron();
    soup.indices.push_back(0);
    EXPECT_NE(intake_error(soup).find("indices"), std::string::npos);
    soup = fx::tetrahedron();
    soup.sizes.back() = 5;
    EXPECT_NE(intake_error(soup).find("face 3 has 5 corners but only 3 indices"), std::string::npos);
}

TEST(IntakeErrors, NonManifoldEdgeNamesEdgeAndFaces) {
    EXPECT_EQ(intake_error(fx::non_manifold_edge()),
              "edge (0, 1) is shared by 3 faces (non-manifold): faces 0, 1, 2");
}

TEST(IntakeErrors, NonManifoldVertexNamesVertexAndFans) {
    EXPECT_EQ(intake_error(fx::non_manifold_vertex()),
              "vertex 0 is non-manifold (its faces form 2 separate fans)");
}

TEST(IntakeWarnings, AllowNonManifoldWarnsInstead) {
    IntakeOptions options;
    options.allow_non_manifold = true;
    Report report;
    Mesh mesh = intake(fx::non_manifold_edge(), report, options);
    EXPECT_TRUE(report.has("non_manifold_edge"));
    EXPECT_FALSE(mesh.stats.manifold);
    EXPECT_EQ(mesh.triangle_count(), 3);

    Report report2;
    mesh = intake(fx::non_manifold_vertex(), report2, options);
    EXPECT_TRUE(report2.has("non_manifold_vertex"));
    EXPECT_FALSE(mesh.stats.manifold);
    EXPECT_EQ(mesh.stats.components, 1);  // by shared vertices
    bool named = false;
    for (const Warning& w : report2.warnings()) named = named || w.where == "vertex 0";
    EXPECT_TRUE(named);
}

TEST(IntakeWarnings, DropZeroAreaWarnsAndKeepsPolygonNumbering) {
    PolygonSoup soup = fx::tetrahedron();
    soup.positions.push_back(Vec3(2, 0, 0));
    soup.indices.insert(soup.indices.begin(), {0, 1, 4});  // becomes face 0
    soup.sizes.push_back(3);
    IntakeOptions options;
    options.drop_zero_area = true;
    Report report;
    const Mesh mesh = intake(soup, report, options);
    EXPECT_TRUE(report.has("zero_area_face_dropped"));
    EXPECT_EQ(mesh.polygon_count, 5);
    EXPECT_EQ(mesh.triangle_count(), 4);
    for (int p : mesh.triangle_polygon) EXPECT_NE(p, 0);
    EXPECT_EQ(report.counter("zero_area_faces_dropped"), 1);
    EXPECT_TRUE(mesh.stats.closed);
}

TEST(IntakeWarnings, ManyWarningsAreSummarised) {
    // 30 separate bowties: 30 non-manifold vertices, 20 named + one summary.
    PolygonSoup soup;
    for (int k = 0; k < 30; ++k) {
        const PolygonSoup b = fx::non_manifold_vertex();
        const int offset = static_cast<int>(soup.positions.size());
        for (const Vec3& p : b.positions) soup.positions.push_back(p + Vec3(5.0 * k, 0, 0));
        for (int i : b.indices) soup.indices.push_back(i + offset);
        soup.sizes.insert(soup.sizes.end(), b.sizes.begin(), b.sizes.end());
    }
    IntakeOptions options;
    options.allow_non_manifold = true;
    Report report;
    intake(soup, report, options);
    int count = 0;
    for (const Warning& w : report.warnings()) count += w.code == "non_manifold_vertex";
    EXPECT_EQ(count, 21);
}

// corpus self_intersecting_polygon: ear clipping finds ears on a pentagram, so its overlapping
// triangles passed without polygon_not_simple (docs/reliability.md).
TEST(IntakeWarnings, SelfIntersectingPolygonIsNotSimple) {
    PolygonSoup pentagram;
    for (int k = 0; k < 5; ++k)
        pentagram.positions.emplace_back(std::cos(4 * M_PI * k / 5), std::sin(4 * M_PI * k / 5), 0);
    pentagram.indices = {0, 1, 2, 3, 4};
    pentagram.sizes = {5};
    Report report;
    const Mesh mesh = intake(pentagram, report);
    EXPECT_EQ(mesh.triangle_count(), 3);
    EXPECT_TRUE(report.has("polygon_not_simple"));
    // a bowtie quad (flagged by the quad path: neither split faces its normal)
    PolygonSoup bowtie;
    bowtie.positions = {Vec3(0, 0, 0), Vec3(3, 0, 0), Vec3(0, 1, 0), Vec3(2, 1.5, 0)};
    bowtie.indices = {0, 1, 2, 3};
    bowtie.sizes = {4};
    Report bowtie_report;
    (void)intake(bowtie, bowtie_report);
    EXPECT_TRUE(bowtie_report.has("polygon_not_simple"));
}

// A self-intersecting star {n/k} of many corners: every full turn without an ear costs
// O(corners), so past a budget the rest is fanned. Still n - 2 triangles using every corner,
// flagged, and each triangle made of three distinct corners.
TEST(IntakeWarnings, LargeSelfIntersectingPolygonStillGivesAllTriangles) {
    PolygonSoup star;
    const int n = 4001;  // {4001/1000}: the boundary winds 1000 times around the centre
    for (int i = 0; i < n; ++i) {
        const double a = 2 * M_PI * (static_cast<long>(i) * 1000 % n) / n;
        star.positions.emplace_back(std::cos(a), std::sin(a), 0);
    }
    star.sizes = {n};
    for (int i = 0; i < n; ++i) star.indices.push_back(i);
    Report report;
    const Mesh mesh = intake(star, report);
    ASSERT_EQ(mesh.triangle_count(), n - 2);
    EXPECT_TRUE(report.has("polygon_not_simple"));
    std::vector<char> used(n, 0);
    for (const auto& f : mesh.triangles) {
        EXPECT_TRUE(f[0] != f[1] && f[1] != f[2] && f[0] != f[2]);
        for (int v : f) used[v] = 1;
    }
    EXPECT_EQ(std::count(used.begin(), used.end(), 1), n);
}

TEST(IntakeWarnings, SimplePolygonsAreNotFlagged) {
    for (const PolygonSoup& soup : {fx::nonconvex_ngon(200), fx::comb_polygon(33), fx::cube_quads()}) {
        Report report;
        (void)intake(soup, report);
        EXPECT_FALSE(report.has("polygon_not_simple"));
    }
    // a keyhole: a square with a square hole joined by a doubled bridge edge (coincident
    // corners, the two bridge edges overlap, but no edges cross)
    PolygonSoup keyhole;
    keyhole.positions = {Vec3(0, 0, 0), Vec3(4, 0, 0), Vec3(4, 4, 0), Vec3(0, 4, 0),
                         Vec3(1, 1, 0), Vec3(1, 3, 0), Vec3(3, 3, 0), Vec3(3, 1, 0),
                         Vec3(0, 0, 0), Vec3(1, 1, 0)};
    keyhole.indices = {0, 1, 2, 3, 8, 4, 5, 6, 7, 9};
    keyhole.sizes = {10};
    Report report;
    (void)intake(keyhole, report);
    EXPECT_FALSE(report.has("polygon_not_simple"));
}
