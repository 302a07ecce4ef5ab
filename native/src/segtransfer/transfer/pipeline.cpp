#include "segtransfer/transfer/pipeline.h"

#include "segtransfer/core/errors.h"
#include "segtransfer/core/options.h"
#include "segtransfer/transfer/layout.h"
#include "segtransfer/transfer/piece_counts.h"
#include "segtransfer/transfer/proxy_path.h"
#include "segtransfer/transfer/thickness.h"

#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <new>
#include <optional>
#include <set>
#include <thread>

#ifndef SEGTRANSFER_PRESET_DIR
#define SEGTRANSFER_PRESET_DIR ""
#endif

namespace segtransfer {

namespace fs = std::filesystem;

std::vector<std::string> transfer_methods() { return {"auto", "nearest", "skeleton"}; }

nlohmann::json options_to_json(const TransferOptions& options) {
    return {{"method", options.method},
            {"jobs", options.jobs},
            {"intake", options.intake},
            {"align", options.align},
            {"analysis", options.analysis},
            {"skeleton", options.skeleton},
            {"correspond", options.correspond},
            {"skeleton_transfer", options.skeleton_transfer},
            {"proxy", options.proxy},
            {"auto", options.auto_method},
            {"border_snap", options.border_snap}};
}

TransferOptions options_from_json(const nlohmann::json& j, const TransferOptions& base) {
    TransferOptions out = base;
    if (j.is_null()) return out;
    if (!j.is_object()) throw InputError("options must be a JSON object");
    for (const auto& [key, value] : j.items()) {
        if (key == "method") {
            if (!value.is_string()) throw InputError("option 'method' must be a string");
            out.method = value.get<std::string>();
            const auto methods = transfer_methods();
            if (std::find(methods.begin(), methods.end(), out.method) == methods.end()) {
                std::string known;
                for (const auto& m : methods) known += (known.empty() ? "" : ", ") + m;
                throw InputError("unknown method '" + out.method + "' (known: " + known + ")");
            }
        } else if (key == "jobs") {
            if (!value.is_number_integer() || value.get<int>() < 0)
                throw InputError("option 'jobs' must be an integer >= 0");
            out.jobs = value.get<int>();
        } else if (key == "intake") {
            apply_options(out.intake, value, "intake");
        } else if (key == "align") {
            apply_options(out.align, value, "align");
        } else if (key == "analysis") {
            apply_options(out.analysis, value, "analysis");
        } else if (key == "skeleton") {
            apply_options(out.skeleton, value, "skeleton");
        } else if (key == "correspond") {
            apply_options(out.correspond, value, "correspond");
        } else if (key == "skeleton_transfer") {
            apply_options(out.skeleton_transfer, value, "skeleton_transfer");
        } else if (key == "proxy") {
            apply_options(out.proxy, value, "proxy");
        } else if (key == "auto") {
            apply_options(out.auto_method, value, "auto");
        } else if (key == "border_snap") {
            apply_options(out.border_snap, value, "border_snap");
        } else if (key == "name" || key == "description") {
            // preset metadata, not an option
        } else {
            throw InputError("unknown option '" + key + "'");
        }
    }
    return out;
}

namespace {

std::vector<fs::path> preset_dirs() {
    std::vector<fs::path> dirs;
    if (const char* env = std::getenv("SEGTRANSFER_PRESETS"); env && *env) dirs.emplace_back(env);
    if (*SEGTRANSFER_PRESET_DIR) dirs.emplace_back(SEGTRANSFER_PRESET_DIR);
    return dirs;
}

nlohmann::json read_json_file(const fs::path& path) {
    std::ifstream in(path);
    if (!in) throw IoError(path.string() + ": cannot open the preset file");
    try {
        return nlohmann::json::parse(in);
    } catch (const nlohmann::json::parse_error& e) {
        throw IoError(path.string() + ": not valid JSON (" + e.what() + ")");
    }
}

}  // namespace

std::vector<std::string> preset_names() {
    std::set<std::string> names;
    for (const auto& dir : preset_dirs()) {
        std::error_code ec;
        for (const auto& entry : fs::directory_iterator(dir, ec))
            if (entry.path().extension() == ".json") names.insert(entry.path().stem().string());
    }
    return {names.begin(), names.end()};
}

nlohmann::json load_preset(const std::string& name_or_path) {
    const fs::path direct(name_or_path);
    std::error_code ec;
    if (fs::is_regular_file(direct, ec)) return read_json_file(direct);
    for (const auto& dir : preset_dirs()) {
        const fs::path candidate = dir / (name_or_path + ".json");
        if (fs::is_regular_file(candidate, ec)) return read_json_file(candidate);
    }
    std::string known;
    for (const auto& n : preset_names()) known += (known.empty() ? "" : ", ") + n;
    throw InputError("unknown preset '" + name_or_path + "' (not a file; known presets: " +
                     (known.empty() ? std::string("none found") : known) + ")");
}

namespace {

// Progress of a sub-task mapped onto [from, to] of the caller's.
Progress sub_progress(const Progress& progress, double from, double to) {
    return Progress(
        [&progress, from, to](double f, const std::string& what) {
            progress.report(from + (to - from) * f, what);
        },
        progress.cancel_token());
}

// What the rigid alignment sees: the mesh without its small separate pieces (eyes, buttons;
// proxy.h find_pieces), which would move its frame and samples and can make it pick another
// rotation. `storage` holds the copy when there are such pieces; otherwise `mesh` itself.
const Mesh& alignment_body(const Mesh& mesh, const ProxyOptions& options, Mesh& storage,
                           std::vector<int>& kept) {
    if (options.mode == "never") return mesh;
    return body_without_small_pieces(find_pieces(mesh, options), mesh, storage, kept) ? storage : mesh;
}

// Whether anything reads the part layout (skeleton_transfer.layout_weight) or the part borders
// (auto's rules, skeleton_transfer.foreign_weight): then the source's profiles and each target
// body's edges are built.
bool measures_layout(const TransferOptions& options) {
    return options.skeleton_transfer.layout_weight > 0;
}
bool measures_borders(const TransferOptions& options) {
    return options.method == "auto" || options.skeleton_transfer.foreign_weight > 0;
}

// A target's body (alignment_body) and the part area shares of its labels on it: the
// plausibility of the part areas is judged on the body, the small pieces only repeat the part
// of the body around them; with `with_edges`, also the edges the part layout and borders are
// measured along (layout() and borders() need them).
class TargetBody {
public:
    TargetBody(const Mesh& mesh, const ProxyOptions& options, bool with_edges, Report& report)
        : body_(&alignment_body(mesh, options, storage_, kept_)) {
        if (with_edges) edges_ = build_mesh_edges(*body_);
        StageTimer timer(report, "thickness");
        thickness_ = triangle_thickness(*body_);
    }
    TargetBody(const TargetBody&) = delete;
    TargetBody& operator=(const TargetBody&) = delete;

    const Mesh& mesh() const { return *body_; }
    AreaShares shares(const std::vector<int>& triangle_labels) const {
        std::vector<int> storage;
        return part_area_shares(*body_, on_body(triangle_labels, storage));
    }
    ThicknessProfile thickness(const std::vector<int>& triangle_labels) const {
        std::vector<int> storage;
        return part_thickness_profile(*body_, thickness_, on_body(triangle_labels, storage));
    }
    LayoutProfile layout(const std::vector<int>& triangle_labels) const {
        std::vector<int> storage;
        return part_layout(*body_, edges_.value(), on_body(triangle_labels, storage));
    }
    BorderProfile borders(const std::vector<int>& triangle_labels) const {
        std::vector<int> storage;
        return part_borders(*body_, edges_.value(), on_body(triangle_labels, storage));
    }

private:
    // The labels of the body's triangles: `triangle_labels` itself when the body is the mesh,
    // else the kept triangles' labels, in `storage`.
    const std::vector<int>& on_body(const std::vector<int>& triangle_labels,
                                    std::vector<int>& storage) const {
        if (kept_.empty()) return triangle_labels;
        storage.resize(kept_.size());
        for (size_t i = 0; i < kept_.size(); ++i) storage[i] = triangle_labels[kept_[i]];
        return storage;
    }

    Mesh storage_;
    std::vector<int> kept_;
    const Mesh* body_;
    std::vector<double> thickness_;  // per triangle of *body_
    std::optional<MeshEdges> edges_;  // of *body_, when built
};

// An option that must be a finite number >= 0: InputError naming it otherwise.
void require_finite_non_negative(double value, const std::string& name) {
    if (!(value >= 0.0 && std::isfinite(value)))
        throw InputError("option '" + name + "' must be a number >= 0, got " +
                         std::to_string(value));
}

// An option that must be a share in [0, 1]: InputError naming it otherwise.
void require_share(double value, const std::string& name) {
    if (!(value >= 0.0 && value <= 1.0)) throw InputError("option '" + name + "' must be in 0..1");
}

// A part for a report: its name, or its number when the labels have no names.
nlohmann::json part_name(const Labels& labels, int v) {
    if (v >= 0 && v < static_cast<int>(labels.names.size())) return labels.names[v];
    return v;
}

// What went wrong, for a report; a cancellation is rethrown.
std::string error_text(const std::exception_ptr& error) {
    try {
        std::rethrow_exception(error);
    } catch (const CancelledError&) {
        throw;
    } catch (const std::bad_alloc&) {
        return "out of memory";
    } catch (const std::exception& e) {
        return e.what();
    } catch (...) {
        return "unknown error";
    }
}

}  // namespace

struct PreparedSource::Impl {
    const Mesh& source;
    Labels labels;  // per polygon
    TransferOptions options;
    std::unique_ptr<NearestSource> nearest_source;
    ProxiedMesh proxied;                  // `skeleton` and `auto` only: what is analysed
    // `skeleton` and `auto` only (of proxied.working()), per draw (one; with
    // skeleton_transfer.second_opinion, skeleton_transfer.draws: analysis_options(k))
    std::vector<AnalysedMesh> analysed;
    std::vector<int> triangle_labels;
    std::vector<int> working_labels;      // per triangle of proxied.working()
    std::vector<std::vector<int>> node_labels;  // per draw: skeleton node -> majority part
    AreaShares shares;                    // part -> share of the source's area
    std::map<int, int> piece_counts;      // part -> counted pieces (piece_counts.h), on the source
    ThicknessProfile thickness;           // part -> relative thickness (on the same body)
    LayoutProfile layout;                 // pair of parts -> distance apart (on the same body)
    BorderProfile borders;                // pair of parts -> share of the border length (same body)
    std::set<LabelPair> snap_pairs;       // with border_snap: the pairs of parts it may move
    // The skeleton chain's result and its part areas' and thicknesses' distances from the
    // source's (on the target's body; measured when a body is given or the second opinion needs
    // it, else 1 and 0).
    struct SkeletonRun {
        std::vector<int> labels;
        double share_distance = 1.0;
        double thickness_distance = 0.0;
        double layout_distance = -1.0;  // with the second opinion and layout_weight (layout.h)
        double foreign_border = -1.0;   // with the second opinion and foreign_weight (layout.h)
        double least_share_distance = -1.0;  // with the second opinion: over the realizations
        double voters_matched_share = -1.0;  // with the vote: the voters' largest matched share
        // with the second opinion: every realization's labels (failed ones left out), by name
        std::vector<std::pair<std::string, std::vector<int>>> realizations;
    };

    // Analyses of each mesh: one, or with the second opinion skeleton_transfer.draws.
    int draw_count() const {
        return options.skeleton_transfer.second_opinion ? options.skeleton_transfer.draws : 1;
    }
    // analysis options of draw k (draw_analysis_options, correspond/realizations.h)
    AnalysisOptions analysis_options(int k) const {
        return draw_analysis_options(options.analysis, k);
    }
    // Part areas and thicknesses of per-triangle labels of a target, against the source's.
    RealizationScore judge(const TargetBody& body, const std::vector<int>& labels) const {
        return {true, share_distance(body.shares(labels), shares),
                thickness_distance(thickness, shares, body.thickness(labels))};
    }
    // The share of a labelling's border length between parts that do not touch on the source
    // (foreign_border_share), on the target's body.
    double foreign_border(const TargetBody& body, const std::vector<int>& labels) const {
        return foreign_border_share(borders, body.borders(labels),
                                    options.auto_method.foreign_border_min_share);
    }
    // judge() as one distance (judged_distance with skeleton_transfer.thickness_weight): what
    // the piece repair and auto's per-part fallback compare labellings by.
    LabelFarness judged(const TargetBody& body) const {
        return [this, &body](const std::vector<int>& candidate) {
            const RealizationScore s = judge(body, candidate);
            return judged_distance(s.share_distance, s.thickness_distance,
                                   options.skeleton_transfer.thickness_weight);
        };
    }
    std::vector<int> nearest(const Mesh& target, const Progress& progress, Report& report) const;
    // The skeleton chain; with skeleton_transfer.second_opinion on both vertex numberings, the
    // result whose part areas are nearer the source's.
    SkeletonRun skeleton(const Mesh& target, const TargetBody* body, const Progress& progress,
                         Report& report) const;
    // The correspondence and labels of one realization: the source's analysis of one draw,
    // the target as analysed (of target.working()).
    std::vector<int> transfer_on(const ProxiedMesh& target, int source_draw,
                                 const AnalysedMesh& target_analysis, const Progress& progress,
                                 Report& report) const;
    std::vector<int> automatic(const Mesh& target, const Progress& progress, TargetResult& result) const;
};

std::vector<int> PreparedSource::Impl::nearest(const Mesh& target, const Progress& progress,
                                               Report& report) const {
    // On the input itself: the alignment and the nearest surface point need no closed surface.
    Mesh body;
    std::vector<int> kept;
    const RigidAlignment alignment =
        nearest_source->align(alignment_body(target, options.proxy, body, kept), progress, report);
    std::vector<int> result = nearest_source->transfer(target, alignment, progress, report);
    relabel_small_pieces_of_input(target, options.proxy, result, report);
    return result;
}

PreparedSource::Impl::SkeletonRun PreparedSource::Impl::skeleton(const Mesh& target,
                                                                 const TargetBody* body,
                                                                 const Progress& progress,
                                                                 Report& report) const {
    const SkeletonTransferOptions& so = options.skeleton_transfer;
    const bool two = so.second_opinion;
    std::optional<TargetBody> own;
    if (!body && two)
        body = &own.emplace(target, options.proxy,
                            measures_layout(options) || measures_borders(options), report);
    // The target welded (split seams would cut its pieces and its surface apart), for the piece
    // counts (with its edges) and the border snapping.
    const bool repair = body && two && so.repair_pieces;
    Mesh welded;
    if (repair || options.border_snap.enabled) welded = welded_mesh(target, options.proxy);
    std::optional<MeshEdges> edges;
    if (repair) edges = build_mesh_edges(welded);
    // A realization's labels, their pieces repaired (with the second opinion; `links`: its
    // target analysis' triangle_links), judged.
    const ProxiedMesh t = make_proxied(target, options.proxy, progress, report);
    auto judge_run = [&](SkeletonRun& run, const std::vector<int>& links, Report& run_report) {
        if (edges) {
            StageTimer timer(run_report, "piece_repair");
            const std::vector<PieceMove> moves =
                repair_piece_counts(welded, *edges, run.labels, links, piece_counts, shares,
                                    judged(*body), so.pieces);
            nlohmann::json record = nlohmann::json::array();
            for (const PieceMove& m : moves)
                record.push_back({{"from", part_name(labels, m.from)},
                                  {"to", part_name(labels, m.to)},
                                  {"area_share", m.area_share},
                                  {"swap", m.swap},
                                  {"judged_before", m.before},
                                  {"judged_after", m.after}});
            run_report.data()["piece_repair"] = record;
        }
        const RealizationScore score = judge(*body, run.labels);
        run.share_distance = score.share_distance;
        run.thickness_distance = score.thickness_distance;
        if (so.layout_weight > 0) {
            StageTimer timer(run_report, "layout");
            run.layout_distance = layout_distance(layout, shares, body->layout(run.labels));
        }
        if (so.foreign_weight > 0) run.foreign_border = foreign_border(*body, run.labels);
    };
    // The result's borders snapped (border_snap), after every judgement of the realizations;
    // on the target welded, so that split seams do not cut its surface apart.
    auto snapped = [&](SkeletonRun run) {
        if (options.border_snap.enabled) {
            StageTimer timer(report, "border_snap");
            run.labels = snap_borders(welded, build_topology(welded), std::move(run.labels),
                                      options.border_snap, report, &snap_pairs);
        }
        return run;
    };
    if (!two) {
        const AnalysedMesh analysis = analyse_and_extract(t.working(), analysis_options(0),
                                                          options.skeleton, progress, report);
        SkeletonRun run{transfer_on(t, 0, analysis, progress, report)};
        if (body) judge_run(run, {}, report);  // no piece repair without the second opinion
        return snapped(std::move(run));
    }
    // The target analysed on every draw at once, each with its own report (the analysis is
    // most of the time: the first 90 % of the progress).
    const int draws = draw_count();
    struct Analysis {
        AnalysedMesh mesh;
        Report report;
        std::exception_ptr error;
    };
    std::vector<Analysis> analyses(draws);
    const Progress analysing = sub_progress(progress, 0.0, 0.9);
    MeanProgress analysis_progress(analysing, draws);
    for_each_draw(draws, [&](int k) {
        const bool reuse = k >= 2 && !analyses[k % 2].error;
        try {
            analyses[k].mesh = analyse_and_extract(
                t.working(), analysis_options(k), options.skeleton, analysis_progress.part(k),
                analyses[k].report, reuse ? &analyses[k % 2].mesh.functions : nullptr);
        } catch (...) {
            analyses[k].error = std::current_exception();
        }
    });
    // For the piece repair: each analysis' skeleton links per triangle of the input (mapped
    // from the proxy's when one was analysed), shared by the realizations on it.
    std::vector<std::vector<int>> links(draws);
    if (edges)
        for (int k = 0; k < draws; ++k)
            if (!analyses[k].error)
                links[k] = input_labels(t, triangle_links(t.working(), analyses[k].mesh.skeleton));
    // The realizations: (source draw, target draw) for the draws of each spacing: (first,
    // first), (second, second) and, with cross_realizations, the two mixed pairs, which cost
    // a correspondence and a labelling each but no analysis; then the same for the third and
    // fourth draws, and so on.
    struct Realization {
        RealizationPairing pairing;
        SkeletonRun run;
        Report report;
        std::exception_ptr error;
    };
    std::vector<Realization> runs;
    for (const RealizationPairing& p :
         realization_pairings(draws, options.skeleton_transfer.cross_realizations))
        runs.push_back({p, {}, {}, nullptr});
    const Progress labelling = sub_progress(progress, 0.9, 1.0);
    MeanProgress label_progress(labelling, static_cast<int>(runs.size()));
    tbb::parallel_for(0, static_cast<int>(runs.size()), [&](int k) {
        Realization& r = runs[k];
        const Analysis& analysis = analyses[r.pairing.target];
        if (analysis.error) {
            r.error = analysis.error;
            return;
        }
        try {
            r.run.labels = transfer_on(t, r.pairing.source, analysis.mesh,
                                       label_progress.part(k), r.report);
            judge_run(r.run, links[r.pairing.target], r.report);
        } catch (...) {
            r.error = std::current_exception();
        }
    });
    std::vector<std::string> errors(runs.size());
    for (size_t i = 0; i < runs.size(); ++i)
        if (runs[i].error) errors[i] = error_text(runs[i].error);  // rethrows a cancellation
    std::vector<RealizationScore> scores;
    std::vector<const nlohmann::json*> correspondences;  // each run's data.skeleton_transfer
    for (const Realization& r : runs) {
        const nlohmann::json& d = r.report.data();
        const auto st = d.find("skeleton_transfer");
        correspondences.push_back(st != d.end() && st->is_object() ? &*st : nullptr);
        scores.push_back({!r.error, r.run.share_distance, r.run.thickness_distance,
                          correspondences.back() ? matched_share_of(*correspondences.back()) : -1.0});
        scores.back().layout_distance = r.run.layout_distance;
        scores.back().foreign_border = r.run.foreign_border;
        if (const nlohmann::json* st = correspondences.back()) {
            scores.back().matched_owned_share = matched_share_of(*st, true);
            scores.back().anchored_residual = anchored_residual_of(*st);
        }
    }
    // Agreement of every two realizations (null for a failed one; the kept one's row is
    // `agreement`) and each one's mean agreement with the others (skeleton_transfer.
    // consensus_weight).
    const size_t n = runs.size();
    const std::vector<double> areas = triangle_areas(target);  // for every agreement below
    std::vector<std::vector<nlohmann::json>> pairwise(n, std::vector<nlohmann::json>(n));
    for (size_t i = 0; i < n; ++i) {
        if (runs[i].error) continue;
        pairwise[i][i] = 1.0;
        for (size_t j = i + 1; j < n; ++j)
            if (!runs[j].error)
                pairwise[i][j] = pairwise[j][i] =
                    label_agreement(areas, runs[i].run.labels, runs[j].run.labels);
    }
    const std::vector<double> consensus = realization_consensus(pairwise);
    for (size_t i = 0; i < n; ++i) scores[i].consensus = consensus[i];
    const RealizationWeights weighed{so.thickness_weight, so.matched_weight, so.consensus_weight,
                                     so.layout_weight, so.residual_weight, so.foreign_weight};
    const int k = choose_realization(scores, weighed);
    if (k < 0) std::rethrow_exception(runs[0].error);
    const Realization& chosen = runs[k];
    report.merge(analyses[chosen.pairing.target].report);
    for (int d = 0; d < draws; ++d)
        if (d != chosen.pairing.target) report.merge_seconds(analyses[d].report);
    report.merge(chosen.report);
    std::vector<RealizationRecord> records;
    for (size_t i = 0; i < n; ++i) {
        if (static_cast<int>(i) != k) report.merge_seconds(runs[i].report);
        records.push_back({runs[i].pairing.name, errors[i], scores[i], correspondences[i]});
    }
    report.data()["skeleton_second_opinion"] = second_opinion_record(records, k, pairwise, report);
    const std::vector<Voter> voters = realization_voters(scores, k, weighed, so.vote_temperature,
                                                         pairwise, so.vote_min_agreement);
    std::vector<int> voted;
    double voters_matched = -1.0;
    if (voters.size() > 1) {
        std::vector<const std::vector<int>*> labelings;
        std::vector<double> weights;
        nlohmann::json record_voters = nlohmann::json::array();
        for (const Voter& v : voters) {
            labelings.push_back(&runs[v.realization].run.labels);
            weights.push_back(v.weight);
            record_voters.push_back(
                {{"realization", runs[v.realization].pairing.name}, {"weight", v.weight}});
            voters_matched = std::max(voters_matched, options.auto_method.matched_by_ownership
                                                          ? scores[v.realization].matched_owned_share
                                                          : scores[v.realization].matched_share);
        }
        voted = vote_labels(labelings, weights);
        nlohmann::json& record = report.data()["skeleton_second_opinion"];
        record["voters"] = record_voters;
        record["vote_agreement_with_chosen"] = label_agreement(areas, voted, runs[k].run.labels);
    }
    SkeletonRun out = std::move(runs[k].run);
    out.voters_matched_share = voters_matched;
    for (size_t i = 0; i < runs.size(); ++i) {
        if (runs[i].error) continue;
        const bool kept = static_cast<int>(i) == k;
        const double d = kept ? out.share_distance : runs[i].run.share_distance;
        if (out.least_share_distance < 0 || d < out.least_share_distance) out.least_share_distance = d;
        out.realizations.emplace_back(runs[i].pairing.name,
                                      kept ? out.labels : std::move(runs[i].run.labels));
    }
    // The vote's labels are the result; auto's gates read the kept realization's measures (the
    // thresholds were set on the measures of chosen realizations; a vote's borders measure
    // farther from the source's parts than the least judged realization's do).
    if (!voted.empty()) out.labels = std::move(voted);
    return snapped(std::move(out));
}

std::vector<int> PreparedSource::Impl::transfer_on(const ProxiedMesh& t, int source_draw,
                                                   const AnalysedMesh& target_analysis,
                                                   const Progress& progress, Report& report) const {
    return input_labels(t, transfer_by_skeleton(proxied.working(), analysed[source_draw],
                                                working_labels, node_labels[source_draw],
                                                t.working(), target_analysis, options.correspond,
                                                options.skeleton_transfer, progress, report));
}

std::vector<int> PreparedSource::Impl::automatic(const Mesh& target, const Progress& progress,
                                                 TargetResult& result) const {
    Report& report = result.report;
    const AutoOptions& ao = options.auto_method;
    const Progress align_progress = sub_progress(progress, 0.0, 0.15);
    const TargetBody body(target, options.proxy,
                          measures_layout(options) || measures_borders(options), report);
    const std::vector<RigidAlignment> alignments =
        nearest_source->align_candidates(body.mesh(), align_progress, report);
    AutoCandidate rigid;
    rigid.triangle_labels = nearest_source->transfer(target, alignments.front(), align_progress, report);
    relabel_small_pieces_of_input(target, options.proxy, rigid.triangle_labels, report);
    rigid.ok = true;
    rigid.chamfer = alignments.front().chamfer;
    AutoCandidate skel;
    double kept_matched = -1.0;  // the kept realization's matched share
    std::vector<std::pair<std::string, std::vector<int>>> realizations;
    try {
        SkeletonRun run = skeleton(target, &body, sub_progress(progress, 0.15, 1.0), report);
        skel.triangle_labels = std::move(run.labels);
        skel.share_distance = run.share_distance;
        skel.thickness_distance = run.thickness_distance;
        skel.least_share_distance = run.least_share_distance;
        skel.ok = true;
        realizations = std::move(run.realizations);
        for (const auto& [name, labels] : realizations)
            result.alternatives["skeleton realization: " + name] =
                polygon_labels_from_triangles(target, labels);
        skel.matched_share = kept_matched =
            std::max(0.0, matched_share_of(report.data()["skeleton_transfer"],
                                           options.auto_method.matched_by_ownership));
        // the rules read the best-explained voter's share (auto.matched_by_voters)
        if (options.auto_method.matched_by_voters)
            skel.matched_share = std::max(skel.matched_share, run.voters_matched_share);
    } catch (const std::exception&) {
        skel.error = error_text(std::current_exception());  // rethrows a cancellation
    }
    result.alternatives["nearest"] = polygon_labels_from_triangles(target, rigid.triangle_labels);
    // The skeleton result picks among rigid alignments of nearly equal fit (symmetric shapes
    // have several: an airplane upside down fits almost as well).
    size_t guided = 0;  // which alignment candidate labels the rigid result
    const std::vector<double> areas = triangle_areas(target);  // for every agreement below
    RealizationScore rigid_score = judge(body, rigid.triangle_labels);  // of the labels kept
    rigid.foreign_border = foreign_border(body, rigid.triangle_labels);
    if (skel.ok) skel.foreign_border = foreign_border(body, skel.triangle_labels);
    // A scrambled skeleton result (rule 1b against the best-fitting alignment) guides nothing.
    const bool scrambled = skel.ok && scrambled_skeleton(rigid, skel, ao);
    if (scrambled && ao.guide_rigid) report.data()["auto_guided"] = {{"skipped", "scrambled"}};
    if (skel.ok && ao.guide_rigid && !scrambled) {
        const double first = label_agreement(areas, rigid.triangle_labels, skel.triangle_labels);
        double best = first + ao.min_agreement_gain;  // to beat
        const RealizationScore best_fit = rigid_score;
        size_t chosen = 0;
        for (size_t i = 1; i < alignments.size(); ++i) {
            if (!(alignments[i].chamfer <= alignments.front().chamfer * (1.0 + ao.chamfer_slack)))
                continue;
            progress.check();
            Report scratch;  // the first candidate's warnings were reported already
            auto candidate = nearest_source->transfer(target, alignments[i], Progress(), scratch);
            relabel_small_pieces_of_input(target, options.proxy, candidate, scratch);
            const double a = label_agreement(areas, candidate, skel.triangle_labels);
            const RealizationScore score = judge(body, candidate);
            if (guided_candidate_wins(a, best, score, best_fit, ao,
                                      options.skeleton_transfer.thickness_weight)) {
                best = a;
                chosen = i;
                rigid.triangle_labels = std::move(candidate);
                rigid_score = score;
            }
        }
        if (chosen == 0) best = first;
        guided = chosen;
        report.data()["auto_guided"] = {{"candidate", chosen},
                                        {"rotation_index", alignments[chosen].rotation_index},
                                        {"chamfer", alignments[chosen].chamfer},
                                        {"agreement", best},
                                        {"agreement_unguided", first}};
        result.alternatives["nearest_guided"] =
            polygon_labels_from_triangles(target, rigid.triangle_labels);
        if (chosen > 0) rigid.foreign_border = foreign_border(body, rigid.triangle_labels);
    }
    rigid.share_distance = rigid_score.share_distance;
    rigid.thickness_distance = rigid_score.thickness_distance;
    if (skel.ok) skel.agreement = label_agreement(areas, rigid.triangle_labels, skel.triangle_labels);
    nlohmann::json rigid_agreements = nlohmann::json::object();  // for the record
    for (const auto& [name, labels] : realizations)
        rigid_agreements[name] = label_agreement(areas, rigid.triangle_labels, labels);
    AutoChoice choice =
        choose_auto(rigid, skel, ao, options.skeleton_transfer.thickness_weight);
    if (choice.method == "nearest" && guided > 0)
        choice.reason += "; the rigid alignment is candidate " + std::to_string(guided + 1) +
                         " of " + std::to_string(alignments.size()) +
                         ", the one that agrees best with the skeleton result";
    if (!skel.ok)
        report.warn("auto_skeleton_failed",
                    "the skeleton method failed (" + skel.error + "); nearest decided", "target");
    nlohmann::json skeleton_json = {{"ok", skel.ok}};
    if (skel.ok) {
        skeleton_json["matched_share"] = skel.matched_share;
        skeleton_json["kept_matched_share"] = kept_matched;
        skeleton_json["share_distance"] = skel.share_distance;
        skeleton_json["thickness_distance"] = skel.thickness_distance;
        if (skel.least_share_distance >= 0)
            skeleton_json["least_share_distance"] = skel.least_share_distance;
        skeleton_json["agreement"] = skel.agreement;
        skeleton_json["foreign_border"] = skel.foreign_border;
        if (!realizations.empty()) skeleton_json["realization_agreement"] = rigid_agreements;
    } else {
        skeleton_json["error"] = skel.error;
    }
    report.data()["auto"] = {
        {"method", choice.method},
        {"reason", choice.reason},
        {"nearest",
         {{"chamfer", rigid.chamfer},
          {"share_distance", rigid.share_distance},
          {"thickness_distance", rigid.thickness_distance},
          {"foreign_border", rigid.foreign_border}}},
        {"skeleton", skeleton_json}};
    if (skel.ok)
        result.alternatives["skeleton"] = polygon_labels_from_triangles(target, skel.triangle_labels);
    if (choice.method != "skeleton") return std::move(rigid.triangle_labels);
    nlohmann::json parts =
        fall_back_per_part(target, shares, rigid.triangle_labels, skel.triangle_labels, ao,
                           judged(body));
    int fallen = 0;
    for (auto& [part, decision] : parts.items()) {
        if (decision["method"] == "nearest") ++fallen;
        const int v = std::stoi(part);
        if (v >= 0 && v < static_cast<int>(labels.names.size())) decision["name"] = labels.names[v];
    }
    if (fallen > 0)
        report.warn("auto_part_fallback",
                    std::to_string(fallen) +
                        " parts had an implausible area in the skeleton result and take the "
                        "rigid result's labels",
                    "target");
    if (!parts.empty()) report.data()["auto"]["parts"] = parts;
    return std::move(skel.triangle_labels);
}

PreparedSource::PreparedSource(const Mesh& source, const Labels& labels,
                               const TransferOptions& options, Report& report)
    : impl_(new Impl{source, labels, options, nullptr, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}}) {
    StageTimer timer(report, "prepare_source");
    if (const int draws = options.skeleton_transfer.draws;
        options.skeleton_transfer.second_opinion && (draws < 2 || draws > 6))
        throw InputError("option 'skeleton_transfer.draws' must be in 2..6, got " +
                         std::to_string(draws));
    require_finite_non_negative(options.skeleton_transfer.layout_weight,
                                "skeleton_transfer.layout_weight");
    check_border_snap_options(options.border_snap);
    require_finite_non_negative(options.skeleton_transfer.residual_weight,
                                "skeleton_transfer.residual_weight");
    require_finite_non_negative(options.skeleton_transfer.foreign_weight,
                                "skeleton_transfer.foreign_weight");
    require_finite_non_negative(options.skeleton_transfer.vote_temperature,
                                "skeleton_transfer.vote_temperature");
    require_share(options.skeleton_transfer.vote_min_agreement, "skeleton_transfer.vote_min_agreement");
    require_finite_non_negative(options.auto_method.foreign_border_gain, "auto.foreign_border_gain");
    require_finite_non_negative(options.auto_method.max_foreign_border, "auto.max_foreign_border");
    require_share(options.auto_method.foreign_border_min_share, "auto.foreign_border_min_share");
    validate_labels(source, labels);
    const auto tri_labels = triangle_labels_from_polygons(source, labels.ids);
    if (std::none_of(tri_labels.begin(), tri_labels.end(), [](int v) { return v >= 0; }))
        throw InputError("the source has no labelled faces");
    const bool snap = options.border_snap.enabled;
    const bool count_pieces = options.skeleton_transfer.repair_pieces;
    if (options.method != "nearest" && (snap || count_pieces)) {
        // On the source welded (split seams joined): its snapped pairs and its piece counts.
        const Mesh welded = welded_mesh(source, options.proxy);
        if (snap) {
            StageTimer snap_timer(report, "border_snap_source");
            impl_->snap_pairs =
                source_snap_pairs(welded, tri_labels, labels.names, options.border_snap, report);
        }
        if (count_pieces)
            impl_->piece_counts = part_piece_counts(welded, build_mesh_edges(welded), tri_labels,
                                                    options.skeleton_transfer.pieces.min_share);
    }
    {
        Mesh body;
        std::vector<int> kept, body_labels;
        const Mesh& aligned = alignment_body(source, options.proxy, body, kept);
        for (int t : kept) body_labels.push_back(tri_labels[t]);
        const bool body_labelled =
            std::any_of(body_labels.begin(), body_labels.end(), [](int v) { return v >= 0; });
        impl_->nearest_source = body_labelled
            ? std::make_unique<NearestSource>(aligned, body_labels, options.align)
            : std::make_unique<NearestSource>(source, tri_labels, options.align);
        impl_->shares = body_labelled ? part_area_shares(aligned, body_labels)
                                      : part_area_shares(source, tri_labels);
        if (options.method != "nearest") {  // the skeleton realizations and auto judge by it
            const Mesh& measured = body_labelled ? aligned : source;
            const std::vector<int>& measured_labels = body_labelled ? body_labels : tri_labels;
            {
                StageTimer thickness_timer(report, "thickness");
                impl_->thickness = part_thickness_profile(measured, triangle_thickness(measured),
                                                          measured_labels);
            }
            // the part layout and borders, where something reads them
            const bool layout = measures_layout(options), borders = measures_borders(options);
            if (layout || borders) {
                const MeshEdges edges = build_mesh_edges(measured);
                if (layout) impl_->layout = part_layout(measured, edges, measured_labels);
                if (borders) impl_->borders = part_borders(measured, edges, measured_labels);
            }
        }
    }
    impl_->triangle_labels = tri_labels;
    if (options.method != "nearest") {
        impl_->proxied = make_proxied(source, options.proxy, Progress(), report);
        const Mesh& working = impl_->proxied.working();
        impl_->working_labels = working_labels(impl_->proxied, tri_labels);
        // Every draw (an error is passed on); the later draws' warnings repeat the first's,
        // their times count.
        impl_->analysed = analyse_draws(working, options.analysis, options.skeleton,
                                        impl_->draw_count(), Progress(), report);
        for (const AnalysedMesh& a : impl_->analysed)
            impl_->node_labels.push_back(majority_node_labels(a.skeleton, working, impl_->working_labels,
                                                               NodeVertices::collapsed));
        report.data()["source_skeleton"] = {
            {"nodes", impl_->analysed[0].skeleton.node_count()},
            {"links", impl_->analysed[0].skeleton.links.size()}};
    }
    report.set_counter("source_parts", labels.part_count());
}

PreparedSource::~PreparedSource() = default;

const Labels& PreparedSource::labels() const { return impl_->labels; }

TargetResult PreparedSource::transfer(const Mesh& target, const Progress& progress) const {
    TargetResult result;
    StageTimer timer(result.report, "total");
    try {
        progress.check();
        const TransferOptions& o = impl_->options;
        std::vector<int> tri;
        if (o.method == "skeleton") tri = impl_->skeleton(target, nullptr, progress, result.report).labels;
        else if (o.method == "nearest") tri = impl_->nearest(target, progress, result.report);
        else tri = impl_->automatic(target, progress, result);
        result.labels = polygon_labels_from_triangles(target, tri);
        result.report.data()["method"] = o.method;
        result.ok = true;
    } catch (const CancelledError& e) {
        result.error = e.what();
        result.error_kind = "cancelled";
    } catch (const InputError& e) {
        result.error = e.what();
        result.error_kind = "input";
    } catch (const std::bad_alloc&) {
        result.error = "out of memory";
        result.error_kind = "internal";
    } catch (const std::exception& e) {
        result.error = e.what();
        result.error_kind = "internal";
    }
    result.seconds = timer.elapsed();
    return result;
}

std::vector<TargetResult> transfer_labels(const Mesh& source, const Labels& labels,
                                          const std::vector<const Mesh*>& targets,
                                          const TransferOptions& options, const Progress& progress,
                                          Report& report) {
    progress.report(0.0, "preparing the source");
    PreparedSource prepared(source, labels, options, report);
    std::vector<TargetResult> results(targets.size());
    const int n = static_cast<int>(targets.size());
    // Each target reports its own fraction; the job's fraction is their mean, never decreasing.
    MeanProgress mean(progress, n);
    std::atomic<int> finished{0};
    const int jobs = options.jobs > 0
                         ? options.jobs
                         : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    // All `jobs` threads even for fewer targets: the stages' own loops (and the skeleton chain's
    // two realizations) use the ones the targets leave free.
    tbb::task_arena arena(jobs);
    arena.execute([&] {
        tbb::parallel_for(0, n, 1, [&](int i) {
            if (progress.cancelled()) {
                results[i].error = "cancelled before this target started";
                results[i].error_kind = "cancelled";
                return;
            }
            const std::string name = "target " + std::to_string(i + 1) + " of " + std::to_string(n);
            Progress target_progress(
                [&, i, name](double f, const std::string& what) {
                    mean.report(i, 0.95 * f, name + ": " + what);
                },
                progress.cancel_token());
            results[i] = prepared.transfer(*targets[i], target_progress);
            const int count = ++finished;
            mean.report(i, 1.0, std::to_string(count) + " of " + std::to_string(n) + " targets done");
        });
    });
    int ok = 0;
    for (const auto& r : results) ok += r.ok ? 1 : 0;
    report.set_counter("targets", n);
    report.set_counter("targets_ok", ok);
    report.set_counter("targets_failed", n - ok);
    if (progress.cancelled()) report.warn("cancelled", "the transfer was cancelled by the caller");
    return results;
}

nlohmann::json transfer_report_json(const Report& report, const std::vector<TargetResult>& results,
                                    const std::vector<std::string>& target_names,
                                    const Labels& source_labels) {
    nlohmann::json out = report.to_json();
    out["source_parts"] = source_labels.names;
    out["targets"] = nlohmann::json::array();
    // The source's parts: every name, else the values in use (label values may be sparse,
    // e.g. one face with segment 2000000000: never loop up to the largest).
    std::set<int> source_parts(source_labels.ids.begin(), source_labels.ids.end());
    source_parts.erase(kUnassigned);
    for (int v = 0; v < static_cast<int>(source_labels.names.size()); ++v) source_parts.insert(v);
    for (size_t i = 0; i < results.size(); ++i) {
        const auto& r = results[i];
        nlohmann::json t = r.report.to_json();
        t["name"] = i < target_names.size() ? target_names[i] : std::to_string(i);
        t["ok"] = r.ok;
        t["seconds_total"] = r.seconds;
        if (!r.ok) {
            t["error"] = r.error;
            t["error_kind"] = r.error_kind;
        } else {
            std::map<int, int> counts;
            for (int v : r.labels) counts[v]++;
            nlohmann::json parts = nlohmann::json::object();
            int present = 0;
            for (const auto& [v, c] : counts) {
                if (v < 0) {
                    t["unassigned_faces"] = c;
                    continue;
                }
                ++present;
                const std::string name = v < static_cast<int>(source_labels.names.size())
                                             ? source_labels.names[v]
                                             : std::to_string(v);
                parts[name] = c;
            }
            t["parts"] = parts;
            t["part_count"] = present;
            nlohmann::json missing = nlohmann::json::array();
            for (int v : source_parts)
                if (!counts.count(v))
                    missing.push_back(v < static_cast<int>(source_labels.names.size())
                                          ? nlohmann::json(source_labels.names[v])
                                          : nlohmann::json(v));
            t["parts_missing"] = missing;
        }
        out["targets"].push_back(std::move(t));
    }
    return out;
}

}  // namespace segtransfer
