#pragma once
//! \file realizations.h
//! Several analyses of each mesh ("draws": two vertex numberings at one or more MSP spacings),
//! the correspondences between them ("realizations"), and the label-free consensus that picks
//! one correspondence for the `match` command and the Python module's match.
//! See docs/stages/correspond.md, "Realizations".

#include "segtransfer/correspond/correspond.h"

#include <functional>
#include <string>
#include <vector>

namespace segtransfer {

//! Which analyses one realization matches: the source's and the target's draw, and its name in
//! the report.
struct RealizationPairing {
    int source = 0, target = 0;
    std::string name;  //!< "first", "second", "first source, second target", ...
};

//! The realizations of `draws` analyses per mesh: for each spacing (draws 2s and 2s + 1) each
//! of its draws matched with itself, then, with `cross`, each with the other (an odd last
//! draw only with itself). Two draws give "first", "second", "first source, second target",
//! "second source, first target". Throws InputError unless 1 <= draws <= 6.
std::vector<RealizationPairing> realization_pairings(int draws, bool cross);

//! The analysis options of draw k: the other vertex numbering (canonical_order flipped; with
//! geometric_draws canonical start 2, even draws start 0) when k is odd, the MSP traced
//! k / 2 hops more widely spaced; so draw k differs from draw k % 2 in the MSP spacing only
//! (what for_each_draw and analyse_draws rely on).
AnalysisOptions draw_analysis_options(const AnalysisOptions& base, int k);

//! Runs analyse(k) for the draws 0..draws-1: the first draw of each numbering (0 and 1) at
//! once, then the later draws at once, so that each of those can reuse the analysis of draw
//! k % 2 for what does not depend on the MSP. An exception of analyse is passed on.
void for_each_draw(int draws, const std::function<void(int)>& analyse);

//! The mesh analysed and skeletonised on each draw (draw_analysis_options; the later draws
//! reuse draw k % 2's functions as analyse_and_extract allows). Stage times of every draw go
//! into `report`, warnings of the first. Throws InputError unless 1 <= draws <= 6.
std::vector<SurfaceSkeleton> analyse_draws(const Mesh& mesh, const AnalysisOptions& analysis,
                                           const SkeletonOptions& skeleton, int draws,
                                           const Progress& progress, Report& report);

//! Where a correspondence sends each target vertex on the source: the mean position of the
//! source vertices that collapsed into the source node matched to the node the target vertex
//! collapsed into (Skeleton::collapsed_of; an unmatched target node takes the nearest matched
//! one's, by skeleton edges; NaN where there is none).
std::vector<Vec3> carried_positions(const Mesh& source, const Skeleton& source_skeleton,
                                    const Skeleton& target_skeleton, const Correspondence& c,
                                    int target_vertex_count);

//! Share of `areas` (per target vertex) where the two carried positions are both known and
//! within `distance` of each other.
double carried_agreement(const std::vector<Vec3>& a, const std::vector<Vec3>& b,
                         const std::vector<double>& areas, double distance);

//! One realization of the match: its pairing, its correspondence and how far the others agree
//! with it (mean carried_agreement, 0..1; 1 with one realization).
struct MatchRealization {
    RealizationPairing pairing;
    Correspondence correspondence;
    double consensus = 1.0;
};

//! Every realization and the one kept (the largest consensus; the first on a tie).
struct RealizationsMatch {
    std::vector<MatchRealization> realizations;
    int chosen = 0;
    const MatchRealization& kept() const { return realizations[chosen]; }
};

//! Matches the draws of the two meshes (analyse_draws with options.match_draws) pairwise
//! (realization_pairings with options.match_cross_realizations), in parallel, and keeps the
//! correspondence the others agree with most: carried_agreement over the target's vertex areas
//! within options.consensus_distance x the source's bounding-box diagonal. Report: stage times
//! and counters of every correspondence, warnings of the kept one, data "match_realizations"
//! (names, consensus, log10 leaf costs, chosen), counter correspond.realizations.
RealizationsMatch match_realizations(const Mesh& source, const std::vector<SurfaceSkeleton>& s,
                                     const Mesh& target, const std::vector<SurfaceSkeleton>& t,
                                     const CorrespondOptions& options, const Progress& progress,
                                     Report& report);

//! Both meshes analysed on options.match_draws draws and their realizations matched
//! (analyse_draws, match_realizations): what `segtransfer match` and the Python module's match
//! return. The kept realization's analyses and correspondence through the accessors.
struct MeshesMatch {
    std::vector<SurfaceSkeleton> source_draws, target_draws;
    RealizationsMatch realizations;
    const MatchRealization& kept() const { return realizations.kept(); }
    const SurfaceSkeleton& source() const { return source_draws[kept().pairing.source]; }
    const SurfaceSkeleton& target() const { return target_draws[kept().pairing.target]; }
    const Correspondence& correspondence() const { return kept().correspondence; }
};
MeshesMatch match_meshes(const Mesh& source, const Mesh& target, const AnalysisOptions& analysis,
                         const SkeletonOptions& skeleton, const CorrespondOptions& options,
                         const Progress& progress, Report& report);

}  // namespace segtransfer
