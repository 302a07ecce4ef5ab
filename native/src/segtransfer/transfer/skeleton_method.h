#pragma once
//! \file skeleton_method.h
//! The `skeleton` method: analyse both meshes (thesis ch. 3), extract and match their skeletons
//! (ch. 4), carry the source's part of every skeleton node to its matched target node, and label
//! the target's surface from the nodes its vertices collapsed into ("node-owner labels";
//! Skeleton::collapsed_of: the transfer reads the collapse, not the spread ownership). Then, with
//! `refine_boundaries`, every source boundary is carried over by chapter 5 (association, link
//! ratio by volumetric analysis, cutting regions, cylindrical parameterisation, snake) and the
//! target is cut along the transferred boundaries; each piece takes the part of the skeleton
//! portion it holds. A boundary that cannot be transferred is skipped with a warning and the
//! node-owner labels stay there (docs/stages/transfer.md, "Assembly").

#include "segtransfer/analysis/surface_functions.h"
#include "segtransfer/core/mesh.h"
#include "segtransfer/core/progress.h"
#include "segtransfer/core/report.h"
#include "segtransfer/correspond/correspond.h"
#include "segtransfer/skeleton/skeleton.h"
#include "segtransfer/transfer/anchored.h"
#include "segtransfer/transfer/association.h"
#include "segtransfer/transfer/boundaries.h"
#include "segtransfer/transfer/cutting_region.h"
#include "segtransfer/transfer/cylinder_param.h"
#include "segtransfer/transfer/labels_out.h"
#include "segtransfer/transfer/piece_counts.h"
#include "segtransfer/transfer/snakes.h"
#include "segtransfer/transfer/volumetric.h"

#include <nlohmann/json.hpp>

#include <vector>

namespace segtransfer {

struct SkeletonTransferOptions {
    bool second_opinion = true;      //!< run the chain on several analyses of each mesh (draws: both vertex numberings, analysis.canonical_order as set and flipped, at one or more MSP spacings; source and target) and keep the realization judged nearest the source (part areas, thicknesses: thickness_weight, matched_weight, consensus_weight); false: one analysis, one run
    int draws = 4;                   //!< with second_opinion, analyses of each mesh (2-6): draw k is numbered as analysis.canonical_order when k is even and flipped when odd (with analysis.geometric_draws: canonical starts 0 and 2), and traces the MSP with analysis.msp_skip_hops_offset + k / 2 more hops; draws of the same spacing (k / 2) are matched with each other. 2: the two numberings (about 2/3 of the time); 4: those and both again at one hop more (docs/stages/transfer.md, "Draws")
    bool cross_realizations = true;  //!< with second_opinion, also match the source on each numbering with the target on the other numbering of the same spacing (four realizations per two draws; two more correspondences and labellings, no more analysis)
    double thickness_weight = 1.0;   //!< with second_opinion, a realization is judged by its part area distance plus this x its part thickness distance (thickness.h; ln units) from the source's; 0: part areas only
    double matched_weight = 0.3;     //!< with second_opinion, a realization's judged distance (above) minus this x the share of the target's skeleton nodes its correspondence labelled directly is what the choice minimises: of two realizations whose parts measure alike, the one that matched more of the target (docs/stages/transfer.md, "Second opinion"); 0: judged distance only
    double consensus_weight = 0.5;   //!< with second_opinion, plus this x (1 - the realization's mean label agreement with the other realizations) in what the choice minimises: a realization that disagrees with the others is a lucky draw more often than a right one, even when its parts measure nearer the source's (docs/stages/transfer.md, "Consensus"); 0: not counted
    double layout_weight = 0.0;      //!< with second_opinion, plus this x the realization's layout distance (1 - the correlation of its parts' distances apart along the surface with the source's, layout.h) in what the choice and the vote weigh: a hand whose fingers are labelled in mirrored or shifted order has the source's part areas and thicknesses but not their layout; 0: not measured (off: 0.5 did not measure better on the benchmark, docs/stages/transfer.md, "Layout")
    double foreign_weight = 0.0;     //!< with second_opinion, plus this x the realization's share of border length between parts that do not touch on the source (foreign_border_share, layout.h; auto.foreign_border_min_share says which touch) in what the choice minimises and the vote weighs: a realization that puts a hand beside a thigh; 0: not measured
    double residual_weight = 0.0;    //!< with second_opinion, plus this x the realization's anchored residual (how far its carried target lands from the source's surface, anchored.h; in units of the source's RMS radius) in what the choice minimises and the vote weighs: a correspondence that pairs a wing with the fuselage carries the wing's surface off the source; 0: not counted (docs/stages/transfer.md, "Residual")
    double vote_temperature = 0.15;  //!< with second_opinion, every realization votes on each target triangle's part with weight exp(-d / this), d = how much more its chosen-by value (above) is than the kept one's (the kept one: weight 1, and it wins ties), so realizations that measure about as well as the kept one correct its stray triangles and those far behind hardly count (docs/stages/transfer.md, "Vote"); 0: the kept realization's labels as they are
    double vote_min_agreement = 0.0; //!< with the vote, a realization whose labels agree with the kept one's on less than this share of the area does not vote: it reads the target another way rather than correcting the kept one's stray triangles (docs/stages/transfer.md, "Vote"); 0: every realization within the temperature votes
    bool repair_pieces = false;      //!< with second_opinion, each realization's parts are repaired where their pieces differ from the source's: a piece (of one part and one target skeleton link) given to a part with fewer pieces than on the source (three handles and one jaw where the source has two of each), or two pieces exchanging their parts, when that lowers the judged distance (areas + thickness_weight x thicknesses) by pieces.min_gain (piece_counts.h); off: it lifts Plier but costs Hand, Human, Chair and Cup (docs/stages/transfer.md, "Piece repair")
    PieceRepairOptions pieces;       //!< the piece repair's options
    int smoothing_rounds = 3;        //!< majority-filter passes over triangle neighbours of the node-owner labels (0 = none)
    bool refine_boundaries = false;  //!< carry every source boundary over by chapter 5 and cut the target along them (false: node-owner labels only)
    bool use_snakes = false;         //!< refine each mapped boundary by the snake of 5.6 (false: the mapped boundary is snapped as it is)
    bool volumetric_ratio = true;    //!< infer the target link ratio from matched MSP-gradient boundaries (5.3); false: the target boundary sits at the source's link ratio along the matched path
    double max_border_shift = 1.0;   //!< a transferred boundary is kept only when its mean distance to the node-owner border of the same two parts is at most this x the local link radius (warning transfer_boundary_implausible); a large value keeps every one
    bool anchored_labels = true;     //!< label each target triangle by the nearest source triangle after the local rigid motion of its nodes (anchored.h); false: by its node's matched source node (node-owner labels)
    AnchoredOptions anchored;        //!< the anchored labels' options
    double home_share = 0.5;         //!< a node-owner region belongs to the cut piece holding more than this share of its area; a piece that several regions of different parts belong to keeps the node-owner labels (an untransferred boundary inside)
    BoundaryOptions boundaries;      //!< source boundaries (5.1)
    AssociationOptions association;  //!< boundary -> link (5.2)
    VolumetricOptions volumetric;    //!< target link ratio (5.3)
    CuttingRegionOptions cutting_region;  //!< cutting regions (5.4)
    CylinderOptions cylinder;        //!< cylindrical parameterisation and u alignment (5.5)
    SnakeOptions snakes;             //!< snake refinement (5.6)
    LabelsOutOptions labels_out;     //!< snapping, cutting, slivers
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(SkeletonTransferOptions, second_opinion, draws,
                                                cross_realizations, thickness_weight,
                                                matched_weight, consensus_weight, layout_weight,
                                                foreign_weight, residual_weight, vote_temperature,
                                                vote_min_agreement,
                                                repair_pieces, pieces, smoothing_rounds,
                                                refine_boundaries, use_snakes, volumetric_ratio,
                                                max_border_shift, anchored_labels, anchored,
                                                home_share,
                                                boundaries, association, volumetric,
                                                cutting_region, cylinder, snakes, labels_out)

//! One side of the method, computed once per mesh by analyse_and_extract (skeleton.h; the
//! source is reused for every target).
using AnalysedMesh = SurfaceSkeleton;

//! Per-target-triangle labels through the skeleton correspondence. `source_triangle_labels`
//! (per source triangle) are what the boundaries are extracted from; `source_node_labels` (per
//! source skeleton node, correspond.h majority_node_labels) give the node-owner labels.
//! Report data "skeleton_transfer": nodes matched and propagated, the correspondence's search
//! counters, "source_parts_without_counterpart" (label values of source parts that no target
//! node took) and, with refinement, "boundaries" (per source boundary: transferred or the
//! reason it was skipped). Warnings: skeleton_part_missing (per missing part), and for a
//! skipped boundary transfer_boundary_* or the block's own code (where = "boundary <i>").
//! Seconds: "transfer" (all of it), "transfer.refine" (the chapter-5 part).
std::vector<int> transfer_by_skeleton(const Mesh& source, const AnalysedMesh& source_analysis,
                                      const std::vector<int>& source_triangle_labels,
                                      const std::vector<int>& source_node_labels,
                                      const Mesh& target, const AnalysedMesh& target_analysis,
                                      const CorrespondOptions& correspond,
                                      const SkeletonTransferOptions& options,
                                      const Progress& progress, Report& report);

//! The same without the source's triangle labels: node-owner labels only (no boundary can be
//! extracted); with `refine_boundaries` on it says so once (warning
//! skeleton_refine_needs_labels). Kept for callers that only have node labels.
std::vector<int> transfer_by_skeleton(const Mesh& source, const AnalysedMesh& source_analysis,
                                      const std::vector<int>& source_node_labels,
                                      const Mesh& target, const AnalysedMesh& target_analysis,
                                      const CorrespondOptions& correspond,
                                      const SkeletonTransferOptions& options,
                                      const Progress& progress, Report& report);

}  // namespace segtransfer
