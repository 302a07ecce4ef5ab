#pragma once
//! \file skeleton.h
//! The MSP curve skeleton (thesis 3.3): nodes that own mesh vertices, joined by links.

#include "segtransfer/analysis/surface_functions.h"
#include "segtransfer/core/mesh.h"
#include "segtransfer/core/progress.h"
#include "segtransfer/core/report.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace segtransfer {

struct SkeletonOptions {
    int shrink_smoothing_iterations = 3; //!< Laplacian passes (weight 1/2) over the shrunk vertices
    double shape_weight = 1.0;           //!< w_a of Au et al. 2008: weight of the line-quadric cost of a collapse
    double sampling_weight = 0.1;        //!< w_b of Au et al. 2008: weight of the edge-length (sampling) cost
    double node_spacing = 0.01;          //!< distance between neighbouring link nodes / bounding-box diagonal
    double prune_protrusion = 1.0;       //!< a terminal branch reaching less than this x its radius beyond its junction's radius is surface detail and is removed
    int prune_rounds = 8;                //!< most pruning passes (each removes at most one branch per junction)
    int link_smoothing_iterations = 4;   //!< Laplacian passes (weight 1/2) over the inner nodes of each link
    double junction_merge = 1.0;         //!< two junctions joined by a link shorter than this x the larger of their radii, on no cycle, become one; 0 = off
    int junction_merge_rounds = 64;      //!< most junction merges
    double extremity_reach = 1.2;        //!< an AGD extremity farther than this x the radius of its (non-terminal) node gets a terminal of its own; 0 = off
    double loop_min_perimeter = 3.0;     //!< a loop shorter than this x 2 pi x its mean radius is contraction noise and is cut
    int hand_over = 3;                   //!< after resampling, a junction may hand its vertices to this many nodes of each of its chains (the nearest by shrunk point); 0 = every inner node of the chain
    bool terminals_hand_over = false;    //!< terminals may hand theirs over too (false: a terminal keeps every vertex it collapsed)
    bool spread_ownership = true;        //!< after smoothing, each vertex is owned by the node nearest to its shrunk point among its collapse node and the nodes of that node's links, terminals excepted (a terminal takes no other node's vertices), so inner link nodes own vertices too (SkeletonNode::vertices); false: the owners are the collapse nodes
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(SkeletonOptions, shrink_smoothing_iterations, shape_weight,
                                                sampling_weight, node_spacing, prune_protrusion,
                                                prune_rounds, link_smoothing_iterations,
                                                extremity_reach, junction_merge, junction_merge_rounds,
                                                loop_min_perimeter, hand_over,
                                                terminals_hand_over, spread_ownership)

//! A skeleton node: a point inside the solid with the mesh vertices it stands for.
struct SkeletonNode {
    Vec3 position = Vec3::Zero();
    double radius = 0.0;        //!< local MSP radius: mean SurfaceFunctions::local_radius of the vertices that collapsed into it (Skeleton::collapsed_of)
    std::vector<int> vertices;  //!< owned mesh vertices (0-based, ascending): the surface the node stands for
};

//! Which vertices of a node: those it owns (SkeletonNode::vertices) or those that collapsed into
//! it (Skeleton::collapsed).
enum class NodeVertices { owned, collapsed };

//! A chain of nodes between two ends (junctions or terminals); both ends are the same node for a
//! loop. A node with no neighbour (a mesh piece too small to have a curve) is a link of one node.
struct SkeletonLink {
    std::vector<int> nodes;  //!< node indices along the link, end to end
};

//! The curve skeleton. Every mesh vertex is owned by exactly one node. A node is a junction when
//! it has three or more neighbours, a terminal when it has one.
struct Skeleton {
    std::vector<SkeletonNode> nodes;
    std::vector<SkeletonLink> links;
    std::vector<std::vector<int>> node_neighbors;  //!< adjacency (sorted), one entry per node
    std::vector<int> vertex_node;                  //!< mesh vertex -> owning node
    //! The vertices each node collapsed into it (after the hand-over of step 7), ascending, and
    //! mesh vertex -> that node; both empty when they are the owned ones
    //! (SkeletonOptions::spread_ownership false). The correspondence's node descriptors and the
    //! transfer read these (docs/stages/skeleton.md, step 9).
    std::vector<std::vector<int>> collapsed;
    std::vector<int> collapse_node;

    int node_count() const { return static_cast<int>(nodes.size()); }
    //! The vertices that collapsed into `node` (its owned ones without a spread).
    const std::vector<int>& collapsed_of(int node) const {
        return collapsed.empty() ? nodes[node].vertices : collapsed[node];
    }
    const std::vector<int>& vertices_of(int node, NodeVertices which) const {
        return which == NodeVertices::owned ? nodes[node].vertices : collapsed_of(node);
    }
    //! The node vertex v collapsed into (-1 when v is out of range or has none).
    int collapsed_into(int v) const;
    int degree(int node) const { return static_cast<int>(node_neighbors[node].size()); }
    bool is_junction(int node) const { return degree(node) >= 3; }
    bool is_terminal(int node) const { return degree(node) == 1; }
    //! Links that start or end at `node`.
    std::vector<int> links_at(int node) const;
    //! Length of a link's polyline.
    double link_length(int link) const;
    //! Independent cycles (edges - nodes + components of the node graph).
    int loop_count() const;
    int component_count() const;
};

//! Extracts the skeleton: shrink every vertex inwards by its MSP radius, contract the shrunk
//! mesh to a curve by edge collapse (Au et al. 2008 costs), hand the vertices of each collapsed
//! vertex to the survivor, cut contraction loops, prune surface-detail branches, resample the
//! links to `node_spacing`, re-centre and smooth them, then (SkeletonOptions::spread_ownership)
//! give each vertex to the nearest node of the links through the node it collapsed into, keeping
//! the collapse in Skeleton::collapsed. See docs/stages/skeleton.md.
//! `functions` must come from analyse_surface on the same mesh. Report: seconds under
//! "skeleton.shrink", "skeleton.contract", "skeleton.links"; counters skeleton.nodes,
//! skeleton.junctions, skeleton.terminals, skeleton.loops; warnings skeleton_*.
Skeleton extract_skeleton(const Mesh& mesh, const SurfaceFunctions& functions,
                          const SkeletonOptions& options, const Progress& progress, Report& report);

//! A mesh's surface functions and its skeleton.
struct SurfaceSkeleton {
    SurfaceFunctions functions;
    Skeleton skeleton;
};

//! analyse_surface (with `earlier` as there) and then extract_skeleton, the same result, with
//! the skeleton's shrink and contraction (which need only the MSP; the contraction runs on one
//! core) computed while the MSP gradient, AGD and dihedral feature are. The stage seconds then
//! overlap; the report's "analysis_and_skeleton" is the wall time of the whole.
SurfaceSkeleton analyse_and_extract(const Mesh& mesh, const AnalysisOptions& analysis,
                                    const SkeletonOptions& options, const Progress& progress,
                                    Report& report, const SurfaceFunctions* earlier = nullptr);

//! {"nodes": [{"position": [x, y, z], "radius": r, "vertices": [...]}, ...],
//!  "links": [{"nodes": [...]}, ...]}
nlohmann::json skeleton_to_json(const Skeleton& skeleton);
//! Reads what skeleton_to_json wrote (InputError on a malformed document); fills adjacency and
//! vertex_node from the links and nodes.
Skeleton skeleton_from_json(const nlohmann::json& j);

//! Writes the skeleton as OBJ: one `v` per node, one `l` polyline per link (atomic write; IoError).
void write_skeleton_obj(const std::string& path, const Skeleton& skeleton);

}  // namespace segtransfer
