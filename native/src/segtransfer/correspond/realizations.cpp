#include "segtransfer/correspond/realizations.h"

#include "segtransfer/core/errors.h"
#include "segtransfer/correspond/internal.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <exception>
#include <limits>

namespace segtransfer {

std::vector<RealizationPairing> realization_pairings(int draws, bool cross) {
    if (draws < 1 || draws > 6)
        throw InputError("realization_pairings: draws must be in 1..6, got " + std::to_string(draws));
    static const char* const kOrdinal[] = {"first", "second", "third", "fourth", "fifth", "sixth"};
    std::vector<RealizationPairing> out;
    for (int a = 0; a < draws; a += 2) {
        const int b = a + 1;
        out.push_back({a, a, kOrdinal[a]});
        if (b < draws) out.push_back({b, b, kOrdinal[b]});
        if (b < draws && cross) {
            out.push_back({a, b, std::string(kOrdinal[a]) + " source, " + kOrdinal[b] + " target"});
            out.push_back({b, a, std::string(kOrdinal[b]) + " source, " + kOrdinal[a] + " target"});
        }
    }
    return out;
}

AnalysisOptions draw_analysis_options(const AnalysisOptions& base, int k) {
    AnalysisOptions analysis = base;
    if (base.geometric_draws) {
        analysis.canonical_order = true;
        analysis.canonical_start = k % 2 == 0 ? 0 : 2;  // the far end (1) draws worse
    } else if (k % 2 == 1) {
        analysis.canonical_order = !analysis.canonical_order;
    }
    analysis.msp_skip_hops_offset += k / 2;
    return analysis;
}

void for_each_draw(int draws, const std::function<void(int)>& analyse) {
    const int first = std::min(draws, 2);
    tbb::parallel_for(0, first, [&](int k) { analyse(k); });
    if (draws > first) tbb::parallel_for(first, draws, [&](int k) { analyse(k); });
}

std::vector<SurfaceSkeleton> analyse_draws(const Mesh& mesh, const AnalysisOptions& analysis,
                                           const SkeletonOptions& skeleton, int draws,
                                           const Progress& progress, Report& report) {
    if (draws < 1 || draws > 6)
        throw InputError("draws must be in 1..6 (correspond.match_draws, skeleton_transfer.draws), got " +
                         std::to_string(draws));
    std::vector<SurfaceSkeleton> out(draws);
    std::vector<Report> reports(draws);
    MeanProgress parts(progress, draws);
    for_each_draw(draws, [&](int k) {
        out[k] = analyse_and_extract(mesh, draw_analysis_options(analysis, k), skeleton, parts.part(k),
                                     reports[k], k >= 2 ? &out[k % 2].functions : nullptr);
    });
    report.merge(reports[0]);
    for (int k = 1; k < draws; ++k) report.merge_seconds(reports[k]);
    return out;
}

std::vector<Vec3> carried_positions(const Mesh& source, const Skeleton& source_skeleton,
                                    const Skeleton& target_skeleton, const Correspondence& c,
                                    int target_vertex_count) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    const int ns = source_skeleton.node_count(), nt = target_skeleton.node_count();
    // Each source node: the mean of the vertices that collapsed into it (none: unknown).
    std::vector<Vec3> centre(ns, Vec3::Constant(nan));
    for (int s = 0; s < ns; ++s) {
        Vec3 sum = Vec3::Zero();
        int count = 0;
        for (int v : source_skeleton.collapsed_of(s))
            if (v >= 0 && v < source.vertex_count()) sum += source.positions[v], ++count;
        if (count > 0) centre[s] = sum / count;
    }
    // Each target node: its match's centre, else (breadth first along the skeleton, in node
    // order) the nearest matched node's.
    std::vector<Vec3> at(nt, Vec3::Constant(nan));
    std::vector<char> known(nt, 0);
    std::deque<int> queue;
    for (int j = 0; j < nt; ++j) {
        const int s = j < static_cast<int>(c.target_node_match.size()) ? c.target_node_match[j] : -1;
        if (s >= 0 && s < ns && std::isfinite(centre[s].x())) {
            at[j] = centre[s];
            known[j] = 1;
            queue.push_back(j);
        }
    }
    while (!queue.empty()) {
        const int a = queue.front();
        queue.pop_front();
        for (int b : target_skeleton.node_neighbors[a])
            if (!known[b]) {
                at[b] = at[a];
                known[b] = 1;
                queue.push_back(b);
            }
    }
    std::vector<Vec3> out(target_vertex_count, Vec3::Constant(nan));
    for (int j = 0; j < nt; ++j)
        for (int v : target_skeleton.collapsed_of(j))
            if (v >= 0 && v < target_vertex_count) out[v] = at[j];
    return out;
}

double carried_agreement(const std::vector<Vec3>& a, const std::vector<Vec3>& b,
                         const std::vector<double>& areas, double distance) {
    ST_ASSERT(a.size() == b.size() && a.size() == areas.size(), "one position and area per vertex");
    double agree = 0.0, total = 0.0;
    const double d2 = distance * distance;
    for (size_t v = 0; v < a.size(); ++v) {
        total += areas[v];
        if (std::isfinite(a[v].x()) && std::isfinite(b[v].x()) && (a[v] - b[v]).squaredNorm() <= d2)
            agree += areas[v];
    }
    return total > 0.0 ? agree / total : 0.0;
}

RealizationsMatch match_realizations(const Mesh& source, const std::vector<SurfaceSkeleton>& s,
                                     const Mesh& target, const std::vector<SurfaceSkeleton>& t,
                                     const CorrespondOptions& options, const Progress& progress,
                                     Report& report) {
    if (!(options.consensus_distance > 0.0))
        throw InputError("correspond.consensus_distance must be > 0, got " +
                         std::to_string(options.consensus_distance));
    if (s.empty() || s.size() != t.size())
        throw InputError("match_realizations: both meshes need the same number of draws (got " +
                         std::to_string(s.size()) + " and " + std::to_string(t.size()) + ")");
    const int draws = static_cast<int>(s.size());
    RealizationsMatch out;
    for (const RealizationPairing& p : realization_pairings(draws, options.match_cross_realizations))
        out.realizations.push_back({p, {}, 1.0});
    const int n = static_cast<int>(out.realizations.size());
    // Each draw's graph once (a draw serves two pairings), then the pairings' searches.
    std::vector<correspond_detail::SkeletonGraph> gs(draws), gt(draws);
    {
        StageTimer timer(report, "correspond");
        tbb::parallel_for(0, 2 * draws, [&](int k) {
            const SurfaceSkeleton& d = k < draws ? s[k] : t[k - draws];
            (k < draws ? gs[k] : gt[k - draws]) = correspond_detail::build_graph(d.skeleton, d.functions);
        });
    }
    std::vector<Report> reports(n);
    std::vector<std::exception_ptr> errors(n);
    MeanProgress parts(progress, n);
    tbb::parallel_for(0, n, [&](int k) {
        MatchRealization& r = out.realizations[k];
        try {
            r.correspondence = correspond_detail::match_graphs(
                gs[r.pairing.source], gt[r.pairing.target], options, parts.part(k), reports[k]);
        } catch (...) {
            errors[k] = std::current_exception();
        }
    });
    for (const auto& e : errors)
        if (e) std::rethrow_exception(e);  // match_graphs fails only on cancellation or a bug
    if (n > 1) {
        std::vector<std::vector<Vec3>> carried(n);
        tbb::parallel_for(0, n, [&](int k) {
            const MatchRealization& r = out.realizations[k];
            carried[k] = carried_positions(source, s[r.pairing.source].skeleton,
                                           t[r.pairing.target].skeleton, r.correspondence,
                                           target.vertex_count());
        });
        const std::vector<double>& areas = t.front().functions.vertex_areas;  // in the mesh's numbering
        const double distance = options.consensus_distance * bounding_box_diagonal(source);
        std::vector<std::vector<double>> agreement(n, std::vector<double>(n, 1.0));
        for (int a = 0; a < n; ++a)
            for (int b = a + 1; b < n; ++b)
                agreement[a][b] = agreement[b][a] = carried_agreement(carried[a], carried[b], areas, distance);
        for (int a = 0; a < n; ++a) {
            double sum = 0.0;
            for (int b = 0; b < n; ++b)
                if (b != a) sum += agreement[a][b];
            out.realizations[a].consensus = sum / (n - 1);
            if (out.realizations[a].consensus > out.realizations[out.chosen].consensus) out.chosen = a;
        }
    }
    report.merge(reports[out.chosen]);
    for (int k = 0; k < n; ++k)
        if (k != out.chosen) report.merge_seconds(reports[k]);
    nlohmann::json names = nlohmann::json::array(), consensus = nlohmann::json::array(),
                   leaf = nlohmann::json::array();
    for (const MatchRealization& r : out.realizations) {
        names.push_back(r.pairing.name);
        consensus.push_back(r.consensus);
        leaf.push_back(r.correspondence.log10_leaf_cost);
    }
    report.data()["match_realizations"] = {{"names", names},
                                           {"consensus", consensus},
                                           {"log10_leaf_cost", leaf},
                                           {"chosen", out.kept().pairing.name}};
    report.set_counter("correspond.realizations", n);
    return out;
}

MeshesMatch match_meshes(const Mesh& source, const Mesh& target, const AnalysisOptions& analysis,
                         const SkeletonOptions& skeleton, const CorrespondOptions& options,
                         const Progress& progress, Report& report) {
    MeshesMatch m;
    m.source_draws = analyse_draws(source, analysis, skeleton, options.match_draws, progress, report);
    m.target_draws = analyse_draws(target, analysis, skeleton, options.match_draws, progress, report);
    m.realizations = match_realizations(source, m.source_draws, target, m.target_draws, options,
                                        progress, report);
    return m;
}

}  // namespace segtransfer
