#pragma once
//! \file mesh.h
//! The polygon input and the triangulated mesh every stage works on.

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <vector>

namespace segtransfer {

using Vec3 = Eigen::Vector3d;

//! Polygons as they come from Blender or a file: positions plus flat indices + sizes.
struct PolygonSoup {
    std::vector<Vec3> positions;  //!< one per vertex
    std::vector<int> indices;     //!< vertex indices of all polygons, concatenated
    std::vector<int> sizes;       //!< number of corners of each polygon
};

//! What intake measured about the mesh (counted, not refused).
struct MeshStats {
    int components = 0;       //!< connected components (by shared vertices)
    int boundary_loops = 0;   //!< closed loops of boundary edges
    int boundary_edges = 0;   //!< edges with exactly one triangle
    int genus = 0;            //!< per-component genus summed (Euler characteristic based)
    int euler = 0;            //!< V - E + F of the triangulation
    int isolated_vertices = 0;  //!< vertices used by no face (kept, ignored by stages)
    bool closed = false;      //!< no boundary edges
    bool manifold = true;     //!< every edge has <= 2 triangles, every vertex one fan
    bool is_triangle_input = true;  //!< every input polygon was a triangle
};

//! Triangulated mesh. Triangles keep the polygon they came from so labels can go back per
//! original polygon.
struct Mesh {
    std::vector<Vec3> positions;                //!< one per vertex
    std::vector<std::array<int, 3>> triangles;  //!< counter-clockwise vertex indices
    std::vector<int> triangle_polygon;          //!< triangle -> original polygon index
    int polygon_count = 0;                      //!< number of original polygons
    MeshStats stats;                            //!< filled by intake

    int vertex_count() const { return static_cast<int>(positions.size()); }
    int triangle_count() const { return static_cast<int>(triangles.size()); }
};

//! Area of triangle t.
double triangle_area(const Mesh& mesh, int t);
//! Centroid of triangle t.
Vec3 triangle_centroid(const Mesh& mesh, int t);
//! Unit normal of triangle t (zero vector for a degenerate triangle).
Vec3 triangle_normal(const Mesh& mesh, int t);
//! Areas of all triangles.
std::vector<double> triangle_areas(const Mesh& mesh);
//! Area of each original polygon (sum of its triangles).
std::vector<double> polygon_areas(const Mesh& mesh);
//! Length of the diagonal of the axis-aligned bounding box.
double bounding_box_diagonal(const Mesh& mesh);

}  // namespace segtransfer
