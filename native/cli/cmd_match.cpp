// `segtransfer match SOURCE_MESH TARGET_MESH --out FILE.json [--picture FILE.png]`: the skeleton
// correspondence of two meshes as JSON (both skeletons, node and link pairs, what is unmatched,
// every cost, the tree nodes explored). `segtransfer match --psb DIR`: the correspondence
// benchmark over the unpacked Princeton Segmentation Benchmark: per category, the share of
// matched source skeleton length whose part label equals its matched target node's.

#include "commands.h"
#include "common.h"

#include "segtransfer/core/errors.h"
#include "segtransfer/correspond/correspond.h"
#include "segtransfer/correspond/realizations.h"
#include "segtransfer/mesh/intake.h"
#include "segtransfer/mesh/io.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

namespace segtransfer::cli {

namespace {

namespace fs = std::filesystem;

struct MatchArgs {
    std::string source;
    std::string target;
    std::string out;
    std::string picture;
    std::string preset;
    std::vector<std::string> sets;
    std::string psb;
    std::vector<std::string> categories;
    int limit = 0;
    std::string details;
};

// The 12 categories the thesis' method is meant for (issue 11's goal).
const std::vector<std::string> kArticulated = {"Human", "FourLeg", "Ant",     "Teddy",
                                               "Armadillo", "Bird", "Fish", "Octopus",
                                               "Hand",  "Plier",   "Airplane", "Chair"};

// A benchmark mesh read and analysed on each of correspond.match_draws draws (the source once
// for all its category's targets).
struct Drawn {
    Mesh mesh;
    std::vector<SurfaceSkeleton> draws;
};

Drawn analyse_file(const std::string& path, const TransferOptions& o, const Progress& progress,
                   Report& report) {
    Drawn d;
    d.mesh = load_mesh(path, o.intake, report);
    d.draws = analyse_draws(d.mesh, o.analysis, o.skeleton, o.correspond.match_draws, progress, report);
    return d;
}

void run_pair(const MatchArgs& a) {
    const TransferOptions o = resolve_options(a.preset, a.sets, "", -1);
    Report report;
    const Progress progress(terminal_progress("match"), nullptr);
    const Mesh source = load_mesh(a.source, o.intake, report);
    const Mesh target = load_mesh(a.target, o.intake, report);
    const MeshesMatch m = match_meshes(source, target, o.analysis, o.skeleton, o.correspond,
                                       progress, report);
    const MatchRealization& kept = m.kept();
    const Correspondence& c = kept.correspondence;
    nlohmann::json j = correspondence_to_json(m.source().skeleton, m.target().skeleton, c);
    j["report"] = report.to_json();
    write_text_file_atomic(a.out, j.dump(1) + "\n");
    if (!a.picture.empty()) render_picture(a.out, a.picture, {&source, &target});
    std::printf("%zu key node pairs, %zu link pairs, unmatched links %zu source / %zu target, "
                "%d tree nodes, %.1f ms; realization '%s' of %zu (consensus %.3f) -> %s\n",
                c.key_pairs.size(), c.link_pairs.size(), c.unmatched_source_links.size(),
                c.unmatched_target_links.size(), c.tree_nodes_explored, 1000.0 * c.seconds,
                kept.pairing.name.c_str(), m.realizations.realizations.size(), kept.consensus,
                a.out.c_str());
    if (c.stopped_early) std::printf("the search stopped early (a bound was hit)\n");
}

struct SkeletonModel {
    int id = 0;
    Drawn d;
    std::vector<std::vector<int>> node_labels;  // per draw, per skeleton node, category-wide label values
};

SkeletonModel load_skeleton_model(const fs::path& psb, const std::string& category, int id,
                                  const TransferOptions& o, std::map<std::string, int>& names) {
    SkeletonModel m;
    m.id = id;
    Report report;
    m.d = analyse_file((psb / "off" / (std::to_string(id) + ".off")).string(), o, Progress(), report);
    const fs::path lp = psb / "labels" / category / (std::to_string(id) + "_labels.txt");
    const Labels l = read_labels_file(lp.string(), m.d.mesh.polygon_count);
    std::vector<int> ids(l.ids.size(), -1);
    for (size_t f = 0; f < l.ids.size(); ++f) {
        if (l.ids[f] < 0) continue;
        const std::string& name = l.names[l.ids[f]];
        auto it = names.emplace(name, static_cast<int>(names.size())).first;
        ids[f] = it->second;
    }
    const std::vector<int> triangle_labels = triangle_labels_from_polygons(m.d.mesh, ids);
    for (const SurfaceSkeleton& draw : m.d.draws)
        m.node_labels.push_back(
            majority_node_labels(draw.skeleton, m.d.mesh, triangle_labels, NodeVertices::owned));
    return m;
}

struct MatchRow {
    std::string category;
    int pairs = 0;
    double agreement = 0, agreement_min = 1, matched = 0, tree = 0, tree_max = 0, ms = 0,
           ms_max = 0, ms_one = 0, agreement_first = 0;
    int not_first = 0;
    int stopped = 0;
};

void run_psb(const MatchArgs& a) {
    const TransferOptions o = resolve_options(a.preset, a.sets, "", -1);
    const fs::path psb = a.psb;
    std::vector<std::string> categories = a.categories;
    if (categories.empty()) {
        if (!fs::is_directory(psb / "labels"))
            throw InputError(a.psb + ": no labels/ folder (unpack the benchmark, see ../shared/psb/README.md)");
        for (const auto& e : fs::directory_iterator(psb / "labels"))
            if (e.is_directory()) categories.push_back(e.path().filename().string());
        std::sort(categories.begin(), categories.end());
    }
    std::ostringstream tsv;
    tsv << "category\tpairs\tagreement\tagreement_min\tmatched_fraction\ttree_nodes\ttree_nodes_max"
           "\tms_per_pair\tms_max\tstopped_early\tms_per_correspondence\tagreement_first"
           "\tnot_first\n";
    std::printf("%-10s %5s %9s %8s %8s %6s %6s %8s %8s %8s %9s %6s\n", "category", "pairs",
                "agreement", "min", "matched", "tree", "max", "ms/pair", "ms max", "ms/corr",
                "first", "other");
    std::vector<MatchRow> rows;
    nlohmann::json details = nlohmann::json::array();
    for (const std::string& category : categories) {
        std::vector<int> ids = psb_category_ids(psb, category);
        if (ids.size() < 2) continue;
        if (a.limit > 0 && static_cast<int>(ids.size()) > a.limit + 1) ids.resize(a.limit + 1);
        std::map<std::string, int> names;
        const SkeletonModel source = load_skeleton_model(psb, category, ids[0], o, names);
        MatchRow r;
        r.category = category;
        for (size_t i = 1; i < ids.size(); ++i) {
            SkeletonModel target;
            try {
                target = load_skeleton_model(psb, category, ids[i], o, names);
            } catch (const Error& e) {
                std::cerr << "segtransfer: " << category << " " << ids[i] << ": " << e.what() << "\n";
                continue;
            }
            Report report;
            const auto t0 = std::chrono::steady_clock::now();
            const RealizationsMatch m = match_realizations(source.d.mesh, source.d.draws,
                                                           target.d.mesh, target.d.draws,
                                                           o.correspond, Progress(), report);
            const double ms =
                std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
            // Every realization scored on its own draws' skeletons and node labels.
            std::vector<CorrespondenceScore> scores;
            for (const MatchRealization& x : m.realizations) {
                const int sd = x.pairing.source, td = x.pairing.target;
                scores.push_back(score_correspondence(source.d.draws[sd].skeleton,
                                                      target.d.draws[td].skeleton, x.correspondence,
                                                      source.node_labels[sd], target.node_labels[td]));
            }
            const Correspondence& c = m.kept().correspondence;
            const CorrespondenceScore& sc = scores[m.chosen];
            ++r.pairs;
            r.agreement += sc.agreement;
            r.agreement_min = std::min(r.agreement_min, sc.agreement);
            r.matched += sc.matched_fraction;
            r.tree += c.tree_nodes_explored;
            r.tree_max = std::max<double>(r.tree_max, c.tree_nodes_explored);
            r.ms += ms;
            r.ms_max = std::max(r.ms_max, ms);
            r.stopped += c.stopped_early;
            double one = 0.0;
            for (const MatchRealization& x : m.realizations) one += 1000.0 * x.correspondence.seconds;
            r.ms_one += one / static_cast<double>(m.realizations.size());
            r.agreement_first += scores.front().agreement;
            r.not_first += m.chosen != 0;
            if (!a.details.empty()) {
                nlohmann::json per = nlohmann::json::array();
                for (size_t k = 0; k < m.realizations.size(); ++k) {
                    const MatchRealization& x = m.realizations[k];
                    per.push_back({{"name", x.pairing.name},
                                   {"consensus", x.consensus},
                                   {"log10_leaf_cost", x.correspondence.log10_leaf_cost},
                                   {"agreement", scores[k].agreement}});
                }
                details.push_back({{"category", category},
                                   {"source", ids[0]},
                                   {"target", ids[i]},
                                   {"chosen", m.chosen},
                                   {"realizations", per}});
            }
        }
        if (r.pairs == 0) continue;
        const double n = r.pairs;
        r.agreement /= n, r.matched /= n, r.tree /= n, r.ms /= n, r.ms_one /= n, r.agreement_first /= n;
        std::printf("%-10s %5d %9.3f %8.3f %8.3f %6.1f %6.0f %8.2f %8.2f %8.2f %9.3f %6d\n",
                    category.c_str(), r.pairs, r.agreement, r.agreement_min, r.matched, r.tree,
                    r.tree_max, r.ms, r.ms_max, r.ms_one, r.agreement_first, r.not_first);
        std::fflush(stdout);
        tsv << category << '\t' << r.pairs << '\t' << r.agreement << '\t' << r.agreement_min << '\t'
            << r.matched << '\t' << r.tree << '\t' << r.tree_max << '\t' << r.ms << '\t' << r.ms_max
            << '\t' << r.stopped << '\t' << r.ms_one << '\t' << r.agreement_first << '\t'
            << r.not_first << '\n';
        rows.push_back(r);
    }
    double sum = 0, sum_first = 0;
    int count = 0;
    for (const MatchRow& r : rows)
        if (std::find(kArticulated.begin(), kArticulated.end(), r.category) != kArticulated.end())
            sum += r.agreement, sum_first += r.agreement_first, ++count;
    if (count > 0) {
        std::printf("mean agreement over the %d articulated categories: %.3f (the first realization "
                    "alone: %.3f)\n",
                    count, sum / count, sum_first / count);
        tsv << "# mean agreement over " << count << " articulated categories\t" << sum / count << "\n";
    }
    if (!a.out.empty()) write_text_file_atomic(a.out, tsv.str());
    if (!a.details.empty()) write_text_file_atomic(a.details, details.dump(1) + "\n");
}

}  // namespace

void add_match_command(CLI::App& app) {
    auto args = std::make_shared<MatchArgs>();
    CLI::App* cmd = app.add_subcommand(
        "match", "Skeleton correspondence of two meshes (or, with --psb, its benchmark)");
    cmd->add_option("SOURCE_MESH", args->source, "Source mesh (OFF, OBJ or PLY)");
    cmd->add_option("TARGET_MESH", args->target, "Target mesh");
    cmd->add_option("--out", args->out,
                    "Correspondence JSON (pair mode; required) or the benchmark table as TSV "
                    "(--psb mode)");
    cmd->add_option("--picture", args->picture,
                    "Also draw both skeletons side by side, matched nodes in one colour (PNG; "
                    "python3 + matplotlib)");
    cmd->add_option("--preset", args->preset,
                    "Preset name or JSON file (analysis, skeleton, correspond keys)");
    cmd->add_option("--set", args->sets,
                    "Override one option, e.g. --set correspond.t_n=0.03 (repeatable)");
    cmd->add_option("--psb", args->psb,
                    "Benchmark mode: the unpacked benchmark folder (off/, labels/)");
    cmd->add_option("--categories", args->categories, "Benchmark mode: only these categories");
    cmd->add_option("--limit", args->limit, "Benchmark mode: at most this many targets per category");
    cmd->add_option("--details", args->details,
                    "Benchmark mode: also write every pair's realizations (consensus, log10 leaf "
                    "cost, label agreement, which was kept) as JSON");
    cmd->callback([args] {
        if (!args->psb.empty()) {
            run_psb(*args);
            return;
        }
        if (args->source.empty() || args->target.empty() || args->out.empty())
            throw InputError("match: give SOURCE_MESH TARGET_MESH --out FILE.json, or --psb DIR");
        run_pair(*args);
    });
}

}  // namespace segtransfer::cli
