#pragma once
//! \file msp_gradient.h
//! MSP gradient (thesis 3.2, after Alliez et al.'s curvature tensor):
//! grad MSP(p) = 1/|B| * || sum over edges e in B of (MSP(e_i) - MSP(e_j)) |e ∩ B| e_unit ||.

#include "segtransfer/analysis/mesh_topology.h"
#include "segtransfer/core/mesh.h"
#include "segtransfer/core/progress.h"

#include <vector>

namespace segtransfer {

//! MSP gradient of every vertex. B is the part of the surface within Euclidean distance
//! `radius` of p reached through edges from p (so a nearby, unconnected surface does not count);
//! |B| its area (sum of the vertex areas inside), |e ∩ B| the length of e inside the ball.
//! `radius` is in mesh units and is raised to 1.5 mean edge lengths where the mesh is coarser,
//! so B always holds p's ring. A linear function f = g.x has a value proportional to |g|; the
//! result is dimensionless (it does not change when the mesh is scaled).
//! With skip_hops = k > 0 the sum is evaluated only at a maximal set of vertices more than k
//! edges apart (spaced_vertices) and the others take the mean of their evaluated neighbours,
//! breadth first; the caller keeps k small against the ball (see analyse_surface).
std::vector<double> compute_msp_gradient(const Mesh& mesh, const MeshTopology& topo,
                                         const std::vector<double>& msp, double radius,
                                         const Progress& progress, int skip_hops = 0);

}  // namespace segtransfer
