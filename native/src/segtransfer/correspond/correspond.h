#pragma once
//! \file correspond.h
//! Skeleton correspondence (thesis chapter 4): which nodes and links of a source skeleton stand
//! for which of a target skeleton, found by a depth-first search over partial correspondences
//! (the correspondence tree) that grows outwards from matched junction pairs.

#include "segtransfer/analysis/surface_functions.h"
#include "segtransfer/core/progress.h"
#include "segtransfer/core/report.h"
#include "segtransfer/skeleton/skeleton.h"

#include <nlohmann/json.hpp>

#include <array>
#include <vector>

namespace segtransfer {

struct CorrespondOptions {
    double t_in = 0.02;     //!< start node pairs: junction pairs with C_node below this (thesis 4.2, 0.02-0.03)
    double t_n = 0.02;      //!< a next node pair or cluster pair is accepted when its C_node is below this (4.3.3; thesis 0.02-0.08)
    int k = 8;              //!< pieces of a link's volume descriptor (4.3.1; thesis 5-10)
    double t_d = 0.05;      //!< node clustering distance / bounding-box diagonal (4.3.3)
    double t_r = 1.5;       //!< node clustering also takes junctions within this x the node's radius (ours: a joint split in two inside one thick body part)
    double epsilon = 0.01;  //!< added to C_struct so two terminals do not cost zero (eq. 4.3)
    double cluster_threshold = 0.25;  //!< link clustering stops when the closest two clusters' volume descriptors differ by more than this x their mean length (average linkage)
    double link_vector_radius = 1.0;  //!< local link vectors are cut at this x the node's inscribed-ball radius (4.3.2)
    double planar_tolerance = 0.1;    //!< smallest / largest singular value of A_pq below which the link vectors are coplanar: a reflection cannot be told from a rotation, so the nearest proper rotation is used instead of rejecting (4.3.2)
    double orientation_prior = 0.5;   //!< weight (per link vector) of the previous node pair's rotation in the rotation fit: keeps left and right consistent where a node's links are coplanar (ours)
    double volume_weight = 1.0;       //!< C_link is multiplied by 1 + this x the mean relative volume-descriptor difference of the matched links (ours; 0 = thesis)
    int max_start_pairs = 4;          //!< most start pairs explored (the lowest C_node below t_in; the best one when none is)
    double branch_tolerance = 0.5;    //!< a link correspondence costing at most (1 + this) x the best at its node pair is explored as a branch of the tree (4.1)
    int max_branches = 3;             //!< most branches from one tree node
    int max_tree_nodes = 400;         //!< tree nodes explored before the search stops branching (the result says stopped_early)
    double max_seconds = 1.0;         //!< wall time before the search stops branching (stopped_early)
    int max_link_assignments = 40320; //!< most link correspondences enumerated at one node pair (8!)
    int max_exhaustive_assignments = 720;  //!< above this many possible link correspondences at a node pair (6!), rotations are seeded from the two largest links and the rest assigned greedily by angle (ours)
    bool agd_along_links = false;     //!< along matched limbs (AGD rising on both sides), pair nodes of equal AGD rather than of equal length fraction (ours)
    double radius_along_links = 0.0;  //!< > 0: along each link pair, pair nodes by a time warping of the two thickness profiles (log radius over the path's median, this weight) and length fractions, so the drop from body to limb meets the drop; 0: by length fraction (4.3.3) (ours)
    double max_length_ratio = 1.5;    //!< a link pair whose lengths (over the square root of each mesh's area) differ by more than this factor is extended past spurs (spur_length) when that gives a pair of consistent lengths (a knee spur on one side only); 0 = off, else >= 1 (ours)
    double spur_length = 2.0;         //!< for max_length_ratio, only junctions whose other links are terminal links shorter than this x the junction's radius, and than half the link the path goes on along, are passed (ours)
    double cost_floor = 1e-6;         //!< normalised costs below this count as this in the leaf product (eq. 4.7)
    double cluster_violation = 3.0;   //!< where the two sides' link clusters have different sizes (a limb whose descriptor left its group: a wing cut short), link correspondences that break the clusters are compared too, at (1 + this) x their cost; 0: only cluster-respecting ones, all when none, as the thesis (4.3.2) (ours)
    bool pair_cluster_links = true;   //!< a cluster pair whose two clusters each hold one link (a torso stub between two junctions) pairs those links too, in the direction the pair's matched links give; false: unmatched, as the thesis (4.3.3) (ours)
    int match_draws = 4;              //!< `match` and the Python module's match only (the transfer's are skeleton_transfer.draws): analyses per mesh (two vertex numberings per MSP spacing, realizations.h), 1..6; 1 = the one analysis as before stop 37 (ours)
    bool match_cross_realizations = true;  //!< `match` only: also match each draw with the other numbering's of its spacing (realization_pairings) (ours)
    double consensus_distance = 0.05;  //!< `match` only: two realizations agree on a target vertex when they carry it within this x the source's bounding-box diagonal; the one the others agree with most is kept (ours)
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(CorrespondOptions, t_in, t_n, k, t_d, t_r, epsilon,
                                                cluster_threshold, link_vector_radius,
                                                planar_tolerance, orientation_prior,
                                                volume_weight, max_start_pairs,
                                                branch_tolerance, max_branches, max_tree_nodes,
                                                max_seconds, max_link_assignments,
                                                max_exhaustive_assignments, agd_along_links, radius_along_links,
                                                max_length_ratio, spur_length, cost_floor, cluster_violation,
                                                pair_cluster_links, match_draws, match_cross_realizations,
                                                consensus_distance)

//! A matched pair of key nodes (junctions, terminals, loop ends). Either side may be a cluster
//! of close junctions taken as one virtual node (4.3.3): its members correspond many-to-many and
//! the links inside it are collapsed (unmatched).
struct KeyNodePair {
    std::vector<int> source;  //!< source skeleton nodes (one, or a cluster)
    std::vector<int> target;  //!< target skeleton nodes
    double cost = 0.0;        //!< C_node (eq. 4.1)
    bool start = false;       //!< a start pair of the search (4.2)
    bool extended = false;    //!< found by link extension (4.3.3): the links on the way are 1-n / n-n
};

//! Matched skeleton paths: a run of source links and a run of target links that stand for the
//! same part, both oriented the same way (away from the node pair they were matched at). Usually
//! one link each; several where link extension skipped a junction on one side.
struct LinkPair {
    std::vector<int> source_links;       //!< source links along the path
    std::vector<bool> source_forward;    //!< per source link: true when its node order runs along the path
    std::vector<int> target_links;       //!< target links along the path
    std::vector<bool> target_forward;    //!< per target link: true when its node order runs along the path
    std::vector<int> source_nodes;       //!< source node chain of the whole path, in path order
    std::vector<int> target_nodes;       //!< target node chain, in path order
    int from_pair = -1;                  //!< KeyNodePair it leaves from
    int to_pair = -1;                    //!< KeyNodePair it arrives at (-1: none, e.g. it closes a loop or no acceptable end was found)
    double cost = 0.0;                   //!< C_link (eq. 4.6) of the link correspondence chosen at from_pair
    double angle = 0.0;                  //!< ang of this pair's local vectors after the rotation (eq. 4.4), 0..1
};

//! The chosen correspondence (the cheapest leaf of the correspondence tree, 4.4).
struct Correspondence {
    std::vector<KeyNodePair> key_pairs;
    std::vector<LinkPair> link_pairs;
    //! Every matched (source node, target node): cluster members many-to-many, and along each
    //! link pair the nodes at the same fraction of the path's length, from both sides.
    std::vector<std::array<int, 2>> node_pairs;
    std::vector<int> source_node_match;  //!< per source node: a matched target node or -1
    std::vector<int> target_node_match;  //!< per target node: a matched source node or -1
    std::vector<std::vector<int>> source_link_match;  //!< per source link: matched target links
    std::vector<std::vector<int>> target_link_match;  //!< per target link: matched source links
    std::vector<int> unmatched_source_nodes, unmatched_target_nodes;
    std::vector<int> unmatched_source_links, unmatched_target_links;
    std::vector<double> node_costs;  //!< C_node of the key pairs of the chosen leaf
    std::vector<double> link_costs;  //!< C_link of each link correspondence of the chosen leaf
    double max_node_cost = 0.0;      //!< C_maxnode over the whole search (4.4)
    double max_link_cost = 0.0;      //!< C_maxlink over the whole search
    double log10_leaf_cost = 0.0;    //!< log10 of C_leaf (eq. 4.7) of the chosen leaf
    int tree_nodes_explored = 0;     //!< tree nodes created (start pairs and link correspondences)
    int leaves = 0;                  //!< complete candidates found
    int unique_leaves = 0;           //!< after removing duplicates (4.4)
    int start_pairs = 0;             //!< start pairs explored
    bool stopped_early = false;      //!< a bound (tree nodes, time, assignments) cut the search
    double seconds = 0.0;
};

//! Matches two skeletons. `fs` / `ft` are the analyses the skeletons were extracted from (AGD
//! and MSP per vertex). Never fails on the shapes of the skeletons: parts with no counterpart
//! come back unmatched. Report: seconds "correspond"; counters correspond.tree_nodes,
//! correspond.leaves, correspond.node_pairs, correspond.link_pairs; warnings
//! correspond_empty_skeleton, correspond_no_start_below_t_in, correspond_stopped_early,
//! correspond_cluster_fallback. Throws CancelledError when cancelled.
Correspondence match_skeletons(const Skeleton& source, const SurfaceFunctions& fs,
                               const Skeleton& target, const SurfaceFunctions& ft,
                               const CorrespondOptions& options, const Progress& progress,
                               Report& report);

//! {"source": skeleton, "target": skeleton, "node_pairs": [[s, t], ...], "key_node_pairs",
//!  "link_pairs", "unmatched": {...}, "costs": {...}, "tree_nodes_explored", ...}
nlohmann::json correspondence_to_json(const Skeleton& source, const Skeleton& target,
                                      const Correspondence& c);

//! Per skeleton node: the label covering most of its vertices (`which`: owned, the benchmark's
//! node labels; collapsed, the transfer's) (a vertex takes the label of the most of its
//! triangles; -1 where none is labelled). `triangle_labels` per triangle.
std::vector<int> majority_node_labels(const Skeleton& skeleton, const Mesh& mesh,
                                      const std::vector<int>& triangle_labels, NodeVertices which);

//! How much of the source skeleton's length was matched and agrees in label.
struct CorrespondenceScore {
    double matched_fraction = 0.0;  //!< matched source length / labelled source length
    double agreement = 0.0;         //!< of the matched labelled length: share whose label equals the matched target node's
};
//! Each source node weighs half the length of its edges; nodes with label -1 are left out.
//! Labels are compared by value (map names to common values first).
CorrespondenceScore score_correspondence(const Skeleton& source, const Skeleton& target,
                                         const Correspondence& c,
                                         const std::vector<int>& source_node_labels,
                                         const std::vector<int>& target_node_labels);

}  // namespace segtransfer
