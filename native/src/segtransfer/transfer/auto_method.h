#pragma once
//! \file auto_method.h
//! The `auto` method: run `nearest` and `skeleton` on a target and keep, for the whole target,
//! the one whose result is more plausible; the report says which decided and why
//! (docs/stages/transfer.md, "auto"). Plausibility uses only what is known without ground
//! truth: how well the rigid alignment fits (its chamfer), how much of the source skeleton the
//! correspondence matched, and how far each result's part areas are from the source's.

#include "segtransfer/core/mesh.h"
#include "segtransfer/core/report.h"
#include "segtransfer/correspond/realizations.h"

#include <nlohmann/json.hpp>

#include <functional>
#include <map>
#include <string>
#include <vector>

namespace segtransfer {

struct AutoOptions {
    double trust_chamfer = 0.08;       //!< nearest decides when its best alignment's chamfer (mean surface distance / mesh radius) is at most this: the shapes fit rigidly
    double min_matched_share = 0.6;    //!< the skeleton result is plausible only when its correspondence labelled at least this share of the target's skeleton nodes directly (not by propagation)
    double max_share_distance = 0.25;  //!< ... and when its part areas differ from the source's by at most this (total variation, 0-1)
    bool guide_rigid = true;           //!< among the rigid alignment candidates whose chamfer is within `chamfer_slack` of the best, use the one whose labels agree best with the skeleton method's (resolves symmetric flips)
    double chamfer_slack = 0.25;       //!< relative: candidates up to (1 + this) x the best chamfer compete
    bool guide_needs_nearer_parts = true;  //!< with guide_rigid: a candidate also needs part areas + thickness_weight x thicknesses no farther from the source's than the best-fitting one's (an implausible skeleton result cannot guide to a worse-measuring alignment)
    double min_agreement_gain = 0.1;   //!< a candidate replaces the best-fitting one only when it agrees with the skeleton result on at least this much more of the area
    double disagreement_override = 0.2;  //!< when the rigid and skeleton results agree on less than this share of the area and the rigid fit is loose, one of them is badly wrong and the skeleton result is kept even if its part areas are far from the source's (0 = never)
    double max_part_ratio = 3.0;       //!< per-part fallback when the skeleton decides: a part whose area share on the target is more than this times, or less than 1/this of, the source's takes the rigid result where either result puts it (0 = off)
    bool compare_below_matched = true;  //!< a skeleton result below min_matched_share is still kept, with plausible part areas (on a close rigid fit only with compare_when_tight too), when its part thicknesses are nearer the source's than the rigid result's by at least min_thickness_gain and its part areas + thickness_weight x thicknesses are no farther (false: refused outright)
    double min_thickness_gain = 0.03;  //!< see compare_below_matched and compare_when_tight (ln units, thickness.h)
    bool fallback_needs_nearer_parts = true;  //!< the per-part fallback (max_part_ratio) is kept only when it brings the result's part areas + thickness_weight x part thicknesses nearer the source's; otherwise the skeleton result stays whole
    bool fallback_needs_nearer_rigid = true;  //!< the per-part fallback is also refused when the rigid result as a whole measures farther from the source's parts (areas + thickness_weight x thicknesses) than the skeleton result: its labels are then no safer guess for the weak parts (Bird 248 with a hole: body 0.32 x the source's, the rigid result 0.56 from the source's against 0.47)
    bool matched_by_voters = true;     //!< with the skeleton chain's realizations voting (skeleton_transfer.vote_temperature), the matched share the rules read is the largest among the voters' (the vote's labels are theirs: the chain explained the target when one of them did; docs/stages/auto.md); false: the kept realization's
    bool compare_when_tight = true;    //!< on a close rigid fit (chamfer <= trust_chamfer), a plausible skeleton result (part areas as above; below the matched share see compare_below_matched) is still kept when it measures clearly better by the same test as compare_below_matched (false: the close fit decides outright)
    bool matched_by_ownership = true;  //!< a target node counts towards the matched share when its matched source node owns a labelled vertex (the skeleton's owned vertices, skeleton.spread_ownership), not only when labelled vertices collapsed into it (a limb's link nodes mostly have none); false: only the latter (before stop 39)
    double foreign_border_gain = 0.05;  //!< on a close rigid fit, a plausible skeleton result is also kept when the rigid result's share of border length between parts that do not touch on the source (foreign_border_share, layout.h: a hand beside a thigh) exceeds the skeleton result's by at least this (0 = off)
    double max_foreign_border = 0.5;   //!< a skeleton result is implausible (nearest decides, whatever the fit) when more than this share of its border length lies between parts that do not touch on the source and the rigid result's share is smaller (0 = off)
    double foreign_border_min_share = 0.01;  //!< a pair of parts touches on the source when at least this share of the source's border length lies between them
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(AutoOptions, trust_chamfer, min_matched_share,
                                                max_share_distance, guide_rigid, chamfer_slack,
                                                min_agreement_gain, disagreement_override,
                                                max_part_ratio, compare_below_matched,
                                                min_thickness_gain, guide_needs_nearer_parts,
                                                compare_when_tight, fallback_needs_nearer_parts,
                                                fallback_needs_nearer_rigid, matched_by_voters,
                                                matched_by_ownership, foreign_border_gain,
                                                max_foreign_border, foreign_border_min_share)

//! Share of the total area per label value (unassigned triangles count in the total; label
//! values may be sparse, hence a map).
using AreaShares = std::map<int, double>;
AreaShares part_area_shares(const Mesh& mesh, const std::vector<int>& triangle_labels);
//! The same from the triangles' areas (triangle_areas(mesh)) when they are at hand.
AreaShares part_area_shares(const std::vector<double>& areas, const std::vector<int>& triangle_labels);

//! Total variation distance between two share maps (0 = same areas, 1 = disjoint).
double share_distance(const AreaShares& a, const AreaShares& b);

//! How far a labelling (per triangle) of a target is from the source's parts; the pipeline's
//! measure is judged_distance of its part areas and thicknesses.
using LabelFarness = std::function<double(const std::vector<int>&)>;

//! How one realization of the skeleton chain (pipeline.cpp: one pair of vertex numberings)
//! compares with the source.
struct RealizationScore {
    bool ok = false;                  //!< false: it failed and is not considered
    double share_distance = 1.0;      //!< part areas against the source's
    double thickness_distance = 0.0;  //!< part thicknesses against the source's (thickness.h)
    double matched_share = -1.0;      //!< share of the target's skeleton nodes its correspondence labelled directly; -1: unknown
    double matched_owned_share = -1.0;  //!< the same counted by ownership (AutoOptions::matched_by_ownership); -1: unknown
    double consensus = -1.0;          //!< mean label agreement (area share) with the other realizations that ran; -1: unknown (no other)
    double anchored_residual = -1.0;  //!< the anchored labels' residual (anchored.h); -1: unknown, adds nothing
    double foreign_border = -1.0;     //!< share of its border length between parts that do not touch on the source (layout.h); -1: not measured (skeleton_transfer.foreign_weight 0), adds nothing
    double layout_distance = -1.0;    //!< how differently from the source's its parts lie apart along the surface (layout.h; 0 = alike); -1: not measured (skeleton_transfer.layout_weight 0), adds nothing
};

//! The distance by which results are compared with the source: part areas plus
//! thickness_weight x part thicknesses.
inline double judged_distance(double share_distance, double thickness_distance,
                              double thickness_weight) {
    return share_distance + thickness_weight * thickness_distance;
}

//! How much each of a realization's measures counts in what its choice minimises
//! (skeleton_transfer.thickness_weight, matched_weight, consensus_weight, layout_weight,
//! residual_weight, foreign_weight).
struct RealizationWeights {
    double thickness = 1.0;
    double matched = 0.0;
    double consensus = 0.0;
    double layout = 0.0;
    double residual = 0.0;
    double foreign = 0.0;
};

//! What the realization choice minimises for one realization: share_distance + thickness x
//! thickness_distance - matched x matched_share (an unknown share counts as 0) + consensus x
//! (1 - consensus) (an unknown consensus adds nothing) + layout x layout_distance (an
//! unmeasured one adds nothing) + residual x anchored_residual (an unknown one adds nothing) +
//! foreign x foreign_border (an unmeasured one adds nothing).
double realization_objective(const RealizationScore& score, const RealizationWeights& weights);

//! The realization to keep: the first of the least realization_objective among those that ran;
//! -1 when none did.
int choose_realization(const std::vector<RealizationScore>& scores,
                       const RealizationWeights& weights);

//! One realization's vote (skeleton_transfer.vote_temperature): which, and its weight.
struct Voter {
    int realization = 0;
    double weight = 1.0;
};

//! The realizations that vote: the kept one (`kept`, weight 1, first) and every other that ran,
//! with weight exp(-d / temperature), d >= 0 by how much its objective (realization_objective)
//! exceeds the kept one's, where that weight is at least 0.001; only the kept one when
//! temperature <= 0. With `min_agreement` > 0, a realization whose labels agree with the kept
//! one's on less than that share of the area (`pairwise`, as for realization_consensus; a
//! missing entry counts as 0) does not vote.
std::vector<Voter> realization_voters(const std::vector<RealizationScore>& scores, int kept,
                                      const RealizationWeights& weights, double temperature,
                                      const std::vector<std::vector<nlohmann::json>>& pairwise = {},
                                      double min_agreement = 0.0);

//! Per triangle, the label of the largest summed weight over `labelings` (-1, unlabelled,
//! counts as a label); among tied labels the one seen first in labeling order wins (the first
//! labeling's, when it is among them). Throws InputError when there is no labeling, they
//! differ in size or the weights are not one per labeling.
std::vector<int> vote_labels(const std::vector<const std::vector<int>*>& labelings,
                             const std::vector<double>& weights);

//! Each realization's mean agreement with the others that ran, from their pairwise
//! agreements (`pairwise[i][j]`, null where either failed): -1 where there is no other.
std::vector<double> realization_consensus(const std::vector<std::vector<nlohmann::json>>& pairwise);

//! Share of the target's skeleton nodes the correspondence labelled directly, from the
//! skeleton method's report data (`skeleton_transfer`; `by_ownership`: counted as
//! AutoOptions::matched_by_ownership says); -1 when it has no nodes.
double matched_share_of(const nlohmann::json& skeleton_transfer, bool by_ownership = false);

//! The anchored labels' residual from the same report data (`anchored_residual`); -1 when it
//! has none or it is not a finite number (no vertex was carried).
double anchored_residual_of(const nlohmann::json& skeleton_transfer);

// RealizationPairing and realization_pairings: correspond/realizations.h (shared with `match`).

//! One realization of the skeleton chain (skeleton_transfer.second_opinion), as recorded.
struct RealizationRecord {
    std::string name;        //!< e.g. "first source, second target"
    std::string error;       //!< why it failed; empty when it did not
    RealizationScore score;  //!< its part areas, thicknesses and matched share (score.ok: it did not fail)
    const nlohmann::json* correspondence = nullptr;  //!< its report's data.skeleton_transfer, if any
};

//! The report record `skeleton_second_opinion` of the realizations: `chosen` (the name of
//! realization k), `realizations`, per realization `share_distance`, `thickness_distance`,
//! `matched_share`, `consensus`, `layout_distance`, `foreign_border` and `log10_leaf_cost` (null
//! for a failed one or one without the value),
//! `pairwise_agreement` (as given) and `agreement` (its row k). Each failed realization also
//! gives a warning `skeleton_realization_failed` naming it and its error.
nlohmann::json second_opinion_record(const std::vector<RealizationRecord>& realizations, int k,
                                     const std::vector<std::vector<nlohmann::json>>& pairwise,
                                     Report& report);

//! Whether a rigid alignment candidate replaces the best-fitting one when the skeleton result
//! guides (AutoOptions::guide_rigid): it agrees with the skeleton result on more than
//! `to_beat` of the area and, with guide_needs_nearer_parts, its part areas +
//! thickness_weight x thicknesses are no farther from the source's than the best fit's.
bool guided_candidate_wins(double agreement, double to_beat, const RealizationScore& candidate,
                           const RealizationScore& best_fit, const AutoOptions& options,
                           double thickness_weight);

//! Area-weighted share of the triangles where two labellings of one mesh agree.
double label_agreement(const Mesh& mesh, const std::vector<int>& a, const std::vector<int>& b);

//! The same from the mesh's triangle areas (triangle_areas), for many labellings of one mesh.
double label_agreement(const std::vector<double>& areas, const std::vector<int>& a,
                       const std::vector<int>& b);

//! One method's result on a target, as the chooser sees it.
struct AutoCandidate {
    bool ok = false;
    std::string error;                 //!< why it failed, when !ok
    std::vector<int> triangle_labels;
    double share_distance = 1.0;       //!< part areas against the source's
    double thickness_distance = 0.0;   //!< part thicknesses against the source's (thickness.h)
    double least_share_distance = -1.0;  //!< skeleton only: the least share distance over the chain's realizations, which the plausibility test uses (the kept one is chosen by areas and thicknesses); -1: share_distance
    double chamfer = -1.0;             //!< nearest only: alignment chamfer
    double matched_share = -1.0;       //!< skeleton only: directly matched share of target nodes
    double agreement = -1.0;           //!< skeleton only: area share where it agrees with the rigid result (-1 = unknown)
    double foreign_border = -1.0;      //!< share of its border length between parts that do not touch on the source (foreign_border_share, layout.h; -1 = unknown)
};

struct AutoChoice {
    std::string method;  //!< "nearest" or "skeleton"
    std::string reason;  //!< one sentence for the report
};

//! Rule 1b (options.max_foreign_border): more than that share of the skeleton result's border
//! length lies between parts that do not touch on the source, and the rigid result's share is
//! smaller. Such a result is refused, and does not guide the choice among rigid alignments.
bool scrambled_skeleton(const AutoCandidate& nearest, const AutoCandidate& skeleton,
                        const AutoOptions& options);

//! The decision rule (documented in docs/stages/auto.md). `nearest` must be ok; a failed
//! skeleton candidate falls back to nearest. `thickness_weight` weighs the part thicknesses
//! against the part areas where the two results are compared (skeleton_transfer's).
AutoChoice choose_auto(const AutoCandidate& nearest, const AutoCandidate& skeleton,
                       const AutoOptions& options, double thickness_weight);

//! Per-part fallback (options.max_part_ratio > 0): where the skeleton result gives a part an
//! implausible area (its share against the source's outside [1/ratio, ratio]), the triangles
//! that either result puts in that part take the rigid result's labels; with
//! options.fallback_needs_nearer_parts only when that brings the whole labelling nearer the
//! source's parts by `farness` (per-triangle labels -> distance from the source's parts; the
//! pipeline's is part areas + thickness_weight x part thicknesses; empty: the part-area
//! distance from `source_shares`). Returns, per source part, {"method", "area_ratio"} for the
//! report (method "skeleton" for every part when the fallback was refused, with
//! "refused_fallback": true on the weak ones); `labels` (the skeleton result) is changed in place.
nlohmann::json fall_back_per_part(const Mesh& target, const AreaShares& source_shares,
                                  const std::vector<int>& rigid_labels, std::vector<int>& labels,
                                  const AutoOptions& options, const LabelFarness& farness = {});

}  // namespace segtransfer
