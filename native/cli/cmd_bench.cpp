// `segtransfer bench`: the benchmark over the unpacked Princeton Segmentation Benchmark.
// Per category: source = lowest model id (its labels/ file), targets = the other models;
// label accuracy against labels/, Chen et al. 2009 metrics against the humans in seg/, and the
// same metrics of the benchmark's own labels as the reference a perfect transfer would score.

#include "commands.h"
#include "common.h"
#include "defects.h"

#include "segtransfer/core/errors.h"
#include "segtransfer/eval/metrics.h"
#include "segtransfer/mesh/io.h"

#include <tbb/parallel_for.h>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <sstream>

namespace segtransfer::cli {

namespace fs = std::filesystem;

namespace {

struct BenchArgs {
    std::string psb;
    std::vector<std::string> categories;
    std::string out;
    std::string json_out;
    int limit = 0;
    std::string defect;          // defect kind applied to the targets (empty: none)
    bool defect_source = false;  // apply it to the source too
    std::string defect_out;      // write the defective meshes here (empty: not)
    OptionArgs options;
};

struct Model {
    int id = 0;
    Mesh mesh;
    Labels labels;
    std::vector<std::vector<int>> humans;  // per triangle
};

double median(std::vector<double> v) {
    if (v.empty()) return 0.0;
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double mean(const std::vector<double>& v) {
    if (v.empty()) return 0.0;
    double s = 0;
    for (double x : v) s += x;
    return s / static_cast<double>(v.size());
}

Model load_model(const fs::path& psb, const std::string& category, int id,
                 const IntakeOptions& intake) {
    Model m;
    m.id = id;
    Report r;
    m.mesh = load_mesh((psb / "off" / (std::to_string(id) + ".off")).string(), intake, r);
    m.labels = read_labels_txt(
        (psb / "labels" / category / (std::to_string(id) + "_labels.txt")).string(),
        m.mesh.polygon_count);
    const fs::path seg_dir = psb / "seg" / std::to_string(id);
    std::vector<fs::path> files;
    if (fs::is_directory(seg_dir))
        for (const auto& e : fs::directory_iterator(seg_dir))
            if (e.path().extension() == ".seg") files.push_back(e.path());
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
        const Labels seg = read_seg(f.string(), m.mesh.polygon_count);
        m.humans.push_back(triangle_labels_from_polygons(m.mesh, seg.ids));
    }
    return m;
}

struct Row {
    std::string category;
    int pairs = 0;
    int failed = 0;
    double acc_mean = 0, acc_min = 0;
    PartitionMetrics metrics, reference;
    double seconds_median = 0;
    std::map<std::string, double> stage_median;
};

// Means of the metrics that skip undefined values (CD is NaN where only one side has a cut).
struct MetricMean {
    std::array<double, 7> sum{};
    std::array<int, 7> count{};
    void add(const PartitionMetrics& m) {
        const std::array<double, 7> v{m.cd, m.hd, m.rm, m.rf, m.ri, m.gce, m.lce};
        for (size_t k = 0; k < v.size(); ++k)
            if (std::isfinite(v[k])) {
                sum[k] += v[k];
                ++count[k];
            }
    }
    PartitionMetrics mean() const {
        std::array<double, 7> v{};
        for (size_t k = 0; k < v.size(); ++k)
            v[k] = count[k] ? sum[k] / count[k] : std::numeric_limits<double>::quiet_NaN();
        return {v[0], v[1], v[2], v[3], v[4], v[5], v[6]};
    }
};

std::string fmt(double v, int precision = 3) {
    std::ostringstream s;
    s << std::fixed << std::setprecision(precision) << v;
    return s.str();
}

int run_bench(const BenchArgs& args) {
    const TransferOptions options = args.options.resolve();
    const fs::path psb(args.psb);
    std::vector<std::string> categories = args.categories;
    if (categories.empty()) {
        if (!fs::is_directory(psb / "labels"))
            throw InputError(args.psb + ": no labels/ folder (unpack ../shared/psb/*.tar.xz here)");
        for (const auto& e : fs::directory_iterator(psb / "labels"))
            if (e.is_directory()) categories.push_back(e.path().filename().string());
        std::sort(categories.begin(), categories.end());
    }
    const bool tty = isatty(fileno(stderr));
    std::vector<Row> rows;
    nlohmann::json pairs_json = nlohmann::json::array();
    int total_pairs = 0;
    for (const auto& category : categories) {
        auto ids = psb_category_ids(psb, category);
        if (ids.size() < 2) throw InputError(category + ": fewer than two labelled models");
        if (args.limit > 0 && static_cast<int>(ids.size()) > args.limit + 1) ids.resize(args.limit + 1);
        std::vector<Model> models(ids.size());
        tbb::parallel_for(size_t(0), ids.size(), [&](size_t i) {
            models[i] = load_model(psb, category, ids[i], options.intake);
        });
        if (!args.defect.empty()) {
            // The ground truth carries over by construction; the humans' segmentations do not
            // (the Chen et al. metrics are left out).
            tbb::parallel_for(size_t(args.defect_source ? 0 : 1), models.size(), [&](size_t i) {
                const std::string stem =
                    args.defect_out.empty()
                        ? std::string()
                        : (fs::path(args.defect_out) /
                           (category + "_" + std::to_string(models[i].id) + "_" + args.defect))
                              .string();
                LabelledMesh d = apply_defect(models[i].mesh, models[i].labels, args.defect,
                                              1000u + static_cast<unsigned>(models[i].id),
                                              options.intake, stem);
                models[i].mesh = std::move(d.mesh);
                models[i].labels = std::move(d.labels);
                models[i].humans.clear();
            });
        }
        const Model& source = models[0];
        std::vector<const Mesh*> targets;
        for (size_t i = 1; i < models.size(); ++i) targets.push_back(&models[i].mesh);

        auto cancel = std::make_shared<CancelToken>();
        const std::string prefix = category;
        Progress progress(
            tty ? ProgressCallback([prefix](double f, const std::string& what) {
                std::fprintf(stderr, "\r\033[K%s %3.0f%% %s", prefix.c_str(), 100 * f, what.c_str());
                std::fflush(stderr);
            })
                : ProgressCallback(),
            cancel);
        Report report;
        const auto results = transfer_labels(source.mesh, source.labels, targets, options, progress, report);
        if (tty) std::fprintf(stderr, "\r\033[K");

        Row row;
        row.category = category;
        std::vector<double> acc, secs;
        std::map<std::string, std::vector<double>> stage_secs;
        std::vector<PartitionMetrics> metrics(results.size()), reference(results.size());
        MetricMean metric_mean, reference_mean;
        tbb::parallel_for(size_t(0), results.size(), [&](size_t i) {
            const Model& t = models[i + 1];
            if (t.humans.empty()) return;
            if (results[i].ok) {
                const auto tri = triangle_labels_from_polygons(t.mesh, results[i].labels);
                metrics[i] = evaluate_partition_mean(t.mesh, tri, t.humans);
            }
            reference[i] = evaluate_partition_mean(
                t.mesh, triangle_labels_from_polygons(t.mesh, t.labels.ids), t.humans);
        });
        for (size_t i = 0; i < results.size(); ++i) {
            const auto& r = results[i];
            const Model& t = models[i + 1];
            nlohmann::json pj = {{"category", category}, {"source", source.id}, {"target", t.id},
                                 {"ok", r.ok}};
            if (!r.ok) {
                ++row.failed;
                pj["error"] = r.error;
                pairs_json.push_back(pj);
                continue;
            }
            const double a = label_accuracy(t.mesh, Labels{r.labels, source.labels.names}, t.labels);
            acc.push_back(a);
            secs.push_back(r.seconds);
            for (const auto& [stage, s] : r.report.seconds()) stage_secs[stage].push_back(s);
            if (!t.humans.empty()) metric_mean.add(metrics[i]);  // none with --defect
            pj["label_accuracy"] = a;
            pj["seconds"] = r.seconds;
            pj["CD"] = metrics[i].cd;
            pj["RI"] = metrics[i].ri;
            if (!t.humans.empty()) {  // the benchmark's own labels scored the same way
                pj["reference_CD"] = reference[i].cd;
                pj["reference_RI"] = reference[i].ri;
            }
            pj["data"] = r.report.data();  // what the method measured (alignment, matching, ...)
            for (const auto& [method, labels] : r.alternatives)  // `auto`: every method it ran
                pj["alternatives"][method] =
                    label_accuracy(t.mesh, Labels{labels, source.labels.names}, t.labels);
            pairs_json.push_back(pj);
        }
        for (size_t i = 0; i < results.size(); ++i)
            if (!models[i + 1].humans.empty()) reference_mean.add(reference[i]);
        row.pairs = static_cast<int>(results.size());
        row.metrics = metric_mean.mean();
        row.reference = reference_mean.mean();
        row.acc_mean = mean(acc);
        row.acc_min = acc.empty() ? 0.0 : *std::min_element(acc.begin(), acc.end());
        row.seconds_median = median(secs);
        for (const auto& [stage, v] : stage_secs) row.stage_median[stage] = median(v);
        total_pairs += row.pairs;
        std::fprintf(stderr, "%-10s %2d pairs  accuracy %.3f (min %.3f)  %.3f s/pair%s\n",
                     category.c_str(), row.pairs, row.acc_mean, row.acc_min, row.seconds_median,
                     row.failed ? ("  " + std::to_string(row.failed) + " FAILED").c_str() : "");
        rows.push_back(std::move(row));
    }

    // Table: one line per category, its reference line, then the means.
    std::set<std::string> stages;
    for (const auto& r : rows)
        for (const auto& [s, v] : r.stage_median) stages.insert(s);
    std::ostringstream tsv;
    tsv << "category\trow\tpairs\tfailed\tacc_mean\tacc_min\tCD\tHD\tRm\tRf\tRI\tGCE\tLCE\tsec_pair";
    for (const auto& s : stages) tsv << "\tsec_" << s;
    tsv << "\n";
    auto line = [&](const std::string& cat, const std::string& kind, int pairs, int failed,
                    double am, double amin, const PartitionMetrics& m, double sec,
                    const std::map<std::string, double>* st) {
        tsv << cat << "\t" << kind << "\t" << pairs << "\t" << failed << "\t"
            << (kind == "reference" ? "" : fmt(am)) << "\t" << (kind == "reference" ? "" : fmt(amin))
            << "\t" << fmt(m.cd) << "\t" << fmt(m.hd) << "\t" << fmt(m.rm) << "\t" << fmt(m.rf)
            << "\t" << fmt(m.ri) << "\t" << fmt(m.gce) << "\t" << fmt(m.lce) << "\t"
            << (kind == "reference" ? "" : fmt(sec, 4));
        for (const auto& s : stages) {
            tsv << "\t";
            if (st && st->count(s)) tsv << fmt(st->at(s), 4);
        }
        tsv << "\n";
    };
    MetricMean mean_m, mean_ref;
    double mean_acc = 0, mean_min = 0, mean_sec = 0;
    for (const auto& r : rows) {
        line(r.category, options.method, r.pairs, r.failed, r.acc_mean, r.acc_min, r.metrics,
             r.seconds_median, &r.stage_median);
        line(r.category, "reference", r.pairs, 0, 0, 0, r.reference, 0, nullptr);
        const double w = 1.0 / static_cast<double>(rows.size());
        mean_m.add(r.metrics);
        mean_ref.add(r.reference);
        mean_acc += w * r.acc_mean;
        mean_min += w * r.acc_min;
        mean_sec += w * r.seconds_median;
    }
    if (!rows.empty()) {
        line("MEAN", options.method, total_pairs, 0, mean_acc, mean_min, mean_m.mean(), mean_sec,
             nullptr);
        line("MEAN", "reference", total_pairs, 0, 0, 0, mean_ref.mean(), 0, nullptr);
    }
    std::cout << tsv.str();
    if (!args.out.empty()) write_text_file_atomic(args.out, tsv.str());
    if (!args.json_out.empty()) {
        nlohmann::json j = {{"method", options.method}, {"options", options_to_json(options)},
                            {"defect", args.defect}, {"defect_source", args.defect_source},
                            {"pairs", pairs_json}};
        write_text_file_atomic(args.json_out, j.dump(1) + "\n");
    }
    return 0;
}

}  // namespace

void add_bench_command(CLI::App& app) {
    auto args = std::make_shared<BenchArgs>();
    CLI::App* cmd = app.add_subcommand(
        "bench", "Run the transfer benchmark over the unpacked Princeton Segmentation Benchmark");
    cmd->add_option("--psb", args->psb, "The unpacked benchmark folder (off/, seg/, labels/)")
        ->required();
    cmd->add_option("--categories", args->categories, "Categories to run (default: all)");
    cmd->add_option("--out", args->out, "Also write the table here (TSV)");
    cmd->add_option("--json", args->json_out, "Write per-pair results here (JSON)");
    cmd->add_option("--limit", args->limit, "At most this many targets per category (0 = all)");
    CLI::Option* defect = cmd->add_option("--defect", args->defect,
                    "Apply this defect to every target before the transfer and score against the "
                    "carried-over labels (" + defect_choices() + "); no Chen et al. metrics then")
        ->check([](const std::string& v) {
            return is_defect_name(v) ? std::string()
                                     : "unknown defect '" + v + "' (known: " + defect_choices() + ")";
        });
    cmd->add_flag("--defect-source", args->defect_source,
                  "Apply the --defect to the source too");
    cmd->add_option("--defect-out", args->defect_out,
                    "Also write each defective mesh here as CATEGORY_ID_DEFECT.obj with its "
                    "ground truth (.seg, one 0-based label per polygon), to look at")
        ->check(CLI::ExistingDirectory)
        ->needs(defect);
    args->options.add_to(*cmd);
    cmd->callback([args] {
        const int code = run_bench(*args);
        if (code != 0) throw CLI::RuntimeError(code);
    });
}

}  // namespace segtransfer::cli
