#include "segtransfer/transfer/auto_method.h"

#include "segtransfer/core/errors.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <string>

namespace segtransfer {

AreaShares part_area_shares(const Mesh& mesh, const std::vector<int>& triangle_labels) {
    return part_area_shares(triangle_areas(mesh), triangle_labels);
}

AreaShares part_area_shares(const std::vector<double>& areas, const std::vector<int>& triangle_labels) {
    AreaShares shares;
    double total = 0;
    for (size_t t = 0; t < areas.size() && t < triangle_labels.size(); ++t) {
        total += areas[t];
        if (triangle_labels[t] >= 0) shares[triangle_labels[t]] += areas[t];
    }
    if (total > 0)
        for (auto& [label, share] : shares) share /= total;
    return shares;
}

double share_distance(const AreaShares& a, const AreaShares& b) {
    double d = 0;
    for (const auto& [label, share] : a) {
        const auto it = b.find(label);
        d += std::abs(share - (it == b.end() ? 0.0 : it->second));
    }
    for (const auto& [label, share] : b)
        if (!a.count(label)) d += share;
    return 0.5 * d;
}

double realization_objective(const RealizationScore& score, const RealizationWeights& weights) {
    return judged_distance(score.share_distance, score.thickness_distance, weights.thickness) -
           weights.matched * std::max(0.0, score.matched_share) +
           (score.consensus >= 0.0 ? weights.consensus * (1.0 - score.consensus) : 0.0) +
           weights.layout * std::max(0.0, score.layout_distance) +
           weights.residual * std::max(0.0, score.anchored_residual) +
           weights.foreign * std::max(0.0, score.foreign_border);
}

int choose_realization(const std::vector<RealizationScore>& scores,
                       const RealizationWeights& weights) {
    int k = -1;
    double best = 0;
    for (size_t i = 0; i < scores.size(); ++i) {
        if (!scores[i].ok) continue;
        const double s = realization_objective(scores[i], weights);
        if (k < 0 || s < best) k = static_cast<int>(i), best = s;
    }
    return k;
}

// pairwise[i][j] as a share; 0 where it is missing (a realization that failed).
double agreement(const std::vector<std::vector<nlohmann::json>>& pairwise, size_t i, size_t j) {
    if (i >= pairwise.size() || j >= pairwise[i].size() || !pairwise[i][j].is_number()) return 0.0;
    return pairwise[i][j].get<double>();
}

std::vector<Voter> realization_voters(const std::vector<RealizationScore>& scores, int kept,
                                      const RealizationWeights& weights, double temperature,
                                      const std::vector<std::vector<nlohmann::json>>& pairwise,
                                      double min_agreement) {
    std::vector<Voter> voters;
    if (kept < 0 || kept >= static_cast<int>(scores.size())) return voters;
    voters.push_back({kept, 1.0});
    if (!(temperature > 0.0)) return voters;
    const double base = realization_objective(scores[kept], weights);
    for (size_t i = 0; i < scores.size(); ++i) {
        if (static_cast<int>(i) == kept || !scores[i].ok) continue;
        if (min_agreement > 0.0 && agreement(pairwise, kept, i) < min_agreement) continue;
        const double d = realization_objective(scores[i], weights) - base;
        const double w = std::exp(-std::max(0.0, d) / temperature);
        if (w >= 1e-3) voters.push_back({static_cast<int>(i), w});
    }
    return voters;
}

std::vector<int> vote_labels(const std::vector<const std::vector<int>*>& labelings,
                             const std::vector<double>& weights) {
    if (labelings.empty() || !labelings[0]) throw InputError("vote_labels: no labeling to vote");
    if (weights.size() != labelings.size())
        throw InputError("vote_labels: " + std::to_string(weights.size()) + " weights for " +
                         std::to_string(labelings.size()) + " labelings");
    const size_t n = labelings[0]->size();
    for (const std::vector<int>* l : labelings)
        if (!l || l->size() != n) throw InputError("vote_labels: labelings of different sizes");
    std::vector<int> out(n);
    std::vector<std::pair<int, double>> sums;  // (label, summed weight), in first-seen order
    for (size_t t = 0; t < n; ++t) {
        sums.clear();
        for (size_t i = 0; i < labelings.size(); ++i) {
            const int label = (*labelings[i])[t];
            auto it = std::find_if(sums.begin(), sums.end(),
                                   [label](const auto& c) { return c.first == label; });
            if (it == sums.end())
                sums.emplace_back(label, weights[i]);
            else
                it->second += weights[i];
        }
        // The first of the heaviest: the first labeling's label wins a tie.
        out[t] = std::max_element(sums.begin(), sums.end(), [](const auto& a, const auto& b) {
                     return a.second < b.second;
                 })->first;
    }
    return out;
}

std::vector<double> realization_consensus(const std::vector<std::vector<nlohmann::json>>& pairwise) {
    std::vector<double> out(pairwise.size(), -1.0);
    for (size_t i = 0; i < pairwise.size(); ++i) {
        double sum = 0.0;
        int count = 0;
        for (size_t j = 0; j < pairwise[i].size(); ++j)
            if (j != i && pairwise[i][j].is_number()) sum += agreement(pairwise, i, j), ++count;
        if (count > 0) out[i] = sum / count;
    }
    return out;
}

bool guided_candidate_wins(double agreement, double to_beat, const RealizationScore& candidate,
                           const RealizationScore& best_fit, const AutoOptions& options,
                           double thickness_weight) {
    if (!(agreement > to_beat)) return false;
    if (!options.guide_needs_nearer_parts) return true;
    return judged_distance(candidate.share_distance, candidate.thickness_distance, thickness_weight) <=
           judged_distance(best_fit.share_distance, best_fit.thickness_distance, thickness_weight);
}

double label_agreement(const Mesh& mesh, const std::vector<int>& a, const std::vector<int>& b) {
    return label_agreement(triangle_areas(mesh), a, b);
}

double label_agreement(const std::vector<double>& areas, const std::vector<int>& a,
                       const std::vector<int>& b) {
    double same = 0, total = 0;
    for (size_t t = 0; t < areas.size() && t < a.size() && t < b.size(); ++t) {
        total += areas[t];
        if (a[t] == b[t]) same += areas[t];
    }
    return total > 0 ? same / total : 0.0;
}

namespace {

std::string number(double x) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.3g", x);
    return buffer;
}

// Whether the skeleton result measures clearly better than the rigid one: part thicknesses
// (which tell a wing from a fuselage, an arm from the torso) nearer the source's by at least
// min_thickness_gain, and areas and thicknesses together no farther; `why` says both.
struct PartComparison {
    bool better = false;
    std::string why;
};
PartComparison compare_parts(const AutoCandidate& nearest, const AutoCandidate& skeleton,
                             const AutoOptions& options, double thickness_weight) {
    const double gain = nearest.thickness_distance - skeleton.thickness_distance;
    const double judged_skeleton =
        judged_distance(skeleton.share_distance, skeleton.thickness_distance, thickness_weight);
    const double judged_rigid =
        judged_distance(nearest.share_distance, nearest.thickness_distance, thickness_weight);
    PartComparison c;
    c.better = gain >= options.min_thickness_gain && judged_skeleton <= judged_rigid;
    c.why = "part thicknesses " + number(skeleton.thickness_distance) +
            " from the source's against the rigid result's " + number(nearest.thickness_distance) +
            (c.better ? std::string() : ", needed " + number(options.min_thickness_gain) + " nearer") +
            "; part areas and thicknesses together " + number(judged_skeleton) + " against " +
            number(judged_rigid);
    return c;
}

}  // namespace

bool scrambled_skeleton(const AutoCandidate& nearest, const AutoCandidate& skeleton,
                        const AutoOptions& options) {
    return options.max_foreign_border > 0 && skeleton.foreign_border > options.max_foreign_border &&
           nearest.foreign_border >= 0 && nearest.foreign_border < skeleton.foreign_border;
}

AutoChoice choose_auto(const AutoCandidate& nearest, const AutoCandidate& skeleton,
                       const AutoOptions& options, double thickness_weight) {
    if (!skeleton.ok)
        return {"nearest", "the skeleton method failed on this target (" + skeleton.error + ")"};
    // Most borders between parts that do not touch on the source: the parts are scrambled (a
    // bust's skeleton carries no part structure), whatever the fit and the part areas.
    if (scrambled_skeleton(nearest, skeleton, options))
        return {"nearest", number(100 * skeleton.foreign_border) +
                               "% of the skeleton result's part borders lie between parts that do "
                               "not touch on the source (> " +
                               number(100 * options.max_foreign_border) + "%; the rigid result's " +
                               number(100 * nearest.foreign_border) + "%)"};
    const bool loose = !(nearest.chamfer >= 0 && nearest.chamfer <= options.trust_chamfer);
    // The part areas of the nearest realization: whether the chain can give plausible parts here.
    const bool several = skeleton.least_share_distance >= 0;
    const double areas = several ? skeleton.least_share_distance : skeleton.share_distance;
    const std::string nearest_realization = several ? " in its nearest realization" : "";
    const std::string areas_text = number(areas) + nearest_realization;
    if (skeleton.matched_share < options.min_matched_share) {
        const std::string few = "the skeleton correspondence labelled only " +
                                number(100 * skeleton.matched_share) + "% of the target's nodes (< " +
                                number(100 * options.min_matched_share) + "%)";
        // On a close fit the comparison is rule 4's (compare_when_tight); a fit's closeness does
        // not make a poorly explained skeleton result that measures clearly better any worse.
        const bool compare = options.compare_below_matched && (loose || options.compare_when_tight);
        if (!compare || areas > options.max_share_distance) return {"nearest", few};
        // Little of the target was explained by the correspondence: the skeleton result must show
        // clearly better parts than the rigid one.
        const PartComparison parts = compare_parts(nearest, skeleton, options, thickness_weight);
        if (parts.better)
            return {"skeleton", few + ", but the rigid alignment is " + (loose ? "loose" : "close") +
                                    " (chamfer " + number(nearest.chamfer) +
                                    ") and the skeleton result measures clearly nearer the source (" +
                                    parts.why + ")"};
        return {"nearest", few + ", and the skeleton result is not clearly better than the rigid one (" +
                               parts.why + ")"};
    }
    if (areas > options.max_share_distance) {
        if (loose && skeleton.agreement >= 0 && skeleton.agreement < options.disagreement_override)
            return {"skeleton", "the rigid and skeleton results agree on only " +
                                    number(100 * skeleton.agreement) +
                                    "% of the area and the rigid alignment is loose (chamfer " +
                                    number(nearest.chamfer) +
                                    "): the skeleton result is kept although its part areas differ "
                                    "from the source's by " + areas_text};
        return {"nearest", "the skeleton result's part areas differ from the source's by " +
                               areas_text + " (> " + number(options.max_share_distance) + ")"};
    }
    if (!loose) {
        const std::string close = "the rigid alignment fits closely (chamfer " +
                                  number(nearest.chamfer) + " <= " + number(options.trust_chamfer) + ")";
        // A close overall fit can still hold misplaced parts (a body in another pose): a
        // plausible skeleton result that measures clearly nearer the source's parts wins.
        if (!options.compare_when_tight) return {"nearest", close};
        const PartComparison parts = compare_parts(nearest, skeleton, options, thickness_weight);
        if (parts.better)
            return {"skeleton", close + ", but the skeleton result is plausible (" +
                                    number(100 * skeleton.matched_share) +
                                    "% of nodes matched, part areas " + areas_text +
                                    ") and measures clearly nearer the source (" + parts.why + ")"};
        // Parts side by side that do not touch on the source (a hand on a thigh): the close fit
        // put a part in the wrong place, which areas and thicknesses need not show.
        if (options.foreign_border_gain > 0 && nearest.foreign_border >= 0 &&
            skeleton.foreign_border >= 0 &&
            nearest.foreign_border - skeleton.foreign_border >= options.foreign_border_gain)
            return {"skeleton", close + ", but " + number(100 * nearest.foreign_border) +
                                    "% of the rigid result's part borders lie between parts that "
                                    "do not touch on the source, against the skeleton result's " +
                                    number(100 * skeleton.foreign_border) + "% (part areas " +
                                    areas_text + ")"};
        return {"nearest", close + " and the skeleton result is not clearly better (" + parts.why + ")"};
    }
    return {"skeleton", "the rigid alignment is loose (chamfer " + number(nearest.chamfer) + " > " +
                            number(options.trust_chamfer) +
                            ") and the skeleton result is plausible (" +
                            number(100 * skeleton.matched_share) + "% of nodes matched, part areas " +
                            number(areas) + " from the source's" + nearest_realization + ")"};
}

double matched_share_of(const nlohmann::json& skeleton_transfer, bool by_ownership) {
    const double nodes = skeleton_transfer.value("target_nodes", 0.0);
    const char* key = by_ownership ? "target_nodes_matched_owned" : "target_nodes_matched";
    return nodes > 0 ? skeleton_transfer.value(key, 0.0) / nodes : -1.0;
}

double anchored_residual_of(const nlohmann::json& skeleton_transfer) {
    const auto r = skeleton_transfer.find("anchored_residual");
    if (r == skeleton_transfer.end() || !r->is_number()) return -1.0;
    const double v = r->get<double>();
    return std::isfinite(v) && v >= 0.0 ? v : -1.0;
}

nlohmann::json second_opinion_record(const std::vector<RealizationRecord>& realizations, int k,
                                     const std::vector<std::vector<nlohmann::json>>& pairwise,
                                     Report& report) {
    nlohmann::json distances = nlohmann::json::array(), names = nlohmann::json::array(),
                   thicknesses = nlohmann::json::array(), matched = nlohmann::json::array(),
                   leaf_costs = nlohmann::json::array(), consensus = nlohmann::json::array(),
                   layouts = nlohmann::json::array(), residuals = nlohmann::json::array(),
                   foreign = nlohmann::json::array(),
                   matched_owned = nlohmann::json::array();
    for (const RealizationRecord& r : realizations) {
        // a realization's value, or null when it failed or (`known` false) has none
        const auto value = [&r](double v, bool known = true) {
            return r.score.ok && known ? nlohmann::json(v) : nlohmann::json();
        };
        consensus.push_back(value(r.score.consensus, r.score.consensus >= 0));
        matched.push_back(value(r.score.matched_share, r.score.matched_share >= 0));
        matched_owned.push_back(value(r.score.matched_owned_share, r.score.matched_owned_share >= 0));
        // the leaf cost of each realization's correspondence, as its own report has it (for
        // the record: a signal that might tell the realizations apart)
        const nlohmann::json* st = r.correspondence;
        const bool has = r.score.ok && st && st->is_object();
        const auto recorded = [&](const char* key) {
            return has && st->contains(key) ? (*st)[key] : nlohmann::json();
        };
        leaf_costs.push_back(recorded("log10_leaf_cost"));
        residuals.push_back(recorded("anchored_residual"));
        distances.push_back(value(r.score.share_distance));
        thicknesses.push_back(value(r.score.thickness_distance));
        layouts.push_back(value(r.score.layout_distance, r.score.layout_distance >= 0));
        foreign.push_back(value(r.score.foreign_border, r.score.foreign_border >= 0));
        names.push_back(r.name);
        if (!r.score.ok)
            report.warn("skeleton_realization_failed",
                        "the skeleton chain's realization '" + r.name +
                            "' (source and target vertex numbering) failed (" + r.error +
                            "); another decided",
                        "target");
    }
    const bool kept = k >= 0 && k < static_cast<int>(realizations.size());
    return {{"chosen", kept ? realizations[k].name : std::string()},
            {"realizations", names},
            {"share_distance", distances},
            {"thickness_distance", thicknesses},
            {"layout_distance", layouts},
            {"foreign_border", foreign},
            {"agreement", kept && k < static_cast<int>(pairwise.size()) ? nlohmann::json(pairwise[k])
                                                                        : nlohmann::json()},
            {"matched_share", matched},
            {"matched_owned_share", matched_owned},
            {"consensus", consensus},
            {"log10_leaf_cost", leaf_costs},
            {"anchored_residual", residuals},
            {"pairwise_agreement", pairwise}};
}

nlohmann::json fall_back_per_part(const Mesh& target, const AreaShares& source_shares,
                                  const std::vector<int>& rigid_labels, std::vector<int>& labels,
                                  const AutoOptions& options, const LabelFarness& farness) {
    nlohmann::json parts = nlohmann::json::object();
    if (!(options.max_part_ratio > 0)) return parts;
    const AreaShares target_shares = part_area_shares(target, labels);
    std::set<int> weak;
    for (const auto& [part, share] : source_shares) {
        const auto it = target_shares.find(part);
        const double ratio = (it == target_shares.end() ? 0.0 : it->second) / share;
        const bool implausible =
            ratio > options.max_part_ratio || ratio * options.max_part_ratio < 1.0;
        if (implausible) weak.insert(part);
        parts[std::to_string(part)] = {{"method", implausible ? "nearest" : "skeleton"},
                                       {"area_ratio", ratio}};
    }
    if (weak.empty()) return parts;
    const LabelFarness by_areas = [&](const std::vector<int>& l) {
        return share_distance(source_shares, part_area_shares(target, l));
    };
    const LabelFarness& far = farness ? farness : by_areas;
    const auto refuse = [&](const char* why) {
        for (const int part : weak) {
            nlohmann::json& decision = parts[std::to_string(part)];
            decision["method"] = "skeleton";
            decision["refused_fallback"] = true;
            decision["refused_because"] = why;
        }
        return parts;
    };
    const double skeleton_far = far(labels);
    if (options.fallback_needs_nearer_rigid && far(rigid_labels) > skeleton_far)
        return refuse("the rigid result measures farther from the source's parts");
    std::vector<int> fallen = labels;
    for (size_t t = 0; t < fallen.size() && t < rigid_labels.size(); ++t)
        if (weak.count(fallen[t]) || weak.count(rigid_labels[t])) fallen[t] = rigid_labels[t];
    if (options.fallback_needs_nearer_parts && far(fallen) >= skeleton_far)
        return refuse("the fallback would not bring the parts nearer the source's");
    labels = std::move(fallen);
    return parts;
}

}  // namespace segtransfer
