#pragma once
//! \file common.h
//! What several verbs share: loading a mesh file into a validated Mesh with the file named in
//! errors, resolving options from --preset/--set, and a progress line on a terminal.

#include "segtransfer/analysis/surface_functions.h"
#include "segtransfer/core/mesh.h"
#include "segtransfer/core/progress.h"
#include "segtransfer/skeleton/skeleton.h"
#include "segtransfer/transfer/pipeline.h"

#include <filesystem>

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

namespace segtransfer::cli {

//! Reads and validates a mesh file; any error names the file.
Mesh load_mesh(const std::string& path, const IntakeOptions& options, Report& report);

//! Options from an optional preset, then `--set stage.key=value` overrides (value parsed as
//! JSON, falling back to a string), then the explicit method / jobs when given.
TransferOptions resolve_options(const std::string& preset, const std::vector<std::string>& sets,
                                const std::string& method, int jobs);

//! Adds --preset, --set, --method, --jobs to a subcommand.
struct OptionArgs {
    std::string preset;
    std::vector<std::string> sets;
    std::string method;
    int jobs = -1;
    void add_to(CLI::App& cmd);
    TransferOptions resolve() const { return resolve_options(preset, sets, method, jobs); }
};

//! A progress callback that redraws one line on stderr when stderr is a terminal.
ProgressCallback terminal_progress(const std::string& prefix);

//! The model ids of a category of the unpacked benchmark (from labels/<category>/), ascending.
std::vector<int> psb_category_ids(const std::filesystem::path& psb, const std::string& category);

//! A mesh file read, analysed and skeletonised once (the `skeleton` verb; `match` analyses each
//! mesh on several draws, correspond/realizations.h).
struct Skeletonised {
    Mesh mesh;
    SurfaceFunctions functions;
    Skeleton skeleton;
};
Skeletonised skeletonise(const std::string& path, const TransferOptions& o, const Progress& progress,
                         Report& report);

//! Runs tools/render_skeleton.py on a JSON file written by `skeleton` or `match`, the meshes
//! (one, or source and target) drawn translucent behind; false (with a message on stderr) when
//! Python or matplotlib is missing.
bool render_picture(const std::string& json_path, const std::string& png_path,
                    const std::vector<const Mesh*>& meshes);

//! File name without folders and without the extension (`a/b/12.off` -> `12`).
std::string file_stem(const std::string& path);

}  // namespace segtransfer::cli
