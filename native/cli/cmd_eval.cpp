// `segtransfer eval`: scores a candidate segmentation of a mesh against human ones with the
// Chen et al. 2009 metrics (averaged over the ground-truth files) and, with --labels, the
// label accuracy by part name. Prints a table, or one JSON object with --json.

#include "commands.h"

#include "segtransfer/core/errors.h"
#include "segtransfer/core/report.h"
#include "segtransfer/eval/metrics.h"
#include "segtransfer/mesh/intake.h"
#include "segtransfer/mesh/io.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

namespace segtransfer::cli {

namespace {

struct EvalArgs {
    std::string mesh;
    std::string candidate;
    std::vector<std::string> truths;
    std::string labels;
    bool json = false;
};

// Any error while reading names the file it came from.
template <class F>
auto with_path(const std::string& path, F&& read) {
    try {
        return read();
    } catch (const InputError& e) {
        const std::string what = e.what();
        if (what.find(path) != std::string::npos) throw;
        throw InputError(path + ": " + what);
    }
}

// nlohmann writes a NaN double as null, which is what an undefined CD should be.
nlohmann::json metrics_json(const PartitionMetrics& m) {
    return {{"CD", m.cd},   {"HD", m.hd},   {"Rm", m.rm},  {"Rf", m.rf},
            {"RI", m.ri},   {"GCE", m.gce}, {"LCE", m.lce}};
}

std::string format_value(double v) {
    if (std::isnan(v)) return "undefined";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6f", v);
    return buf;
}

void run_eval(const EvalArgs& args) {
    Report report;
    const Mesh mesh = with_path(args.mesh, [&] {
        return intake_polygons(read_mesh_file(args.mesh), IntakeOptions{}, report);
    });
    const Labels candidate = with_path(args.candidate, [&] {
        Labels l = read_labels_file(args.candidate, mesh.polygon_count);
        validate_labels(mesh, l);
        return l;
    });
    std::vector<std::vector<int>> truths;
    for (const auto& path : args.truths) {
        truths.push_back(with_path(path, [&] {
            const Labels l = read_labels_file(path, mesh.polygon_count);
            validate_labels(mesh, l);
            return triangle_labels_from_polygons(mesh, l.ids);
        }));
    }

    const PartitionMetrics m =
        evaluate_partition_mean(mesh, triangle_labels_from_polygons(mesh, candidate.ids), truths);
    nlohmann::json out = metrics_json(m);

    bool have_accuracy = false;
    double accuracy = 0;
    if (!args.labels.empty()) {
        if (!candidate.has_names())
            throw InputError(args.candidate +
                             ": --labels needs a _labels.txt candidate (part names) to compare");
        const Labels truth_labels = with_path(args.labels, [&] {
            Labels l = read_labels_file(args.labels, mesh.polygon_count);
            if (!l.has_names()) throw InputError("--labels needs a _labels.txt file (part names)");
            validate_labels(mesh, l);
            return l;
        });
        accuracy = with_path(args.labels,
                             [&] { return label_accuracy(mesh, candidate, truth_labels); });
        have_accuracy = true;
        out["label_accuracy"] = accuracy;
    }

    if (args.json) {
        std::cout << out.dump() << "\n";
        return;
    }
    std::cout << "mesh       " << args.mesh << " (" << mesh.triangle_count() << " triangles)\n"
              << "candidate  " << args.candidate << "\n"
              << "truths     " << truths.size() << " file(s), metrics averaged over them\n\n";
    const struct {
        const char* name;
        const char* key;
        double value;
    } rows[] = {{"Cut Discrepancy", "CD", m.cd},      {"Hamming distance", "HD", m.hd},
                {"  missing rate", "Rm", m.rm},       {"  false alarm rate", "Rf", m.rf},
                {"Rand Index error", "RI", m.ri},     {"Global Consistency Error", "GCE", m.gce},
                {"Local Consistency Error", "LCE", m.lce}};
    for (const auto& r : rows) {
        std::printf("%-26s %-4s %s\n", r.name, r.key, format_value(r.value).c_str());
    }
    if (have_accuracy)
        std::printf("%-26s %-4s %s\n", "Label accuracy", "", format_value(accuracy).c_str());
    std::cout << "(all but label accuracy are errors: lower is better)\n";
    std::cout.flush();
}

}  // namespace

void add_eval_command(CLI::App& app) {
    auto args = std::make_shared<EvalArgs>();
    CLI::App* cmd = app.add_subcommand(
        "eval", "Score a segmentation against ground truths (Chen et al. 2009 metrics)");
    cmd->add_option("MESH", args->mesh, "Mesh (OFF, OBJ or PLY)")->required();
    cmd->add_option("CANDIDATE", args->candidate, "Candidate segmentation (.seg or _labels.txt)")
        ->required();
    cmd->add_option("GT", args->truths, "Ground-truth segmentations (.seg), one or more")
        ->required();
    cmd->add_option("--labels", args->labels,
                    "Ground-truth part labels (_labels.txt): adds label accuracy for a "
                    "_labels.txt candidate");
    cmd->add_flag("--json", args->json,
                  "Print one JSON object: CD, HD, Rm, Rf, RI, GCE, LCE (+ label_accuracy)");
    cmd->callback([args] { run_eval(*args); });
}

}  // namespace segtransfer::cli
