#pragma once
//! \file metrics.h
//! The segmentation metrics of Chen et al. 2009 ("A Benchmark for 3D Mesh Segmentation"),
//! computed as the benchmark's own evaluation code does, and label accuracy by part name.

#include "segtransfer/core/labels.h"
#include "segtransfer/core/mesh.h"

#include <array>
#include <vector>

namespace segtransfer {

//! All errors: lower is better. Values for one candidate against one ground truth.
struct PartitionMetrics {
    double cd = 0;   //!< Cut Discrepancy (normalised by the mean centroid radius); NaN if undefined
    double hd = 0;   //!< Hamming distance, mean of rm and rf
    double rm = 0;   //!< Hamming missing rate
    double rf = 0;   //!< Hamming false-alarm rate
    double ri = 0;   //!< Rand Index error, 1 - RI over face pairs
    double gce = 0;  //!< Global Consistency Error
    double lce = 0;  //!< Local Consistency Error
};

//! Candidate and truth are per triangle of `mesh` (segment ids; a segment is a connected region
//! of equal id, so one id covering two regions is two segments).
PartitionMetrics evaluate_partition(const Mesh& mesh, const std::vector<int>& candidate,
                                    const std::vector<int>& truth);

//! Mean of evaluate_partition over several truths. The CD mean is over the truths where CD is
//! defined (NaN when it is defined for none); the others average over all truths.
//! Throws InputError when `truths` is empty.
PartitionMetrics evaluate_partition_mean(const Mesh& mesh, const std::vector<int>& candidate,
                                         const std::vector<std::vector<int>>& truths);

//! Edges of a triangle mesh with the triangles on each and the edges at each vertex, built once
//! per mesh and shared by the metrics (components, cuts, Dijkstra along edges).
struct MeshEdges {
    std::vector<std::array<int, 2>> vertices;  //!< edge -> its two vertices, smaller index first
    std::vector<double> lengths;               //!< edge -> Euclidean length
    std::vector<int> face_offsets;             //!< triangles of edge e: faces[face_offsets[e] ..
    std::vector<int> faces;                    //!<   face_offsets[e + 1]) (2 on a manifold edge)
    std::vector<int> vertex_offsets;           //!< edges at vertex v: vertex_edges[
    std::vector<int> vertex_edges;             //!<   vertex_offsets[v] .. vertex_offsets[v + 1])

    int edge_count() const { return static_cast<int>(vertices.size()); }
};

//! Builds the edge table of `mesh` (edges are unordered vertex pairs used by some triangle).
MeshEdges build_mesh_edges(const Mesh& mesh);

//! Per-triangle segment ids 0..k-1: the connected regions (triangles sharing an edge) of equal
//! label, numbered in the order of their first triangle. -1 is a label like any other.
//! Throws InputError when `labels` does not have one entry per triangle.
std::vector<int> connected_segments(const Mesh& mesh, const MeshEdges& edges,
                                    const std::vector<int>& labels);

//! 1 for every vertex at an end of an edge whose triangles are not all in the same segment.
std::vector<char> cut_vertices(const Mesh& mesh, const MeshEdges& edges,
                               const std::vector<int>& segments);

//! Shortest distance along mesh edges from the nearest flagged vertex (multi-source Dijkstra);
//! +inf where no source is reachable.
std::vector<double> edge_distances_from(const Mesh& mesh, const MeshEdges& edges,
                                        const std::vector<char>& sources);

//! Area-weighted mean distance of the triangle centroids from the area-weighted centroid (the
//! benchmark's R3Mesh::AverageRadius), the length that normalises the Cut Discrepancy.
double mean_centroid_radius(const Mesh& mesh);

//! Cut Discrepancy of two per-triangle labellings: the distances along edges from each one's cut
//! vertices to the other's cuts, pooled into one mean, over mean_centroid_radius. 0 when
//! neither has a cut; NaN (undefined) when exactly one has none, as in the benchmark.
double cut_discrepancy(const Mesh& mesh, const MeshEdges& edges, const std::vector<int>& a,
                       const std::vector<int>& b);

//! Area-weighted share of labelled truth polygons whose candidate part name equals the truth's.
//! Both are per polygon of `mesh` and must have names; a truth polygon with label -1 does not
//! count; a candidate polygon with label -1 counts as wrong. Throws InputError on missing names,
//! wrong lengths or a truth without labelled polygons.
double label_accuracy(const Mesh& mesh, const Labels& candidate, const Labels& truth);

}  // namespace segtransfer
