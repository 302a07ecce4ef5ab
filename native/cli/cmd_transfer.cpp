// `segtransfer transfer`: reads the source, its labels and the targets, runs the pipeline and
// writes one .seg (and _labels.txt when named) per target. A bad target is reported on stderr
// (file + problem) and gets no output; the others still run; the exit code is then 2.

#include "commands.h"
#include "common.h"

#include "segtransfer/core/errors.h"
#include "segtransfer/mesh/intake.h"
#include "segtransfer/mesh/io.h"

#include <filesystem>
#include <iostream>
#include <memory>

namespace segtransfer::cli {

namespace {

struct TransferArgs {
    std::string source;
    std::string source_labels;
    std::vector<std::string> targets;
    std::string out;
    std::string report;
    OptionArgs options;
};

int run_transfer(const TransferArgs& args) {
    const TransferOptions options = args.options.resolve();
    Report report;
    const Mesh source = load_mesh(args.source, options.intake, report);
    Labels labels = read_labels_file(args.source_labels, source.polygon_count);

    std::vector<Mesh> meshes;
    std::vector<Report> intake_reports;  // per target: open_mesh, ... (into its report below)
    std::vector<std::string> names;
    std::vector<std::string> paths;
    int failures = 0;
    for (const auto& path : args.targets) {
        try {
            Report intake_report;
            meshes.push_back(load_mesh(path, options.intake, intake_report));
            intake_reports.push_back(std::move(intake_report));
            names.push_back(file_stem(path));
            paths.push_back(path);
        } catch (const Error& e) {
            std::cerr << "segtransfer: error: " << e.what() << "\n";
            ++failures;
        }
    }
    std::vector<const Mesh*> targets;
    for (const auto& m : meshes) targets.push_back(&m);

    std::filesystem::create_directories(args.out);
    auto cancel = std::make_shared<CancelToken>();
    Progress progress(terminal_progress("transfer"), cancel);
    auto results = transfer_labels(source, labels, targets, options, progress, report);
    for (size_t i = 0; i < results.size(); ++i)
        results[i].report = with_intake_warnings(intake_reports[i], results[i].report);

    for (size_t i = 0; i < results.size(); ++i) {
        const auto& r = results[i];
        if (!r.ok) {
            std::cerr << "segtransfer: error: " << paths[i] << ": " << r.error << "\n";
            ++failures;
            continue;
        }
        const std::string base = (std::filesystem::path(args.out) / names[i]).string();
        write_seg(base + ".seg", r.labels);
        if (labels.has_names()) write_labels_txt(base + "_labels.txt", Labels{r.labels, labels.names});
    }
    if (!args.report.empty()) {
        nlohmann::json j = transfer_report_json(report, results, names, labels);
        j["source"] = args.source;
        j["options"] = options_to_json(options);
        write_text_file_atomic(args.report, j.dump(2) + "\n");
    }
    return failures ? 2 : 0;
}

}  // namespace

void add_transfer_command(CLI::App& app) {
    auto args = std::make_shared<TransferArgs>();
    CLI::App* cmd = app.add_subcommand(
        "transfer", "Transfer the source's part labels onto every target mesh");
    cmd->add_option("SOURCE_MESH", args->source, "Source mesh (OFF, OBJ or PLY)")->required();
    cmd->add_option("SOURCE_LABELS", args->source_labels, "Source labels (.seg or _labels.txt)")
        ->required();
    cmd->add_option("TARGET_MESH", args->targets, "Target meshes")->required();
    cmd->add_option("--out", args->out, "Output folder for <target stem>.seg / _labels.txt")
        ->required();
    cmd->add_option("--report", args->report, "Write the JSON report here");
    args->options.add_to(*cmd);
    cmd->callback([args] {
        const int code = run_transfer(*args);
        if (code != 0) throw CLI::RuntimeError(code);
    });
}

}  // namespace segtransfer::cli
