#include "fixtures/defects.h"
#include "fixtures/shapes.h"

#include "segtransfer/mesh/intake.h"
#include "segtransfer/proxy/proxy.h"
#include "segtransfer/transfer/auto_method.h"
#include "segtransfer/transfer/piece_counts.h"

#include <gtest/gtest.h>

#include <vector>

using namespace segtransfer;

namespace {

// A strip of `columns` unit squares in the xy plane, two triangles each (triangles 2c, 2c + 1
// are column c), through intake.
Mesh strip(int columns) {
    PolygonSoup soup;
    for (int c = 0; c <= columns; ++c) {
        soup.positions.emplace_back(c, 0, 0);
        soup.positions.emplace_back(c, 1, 0);
    }
    for (int c = 0; c < columns; ++c) {
        const int a = 2 * c, b = 2 * c + 1, d = 2 * c + 2, e = 2 * c + 3;
        soup.indices.insert(soup.indices.end(), {a, d, e, a, e, b});
        soup.sizes.insert(soup.sizes.end(), {3, 3});
    }
    Report report;
    return intake_polygons(soup, IntakeOptions{}, report);
}

// Per-triangle labels from one label per column.
std::vector<int> by_column(const std::vector<int>& columns) {
    std::vector<int> out;
    for (int v : columns) out.insert(out.end(), {v, v});
    return out;
}

// Regions: one per block of columns [begin, end).
std::vector<int> blocks(const std::vector<std::pair<int, int>>& spans, int columns) {
    std::vector<int> per_column(columns, -1);
    for (size_t b = 0; b < spans.size(); ++b)
        for (int c = spans[b].first; c < spans[b].second; ++c) per_column[c] = static_cast<int>(b);
    return by_column(per_column);
}

}  // namespace

TEST(PieceCounts, CountsThePiecesOfEachPartAboveTheLeastShare) {
    const Mesh m = strip(12);
    const MeshEdges edges = build_mesh_edges(m);
    // A A B B A A A A A A A B: A has 2 pieces, B 2, one of them 1/12 of the area.
    const auto labels = by_column({0, 0, 1, 1, 0, 0, 0, 0, 0, 0, 0, 1});
    EXPECT_EQ(part_piece_counts(m, edges, labels, 0.0), (std::map<int, int>{{0, 2}, {1, 2}}));
    EXPECT_EQ(part_piece_counts(m, edges, labels, 0.1), (std::map<int, int>{{0, 2}, {1, 1}}));
}

TEST(PieceCounts, APieceOfAMergedPartGoesToThePartThatLacksOne) {
    // Source: A(0-2) B(3-5) A(6-9) B(10-11): A 7/12 of the area in 2 pieces, B 5/12 in 2.
    const Mesh m = strip(12);
    const MeshEdges edges = build_mesh_edges(m);
    const auto source = by_column({0, 0, 0, 1, 1, 1, 0, 0, 0, 0, 1, 1});
    const auto counts = part_piece_counts(m, edges, source, 0.01);
    const AreaShares shares = part_area_shares(m, source);
    // Target: B runs over three links (3-5, 6-9, 10-11) in one piece. Giving the 6-9 piece to A
    // restores both the counts and the areas; 10-11 would restore the counts only, 3-5 neither.
    std::vector<int> target = by_column({0, 0, 0, 1, 1, 1, 1, 1, 1, 1, 1, 1});
    const auto links = blocks({{0, 3}, {3, 6}, {6, 10}, {10, 12}}, 12);
    const auto distance = [&](const std::vector<int>& l) {
        return share_distance(part_area_shares(m, l), shares);
    };
    const auto moves =
        repair_piece_counts(m, edges, target, links, counts, shares, distance, PieceRepairOptions{});
    ASSERT_EQ(moves.size(), 1u);
    EXPECT_EQ(moves[0].from, 1);
    EXPECT_EQ(moves[0].to, 0);
    EXPECT_FALSE(moves[0].swap);
    EXPECT_NEAR(moves[0].area_share, 4.0 / 12.0, 1e-12);
    EXPECT_NEAR(moves[0].before, 4.0 / 12.0, 1e-12);
    EXPECT_NEAR(moves[0].after, 0.0, 1e-12);
    EXPECT_EQ(target, source);
    // Without the links the B piece cannot be split: no move qualifies (giving all of B to A
    // leaves B none), so without swaps nothing changes.
    std::vector<int> unsplit = by_column({0, 0, 0, 1, 1, 1, 1, 1, 1, 1, 1, 1});
    PieceRepairOptions no_swaps;
    no_swaps.swaps = false;
    EXPECT_TRUE(repair_piece_counts(m, edges, unsplit, {}, counts, shares, distance, no_swaps).empty());
}

TEST(PieceCounts, TwoPiecesSwapTheirPartsWhenThatIsNearerTheSource) {
    // Source A(0-1) C(2-4) B(5-11); the target has A and B the other way round (same counts).
    const Mesh m = strip(12);
    const MeshEdges edges = build_mesh_edges(m);
    const auto source = by_column({0, 0, 2, 2, 2, 1, 1, 1, 1, 1, 1, 1});
    const AreaShares shares = part_area_shares(m, source);
    const auto distance = [&](const std::vector<int>& l) {
        return share_distance(part_area_shares(m, l), shares);
    };
    const auto target0 = by_column({1, 1, 2, 2, 2, 0, 0, 0, 0, 0, 0, 0});
    std::vector<int> target = target0;
    const auto counts = part_piece_counts(m, edges, source, 0.01);
    PieceRepairOptions with_swaps;
    with_swaps.swaps = true;
    const auto moves = repair_piece_counts(m, edges, target, {}, counts, shares, distance, with_swaps);
    ASSERT_EQ(moves.size(), 1u);
    EXPECT_TRUE(moves[0].swap);
    EXPECT_NEAR(moves[0].area_share, 9.0 / 12.0, 1e-12);
    EXPECT_EQ(target, source);
    // Without swaps, or when the gain is below min_gain, nothing changes.
    PieceRepairOptions no_swaps;
    no_swaps.swaps = false;
    target = target0;
    EXPECT_TRUE(repair_piece_counts(m, edges, target, {}, counts, shares, distance, no_swaps).empty());
    PieceRepairOptions demanding = with_swaps;
    demanding.min_gain = 2.0;  // more than any share distance can drop
    EXPECT_TRUE(repair_piece_counts(m, edges, target, {}, counts, shares, distance, demanding).empty());
    EXPECT_EQ(target, target0);
}

TEST(PieceCounts, MakesNoMoreChangesThanMaxRounds) {
    // The swap of the test above, with no round allowed.
    const Mesh m = strip(12);
    const MeshEdges edges = build_mesh_edges(m);
    const auto source = by_column({0, 0, 2, 2, 2, 1, 1, 1, 1, 1, 1, 1});
    const AreaShares shares = part_area_shares(m, source);
    std::vector<int> target = by_column({1, 1, 2, 2, 2, 0, 0, 0, 0, 0, 0, 0});
    PieceRepairOptions none;
    none.swaps = true;
    none.max_rounds = 0;
    const auto distance = [&](const std::vector<int>& l) {
        return share_distance(part_area_shares(m, l), shares);
    };
    EXPECT_TRUE(repair_piece_counts(m, edges, target, {}, part_piece_counts(m, edges, source, 0.01),
                                    shares, distance, none)
                    .empty());
}

TEST(PieceCounts, TrianglesTakeTheLinkOfMostOfTheirVerticesAndJunctionsNone) {
    // Nodes 0 - 1 - 2 with 1 a junction (also linked to 3): links [1, 0], [1, 2], [1, 3].
    Skeleton s;
    s.nodes.resize(4);
    s.node_neighbors = {{1}, {0, 2, 3}, {1}, {1}};
    s.links = {{{1, 0}}, {{1, 2}}, {{1, 3}}};
    const Mesh m = strip(3);  // vertices 2c, 2c + 1 at x = c
    // x = 0 -> node 0, x = 1 -> the junction, x = 2, 3 -> node 2.
    s.vertex_node = {0, 0, 1, 1, 2, 2, 2, 2};
    // Column 0's triangles have two vertices at x = 0 or x = 1; column 2's are all on node 2.
    const std::vector<int> links = triangle_links(m, s);
    ASSERT_EQ(links.size(), 6u);
    EXPECT_EQ(links[4], 1);
    EXPECT_EQ(links[5], 1);
    // Triangle {0, 2, 3}: vertices on node 0, the junction, the junction -> the junction's -1.
    EXPECT_EQ(links[0], -1);
    // Triangle {0, 3, 1}: node 0, junction, node 0 -> node 0's link 0.
    EXPECT_EQ(links[1], 0);
}

TEST(PieceCounts, SplitSeamsCutPiecesApartUnlessTheMeshIsWelded) {
    // An exported mesh's seams (duplicated vertices) cut a part's surface into pieces that are
    // one; the pipeline counts pieces on the welded input (proxy.h welded_mesh), which counts
    // as the clean mesh does.
    fixtures::ShapeParams p;
    p.target_faces = 3000;
    const fixtures::Shape shape = fixtures::make_shape(p);
    const Mesh clean = fixtures::to_mesh(shape);
    const std::vector<int> labels = triangle_labels_from_polygons(clean, shape.labels.ids);
    const fixtures::DefectiveMesh d =
        fixtures::make_defective(clean, labels, fixtures::DefectKind::Seams);
    IntakeOptions intake;
    intake.allow_non_manifold = true;  // where a seam crosses itself, a vertex has two fans
    Report report;
    const Mesh seamed = intake_polygons(d.soup, intake, report);
    ASSERT_EQ(seamed.triangle_count(), clean.triangle_count());
    ASSERT_GT(seamed.vertex_count(), clean.vertex_count());  // the seams' duplicates
    const std::vector<int> seamed_labels = triangle_labels_from_polygons(seamed, d.labels);
    const auto counts = [](const Mesh& m, const std::vector<int>& l) {
        return part_piece_counts(m, build_mesh_edges(m), l, 0.01);
    };
    const std::map<int, int> truth = counts(clean, labels);
    EXPECT_NE(counts(seamed, seamed_labels), truth);  // the seams split some part
    const Mesh welded = welded_mesh(seamed, ProxyOptions{});
    EXPECT_EQ(welded.triangle_count(), seamed.triangle_count());
    EXPECT_EQ(welded.vertex_count(), clean.vertex_count());
    EXPECT_EQ(counts(welded, seamed_labels), truth);
}
