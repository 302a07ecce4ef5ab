#pragma once
//! \file canonical_order.h
//! A numbering of a mesh that depends only on its geometry, so that the analysis and the
//! skeleton give the same result however the file listed the vertices and triangles.

#include "segtransfer/core/mesh.h"

#include <vector>

namespace segtransfer {

//! Vertices sorted by their edge-path distance from an extremity of their piece, then by
//! position (z, x, y; coincident vertices keep their relative order); triangles by their
//! corners' new indices after rotating each triangle to start at its smallest (the orientation
//! is kept). The extremity (`start`): 0, the vertex farthest from the area-weighted centroid;
//! 1, the vertex farthest by edge paths from that one (the other end of the piece). Start 2 is
//! start 0's vertex order under a fixed pseudo-random permutation: as independent of the file,
//! with no spatial structure (a random renumbering that every copy of the mesh gets alike).
struct CanonicalOrder {
    std::vector<int> vertex;       //!< canonical index -> mesh vertex
    std::vector<int> vertex_rank;  //!< mesh vertex -> canonical index
    std::vector<int> triangle;     //!< canonical index -> mesh triangle
    bool identity = true;          //!< the mesh is numbered canonically already
};

//! The canonical numbering of `mesh` from extremity `start` (0, 1 or 2, above).
CanonicalOrder canonical_order(const Mesh& mesh, int start = 0);

//! `mesh` renumbered by `order` (positions, triangles with rotated corners, triangle_polygon).
Mesh renumber_mesh(const Mesh& mesh, const CanonicalOrder& order);

//! Per-vertex values of the renumbered mesh put back in the mesh's vertex order.
template <class T>
std::vector<T> to_mesh_order(const std::vector<T>& canonical, const CanonicalOrder& order) {
    std::vector<T> out(canonical.size());
    for (size_t i = 0; i < canonical.size() && i < order.vertex.size(); ++i)
        out[order.vertex[i]] = canonical[i];
    return out;
}

//! Per-vertex values of the mesh in the canonical vertex order.
template <class T>
std::vector<T> to_canonical_order(const std::vector<T>& values, const CanonicalOrder& order) {
    std::vector<T> out(values.size());
    for (size_t i = 0; i < values.size() && i < order.vertex.size(); ++i)
        out[i] = values[order.vertex[i]];
    return out;
}

}  // namespace segtransfer
