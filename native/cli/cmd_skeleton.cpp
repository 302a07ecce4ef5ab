// `segtransfer skeleton MESH --out FILE.json [--obj FILE.obj] [--picture FILE.png]`: the MSP
// curve skeleton of one mesh as JSON (and OBJ polylines, and a picture drawn by
// tools/render_skeleton.py when Python and matplotlib are there). Also the stage options and
// picture helpers `segtransfer match` shares (declared again in cmd_match.cpp).

#include "commands.h"
#include "common.h"

#include "segtransfer/core/errors.h"
#include "segtransfer/core/options.h"
#include "segtransfer/correspond/correspond.h"
#include "segtransfer/mesh/io.h"
#include "segtransfer/skeleton/skeleton.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <unistd.h>

namespace segtransfer::cli {

namespace {

// A temporary OFF copy of the (intake-cleaned) mesh for the picture's translucent backdrop;
// removed when it goes out of scope.
struct BackdropFile {
    std::filesystem::path path;
    BackdropFile(const Mesh& mesh, const std::string& png_path, int index) {
        PolygonSoup soup;
        soup.positions = mesh.positions;
        for (const auto& t : mesh.triangles) soup.indices.insert(soup.indices.end(), t.begin(), t.end());
        soup.sizes.assign(mesh.triangles.size(), 3);
        path = std::filesystem::temp_directory_path() /
               ("segtransfer_backdrop_" + std::to_string(::getpid()) + "_" + std::to_string(index) + "_" +
                std::filesystem::path(png_path).stem().string() + ".off");
        write_mesh_file(path.string(), soup);
    }
    ~BackdropFile() {
        std::error_code ec;
        std::filesystem::remove(path, ec);
    }
    BackdropFile(const BackdropFile&) = delete;
    BackdropFile& operator=(const BackdropFile&) = delete;
};

}  // namespace

//! Runs tools/render_skeleton.py on a JSON file written by `skeleton` or `match`, with the
//! meshes (one, or source and target) drawn translucent behind the skeletons; prints why when
//! it cannot (no python3, no matplotlib) and returns false.
bool render_picture(const std::string& json_path, const std::string& png_path,
                    const std::vector<const Mesh*>& meshes) {
    namespace fs = std::filesystem;
    std::vector<fs::path> candidates;
    if (const char* env = std::getenv("SEGTRANSFER_TOOLS")) candidates.emplace_back(env);
    candidates.emplace_back(fs::current_path() / "tools");
    // The source tree above the build folder the program runs from (build/<dir>/bin/segtransfer).
    std::error_code ec;
    fs::path up = fs::read_symlink("/proc/self/exe", ec).parent_path();
    for (int i = 0; i < 5 && !ec && !up.empty(); ++i, up = up.parent_path())
        candidates.emplace_back(up / "tools");
    fs::path script;
    for (const auto& c : candidates)
        if (fs::exists(c / "render_skeleton.py")) {
            script = c / "render_skeleton.py";
            break;
        }
    if (script.empty()) {
        std::cerr << "segtransfer: no picture: tools/render_skeleton.py not found (set "
                     "SEGTRANSFER_TOOLS to the tools folder)\n";
        return false;
    }
    auto quote = [](const std::string& s) {
        std::string q = "'";
        for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
        return q + "'";
    };
    // The project's .venv (tools/setup.sh installs matplotlib there) beside the tools folder
    // first; then the first python3 on PATH, which may lack matplotlib; then the system one.
    std::vector<std::string> pythons;
    const fs::path venv_python = script.parent_path().parent_path() / ".venv" / "bin" / "python";
    if (fs::exists(venv_python, ec)) pythons.push_back(quote(venv_python.string()));
    pythons.push_back("python3");
    pythons.push_back("/usr/bin/python3");
    std::vector<std::unique_ptr<BackdropFile>> backdrops;
    std::string mesh_args;
    try {
        for (const Mesh* m : meshes) {
            backdrops.push_back(std::make_unique<BackdropFile>(*m, png_path, static_cast<int>(backdrops.size())));
            mesh_args += " --mesh " + quote(backdrops.back()->path.string());
        }
    } catch (const std::exception& e) {  // the picture is drawn without the mesh then
        std::cerr << "segtransfer: picture without the mesh: " << e.what() << "\n";
        backdrops.clear();
        mesh_args.clear();
    }
    int rc = -1;
    for (const std::string& python : pythons) {
        const std::string cmd = python + " " + quote(script.string()) + " " + quote(json_path) +
                                " " + quote(png_path) + mesh_args + " 2>/dev/null";
        rc = std::system(cmd.c_str());
        if (rc == 0) break;
    }
    if (rc != 0) {
        std::cerr << "segtransfer: no picture: " << script.string()
                  << " failed (python3 with matplotlib is needed; exit " << rc << ")\n";
        return false;
    }
    return true;
}

//! Mesh -> analysis -> skeleton, errors naming the file.
Skeletonised skeletonise(const std::string& path, const TransferOptions& o,
                         const Progress& progress, Report& report) {
    Skeletonised s;
    s.mesh = load_mesh(path, o.intake, report);
    SurfaceSkeleton analysed = analyse_and_extract(s.mesh, o.analysis, o.skeleton, progress, report);
    s.functions = std::move(analysed.functions);
    s.skeleton = std::move(analysed.skeleton);
    return s;
}

namespace {

struct SkeletonArgs {
    std::string mesh;
    std::string out;
    std::string obj;
    std::string picture;
    std::string preset;
    std::vector<std::string> sets;
};

void run_skeleton(const SkeletonArgs& a) {
    const TransferOptions o = resolve_options(a.preset, a.sets, "", -1);
    Report report;
    const Progress progress(terminal_progress("skeleton"), nullptr);
    const Skeletonised s = skeletonise(a.mesh, o, progress, report);
    nlohmann::json j = skeleton_to_json(s.skeleton);
    j["report"] = report.to_json();
    write_text_file_atomic(a.out, j.dump(1) + "\n");
    if (!a.obj.empty()) write_skeleton_obj(a.obj, s.skeleton);
    if (!a.picture.empty()) render_picture(a.out, a.picture, {&s.mesh});
    int junctions = 0, terminals = 0;
    for (int n = 0; n < s.skeleton.node_count(); ++n)
        junctions += s.skeleton.is_junction(n), terminals += s.skeleton.is_terminal(n);
    std::printf("%s: %d nodes, %zu links, %d junctions, %d terminals, %d loops -> %s\n",
                a.mesh.c_str(), s.skeleton.node_count(), s.skeleton.links.size(), junctions,
                terminals, s.skeleton.loop_count(), a.out.c_str());
}

}  // namespace

void add_skeleton_command(CLI::App& app) {
    auto args = std::make_shared<SkeletonArgs>();
    CLI::App* cmd = app.add_subcommand("skeleton", "Extract the MSP curve skeleton of a mesh");
    cmd->add_option("MESH", args->mesh, "Mesh (OFF, OBJ or PLY)")->required();
    cmd->add_option("--out", args->out,
                    "Skeleton JSON: nodes (position, radius, owned vertices), links, report")
        ->required();
    cmd->add_option("--obj", args->obj, "Also write the skeleton as OBJ polylines");
    cmd->add_option("--picture", args->picture,
                    "Also draw it to a PNG (python3 + matplotlib, tools/render_skeleton.py)");
    cmd->add_option("--preset", args->preset, "Preset name or JSON file (analysis, skeleton keys)");
    cmd->add_option("--set", args->sets,
                    "Override one option, e.g. --set skeleton.node_spacing=0.02 (repeatable)");
    cmd->callback([args] { run_skeleton(*args); });
}

}  // namespace segtransfer::cli
