#pragma once
//! \file feature.h
//! Dihedral feature per vertex (used by the boundary snakes of chapter 5).

#include "segtransfer/analysis/mesh_topology.h"
#include "segtransfer/core/mesh.h"

#include <vector>

namespace segtransfer {

//! Per-vertex dihedral values.
struct DihedralFeature {
    //! Mean over the vertex's interior edges of the angle between the two face normals
    //! (0 = flat), divided by the largest such mean on the mesh: [0, 1].
    std::vector<double> feature;
    //! Mean signed dihedral angle in radians: positive where the surface is convex, negative
    //! where it is concave (creases between parts are concave).
    std::vector<double> concavity;
};

//! Boundary and non-manifold edges do not count; a vertex with none of its edges interior gets 0.
DihedralFeature compute_dihedral_feature(const Mesh& mesh, const MeshTopology& topo);

}  // namespace segtransfer
