#pragma once
//! \file mesh_topology.h
//! Adjacency of a triangle mesh that the analysis and skeleton stages walk: vertex rings,
//! triangle neighbours across edges, unique edges, vertex normals and areas.

#include "segtransfer/core/mesh.h"

#include <Eigen/Geometry>

#include <array>
#include <vector>

namespace segtransfer {

//! Immutable adjacency of one Mesh. Edge `i` of triangle t joins corners i and (i + 1) % 3.
//! An edge with one triangle (a hole) or with more than two (non-manifold) has no neighbour
//! across it (-1): walkers stop there.
struct MeshTopology {
    //! Compressed rows: the neighbours of vertex v are
    //! vertex_neighbors[vertex_neighbor_start[v] .. vertex_neighbor_start[v + 1]).
    std::vector<int> vertex_neighbor_start;
    std::vector<int> vertex_neighbors;
    //! Compressed rows of the triangles around each vertex.
    std::vector<int> vertex_triangle_start;
    std::vector<int> vertex_triangles;
    //! Triangle across edge i of t, or -1 (boundary or non-manifold edge).
    std::vector<std::array<int, 3>> triangle_neighbors;
    //! Index of the shared edge inside the neighbouring triangle (valid where the neighbour is).
    std::vector<std::array<signed char, 3>> triangle_neighbor_edge;
    //! Unique undirected edges (a < b).
    std::vector<std::array<int, 2>> edges;
    //! Angle-weighted unit vertex normals (zero for a vertex in no or only degenerate faces).
    std::vector<Vec3> vertex_normals;
    //! One third of the area of the triangles around each vertex.
    std::vector<double> vertex_areas;
    //! Connected component of each vertex (through edges); isolated vertices get their own.
    std::vector<int> vertex_component;
    int component_count = 0;
    int boundary_edge_count = 0;      //!< edges with exactly one triangle
    int nonmanifold_edge_count = 0;   //!< edges with three or more triangles
    double mean_edge_length = 0.0;
    double bbox_diagonal = 0.0;

    int vertex_degree(int v) const { return vertex_neighbor_start[v + 1] - vertex_neighbor_start[v]; }
};

//! Builds the adjacency in O(F log F). Never throws on odd input (holes, non-manifold edges,
//! isolated vertices); it counts them.
MeshTopology build_topology(const Mesh& mesh);

}  // namespace segtransfer
