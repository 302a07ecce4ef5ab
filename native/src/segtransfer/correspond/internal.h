#pragma once
// Internals of the correspondence stage shared by its .cpp files (not installed, not public).

#include "segtransfer/correspond/correspond.h"

#include <Eigen/Core>

#include <vector>

namespace segtransfer::correspond_detail {

//! Leaving a key node along a link: `forward` when the link's node order starts at that node.
//! A loop link (both ends the same node) is left both ways.
struct HalfLink {
    int link = -1;
    bool forward = true;
    int from = -1;  //!< the key node it leaves
    int far = -1;   //!< the key node at the other end
    bool operator==(const HalfLink& o) const { return link == o.link && forward == o.forward; }
};

//! A skeleton seen as a graph of key nodes (link ends) joined by links, with per-node features.
struct SkeletonGraph {
    const Skeleton* s = nullptr;
    double mean_msp = 1.0;           //!< length-weighted mean node MSP (descriptor scale)
    std::vector<double> link_length;
    double total_length = 0.0;       //!< sum of link lengths (> 0)
    std::vector<double> node_agd;    //!< mean normalised AGD of the vertices that collapsed into the node (Skeleton::collapsed_of)
    std::vector<double> node_msp;    //!< mean MSP of those vertices
    std::vector<std::vector<HalfLink>> leaving;  //!< per node (empty for inner link nodes)
    std::vector<int> key_nodes;      //!< nodes that end a link
    std::vector<int> junctions;      //!< key nodes with three or more half-links
    double diagonal = 0.0;           //!< bounding-box diagonal of the node balls
    double scale = 1.0;              //!< square root of the mesh's area (> 0): lengths compared across meshes

    int node_count() const { return s->node_count(); }
    bool is_key(int n) const { return !leaving[n].empty(); }
    bool is_junction(int n) const { return leaving[n].size() >= 3; }
    //! Node chain of a half-link, from `from` to `far`.
    std::vector<int> chain(const HalfLink& h) const;
};

SkeletonGraph build_graph(const Skeleton& s, const SurfaceFunctions& f);

//! match_skeletons on graphs built before (build_graph; each keeps a pointer to its skeleton),
//! so that one skeleton's graph serves several correspondences. Correspondence::seconds is the
//! search's alone here.
Correspondence match_graphs(const SkeletonGraph& gs, const SkeletonGraph& gt,
                            const CorrespondOptions& options, const Progress& progress,
                            Report& report);

//! Half-links leaving a cluster of key nodes, links inside the cluster left out.
std::vector<HalfLink> external_links(const SkeletonGraph& g, const std::vector<int>& cluster);

//! The links inside a cluster of key nodes (between two of its members), each once, as the
//! half-link in its forward direction.
std::vector<HalfLink> internal_links(const SkeletonGraph& g, const std::vector<int>& cluster);

//! Size of the sub-skeleton behind each half-link (4.2): total length of the links reached
//! without entering the cluster, over the skeleton's length, divided by the number of the
//! half-links that reach the same sub-skeleton (loops).
std::vector<double> subskeleton_sizes(const SkeletonGraph& g, const std::vector<int>& cluster,
                                      const std::vector<HalfLink>& links);

//! Shortest distances (along links) from a cluster through one of its half-links, without
//! entering the cluster or any node with blocked[n]; `via[n]` is the half-link that reached n.
struct Reach {
    std::vector<double> distance;  //!< +inf where not reached
    std::vector<HalfLink> via;
    std::vector<int> order;        //!< reached key nodes, nearest first
    //! Half-links from the start to n, in order.
    std::vector<HalfLink> path_to(int n) const;
};
Reach reach_through(const SkeletonGraph& g, const std::vector<int>& cluster, const HalfLink& h,
                    const std::vector<char>& blocked);

//! C_struct of eq. 4.3 for two size lists taken in the given order (sort first for C_node).
double struct_cost(std::vector<double> a, std::vector<double> b, double epsilon);

//! Node-pair cost C_node (eq. 4.1) of two clusters (a single node is a cluster of one).
double node_cost(const SkeletonGraph& gs, const std::vector<int>& cs, const SkeletonGraph& gt,
                 const std::vector<int>& ct, double epsilon);

//! Junctions within max(`radius`, `radius_factor` x the seed's radius) of `seed` reachable from
//! it through such junctions (4.3.3), never entering a blocked node; `seed` first. A terminal
//! seed is a cluster of one.
std::vector<int> cluster_around(const SkeletonGraph& g, int seed, double radius,
                                double radius_factor, const std::vector<char>& blocked);

//! Volume descriptor (4.3.1): mean MSP of k equal pieces of the longest path behind h.
Eigen::VectorXd volume_descriptor(const SkeletonGraph& g, const std::vector<int>& cluster,
                                  const HalfLink& h, int k);

//! Average-linkage hierarchical clustering of descriptors on the L2 distance; returns a cluster
//! id per descriptor. Stops when the closest two clusters differ by more than `threshold` x
//! their mean descriptor length.
std::vector<int> cluster_links(const std::vector<Eigen::VectorXd>& descriptors, double threshold);

//! Origin and inscribed-ball radius of a cluster (mean position and radius of its nodes).
void cluster_ball(const SkeletonGraph& g, const std::vector<int>& cluster, Eigen::Vector3d& origin,
                  double& radius);

//! Unit local vector of a half-link (4.3.2): from `origin` to where the link leaves the ball.
Eigen::Vector3d local_vector(const SkeletonGraph& g, const HalfLink& h,
                             const Eigen::Vector3d& origin, double radius);

//! Best rotation R minimising sum |R q_i - p_i|^2 (shape matching, polar decomposition of
//! A_pq). Returns false when R would be a reflection of a non-coplanar configuration.
//! `apq_extra` is added to A_pq (the orientation prior, weighted).
bool fit_rotation(const std::vector<Eigen::Vector3d>& p, const std::vector<Eigen::Vector3d>& q,
                  const Eigen::Matrix3d& apq_extra, double planar_tolerance,
                  Eigen::Matrix3d& rotation);

//! ang of eq. 4.4 for unit vectors: acos(p . R q) / pi.
double angle_cost(const Eigen::Vector3d& p, const Eigen::Vector3d& rq);

//! The links still to match at one side of a node pair.
struct LinkSide {
    std::vector<HalfLink> links;
    std::vector<double> sizes;               //!< sub-skeleton sizes (unsorted, 4.3.2)
    std::vector<Eigen::Vector3d> vectors;    //!< unit local vectors
    std::vector<int> cluster;                //!< link cluster id per link (4.3.1)
    std::vector<Eigen::VectorXd> descriptors;  //!< volume descriptors over the skeleton's mean MSP
    bool has_in = false;                     //!< the link the search arrived by is known
    Eigen::Vector3d in_vector = Eigen::Vector3d::Zero();  //!< its local vector (a fixed pair)
};

//! One link correspondence at a node pair.
struct Assignment {
    std::vector<int> map;        //!< per source link: index of its target link, or -1
    std::vector<double> angles;  //!< per source link: ang (eq. 4.4), or 0
    double c_struct = 0.0, c_spatial = 0.0, cost = 0.0;  //!< eqs. 4.3, 4.5, 4.6
    double c_volume = 0.0;       //!< mean relative volume-descriptor difference of the pairs
    bool respects_clusters = true;  //!< grouped links to grouped links, one cluster to one cluster
    bool surcharged = false;        //!< cost includes the cluster_violation surcharge
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  //!< target -> source
};

//! Every cluster-respecting, reflection-free correspondence of the smaller side's links into
//! the larger side's, cheapest first; where the two sides' cluster sizes differ and
//! options.cluster_violation > 0, the others too, at (1 + cluster_violation) x their cost
//! (Assignment::surcharged). `fallback` is set when no correspondence respected the
//! clusters (then all are considered); `truncated` when max_link_assignments cut enumeration.
//! `prior` (or null) is the rotation of the node pair the search came from: it settles the
//! orientation where the link vectors alone cannot (coplanar links).
std::vector<Assignment> match_links(const LinkSide& s, const LinkSide& t,
                                    const CorrespondOptions& options, const Eigen::Matrix3d* prior,
                                    bool& fallback, bool& truncated);

}  // namespace segtransfer::correspond_detail
