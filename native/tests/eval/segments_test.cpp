// Edge table, connected segments, cut vertices and Dijkstra along edges.

#include "segtransfer/core/errors.h"
#include "segtransfer/eval/metrics.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>

namespace segtransfer {
namespace {

// Flat grid of n x n unit squares in z = 0, each split along the diagonal (i,j)-(i+1,j+1);
// vertex (i, j) has index i + (n + 1) j. Triangle 2q and 2q+1 belong to square q.
Mesh grid(int n) {
    Mesh mesh;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) mesh.positions.emplace_back(i, j, 0);
    const auto v = [n](int i, int j) { return i + (n + 1) * j; };
    for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
            mesh.triangles.push_back({v(i, j), v(i + 1, j), v(i + 1, j + 1)});
            mesh.triangles.push_back({v(i, j), v(i + 1, j + 1), v(i, j + 1)});
        }
    }
    mesh.polygon_count = mesh.triangle_count();
    for (int t = 0; t < mesh.triangle_count(); ++t) mesh.triangle_polygon.push_back(t);
    return mesh;
}

TEST(MeshEdges, CountsAndTrianglesPerEdge) {
    const Mesh mesh = grid(2);  // 9 vertices, 8 triangles: E = 12 axis edges + 4 diagonals
    const MeshEdges edges = build_mesh_edges(mesh);
    ASSERT_EQ(edges.edge_count(), 16);
    int boundary = 0;
    for (int e = 0; e < edges.edge_count(); ++e) {
        const int nf = edges.face_offsets[e + 1] - edges.face_offsets[e];
        EXPECT_TRUE(nf == 1 || nf == 2);
        boundary += nf == 1;
        const double expected = edges.vertices[e][1] - edges.vertices[e][0] == 4 ? std::sqrt(2.0)
                                                                                  : 1.0;
        EXPECT_DOUBLE_EQ(edges.lengths[e], expected);
    }
    EXPECT_EQ(boundary, 8);
    // The centre vertex (4) has 6 edges: 4 axis edges and 2 diagonals.
    EXPECT_EQ(edges.vertex_offsets[5] - edges.vertex_offsets[4], 6);
}

TEST(ConnectedSegments, SplitsALabelIntoItsRegions) {
    const Mesh mesh = grid(3);  // squares q = i + 3j
    const MeshEdges edges = build_mesh_edges(mesh);
    std::vector<int> labels(mesh.triangle_count(), 0);
    // Label 1 on the left and right columns, label 0 in the middle one: three regions.
    for (int q = 0; q < 9; ++q) {
        if (q % 3 != 1) labels[2 * q] = labels[2 * q + 1] = 1;
    }
    const std::vector<int> s = connected_segments(mesh, edges, labels);
    EXPECT_EQ(s[0], 0);      // first region met: left column
    EXPECT_EQ(s[2], 1);      // middle column
    EXPECT_EQ(s[4], 2);      // right column, same label as the left but another segment
    EXPECT_EQ(s[2 * 6], 0);  // square (0,2) is in the left column
    EXPECT_EQ(s[2 * 8 + 1], 2);
    // Triangles touching only at a vertex are not connected: a checkerboard of 2 x 2 squares
    // has all triangles of one colour in separate squares.
    const Mesh g2 = grid(2);
    const MeshEdges e2 = build_mesh_edges(g2);
    const std::vector<int> board = {0, 0, 1, 1, 1, 1, 0, 0};
    const std::vector<int> sb = connected_segments(g2, e2, board);
    EXPECT_NE(sb[0], sb[6]);
    EXPECT_EQ(sb[0], sb[1]);
    EXPECT_THROW(connected_segments(g2, e2, {0, 1}), InputError);
}

TEST(CutVertices, EndsOfEdgesBetweenSegments) {
    const Mesh mesh = grid(2);
    const MeshEdges edges = build_mesh_edges(mesh);
    // Left column (squares 0 and 2) against the right column: cut along x = 1.
    const std::vector<int> seg = {0, 0, 1, 1, 0, 0, 1, 1};
    const std::vector<char> cut = cut_vertices(mesh, edges, seg);
    for (int v = 0; v < mesh.vertex_count(); ++v)
        EXPECT_EQ(cut[v] != 0, v % 3 == 1) << "vertex " << v;
}

TEST(EdgeDistances, DistanceFromACutLineOnAGrid) {
    // Cut at x = 10 on a 40 x 40 grid: along axis edges the distance of vertex (i, j) is
    // |i - 10| (diagonals of length sqrt 2 never shorten an axis-aligned offset).
    const int n = 40;
    const Mesh mesh = grid(n);
    const MeshEdges edges = build_mesh_edges(mesh);
    std::vector<char> sources(mesh.vertex_count(), 0);
    for (int j = 0; j <= n; ++j) sources[10 + (n + 1) * j] = 1;
    const std::vector<double> d = edge_distances_from(mesh, edges, sources);
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i) EXPECT_DOUBLE_EQ(d[i + (n + 1) * j], std::abs(i - 10));
    // From one corner the distance to (i, j) is min(i,j) sqrt 2 + |i - j|.
    std::vector<char> corner(mesh.vertex_count(), 0);
    corner[0] = 1;
    const std::vector<double> dc = edge_distances_from(mesh, edges, corner);
    EXPECT_NEAR(dc[7 + (n + 1) * 3], 3 * std::sqrt(2.0) + 4, 1e-12);
    // Nothing reachable without sources.
    const std::vector<double> none =
        edge_distances_from(mesh, edges, std::vector<char>(mesh.vertex_count(), 0));
    EXPECT_TRUE(std::isinf(none[0]));
}

TEST(CutDiscrepancy, ShiftedCutOnAGridAndSpeedOnA56kMesh) {
    // 168 x 168 squares = 56448 triangles, the size of the largest benchmark mesh. Cuts at
    // x = 80 and x = 83: every cut vertex is 3 from the other cut, pooled mean 3.
    const int n = 168;
    const Mesh mesh = grid(n);
    const MeshEdges edges = build_mesh_edges(mesh);
    std::vector<int> a(mesh.triangle_count()), b(mesh.triangle_count());
    for (int t = 0; t < mesh.triangle_count(); ++t) {
        const int i = (t / 2) % n;
        a[t] = i < 80;
        b[t] = i < 83;
    }
    const auto start = std::chrono::steady_clock::now();
    const double cd = cut_discrepancy(mesh, edges, a, b);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    EXPECT_NEAR(cd, 3 / mean_centroid_radius(mesh), 1e-12);
    // Two Dijkstras and the cut scan; generous bound for debug and sanitizer builds.
    EXPECT_LT(seconds, 2.0);
}

}  // namespace
}  // namespace segtransfer
