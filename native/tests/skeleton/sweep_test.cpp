// Sweeps for people, not for CI (disabled; run with --gtest_also_run_disabled_tests):
//  - DISABLED_Psb: every model of the categories with extremities in build/psb (or
//    $SEGTRANSFER_PSB): analysis + skeleton, the extremity checks, a table row each; writes the
//    skeleton JSON for tools/skeleton_gallery.py into $SEGTRANSFER_GALLERY_DIR when set.
//  - DISABLED_Shapes: generated shapes over poses, proportions and resolutions 2k-200k.
//  - DISABLED_Timing: per-stage seconds at 5k, 20k, 80k, 200k faces.
#include "skeleton/skeleton_checks.h"

#include "fixtures/shapes.h"
#include "segtransfer/analysis/surface_functions.h"
#include "segtransfer/core/options.h"
#include "segtransfer/mesh/intake.h"
#include "segtransfer/mesh/io.h"
#include "segtransfer/skeleton/skeleton.h"

#include <gtest/gtest.h>

#include <chrono>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

using namespace segtransfer;
namespace fs = std::filesystem;

namespace {

std::string env_or(const char* name, const std::string& fallback) {
    const char* v = std::getenv(name);
    return v && *v ? std::string(v) : fallback;
}

double seconds_of(const Report& r, const std::string& prefix) {
    double s = 0.0;
    for (const auto& [k, v] : r.seconds())
        if (k.rfind(prefix, 0) == 0) s += v;
    return s;
}

void write_json(const std::string& path, const nlohmann::json& j) {
    std::ofstream out(path);
    out << j.dump();
}

// Face-connected pieces of each label; the pieces that matter are the extremity ones.
struct Instances {
    std::vector<int> triangle_instance;
    std::vector<int> instance_label;
    std::vector<double> instance_area;
};

Instances label_instances(const Mesh& m, const MeshTopology& topo, const std::vector<int>& tl) {
    Instances out;
    out.triangle_instance.assign(m.triangle_count(), -1);
    for (int t = 0; t < m.triangle_count(); ++t) {
        if (out.triangle_instance[t] >= 0 || tl[t] < 0) continue;
        const int id = static_cast<int>(out.instance_label.size());
        out.instance_label.push_back(tl[t]);
        out.instance_area.push_back(0.0);
        std::vector<int> stack{t};
        out.triangle_instance[t] = id;
        while (!stack.empty()) {
            const int a = stack.back();
            stack.pop_back();
            out.instance_area[id] += triangle_area(m, a);
            for (int b : topo.triangle_neighbors[a])
                if (b >= 0 && out.triangle_instance[b] < 0 && tl[b] == tl[t]) {
                    out.triangle_instance[b] = id;
                    stack.push_back(b);
                }
        }
    }
    return out;
}

SkeletonOptions skeleton_options() {
    SkeletonOptions o;
    const std::string text = env_or("SEGTRANSFER_SKELETON_OPTIONS", "");
    if (!text.empty()) apply_options(o, nlohmann::json::parse(text), "skeleton");
    return o;
}

AnalysisOptions analysis_options() {
    AnalysisOptions o;
    const std::string text = env_or("SEGTRANSFER_ANALYSIS_OPTIONS", "");
    if (!text.empty()) apply_options(o, nlohmann::json::parse(text), "analysis");
    return o;
}

const std::set<std::string>& extremity_names() {
    static const std::set<std::string> names{"head", "hand", "foot", "tail", "ear", "earhorn",
                                             "antenna", "thumb", "finger1", "finger2", "finger3",
                                             "finger4", "leg", "wing", "handle", "edge"};
    return names;
}

// Categories whose part "leg" is a terminal limb (others' legs end in a foot part).
bool leg_is_extremity(const std::string& category, const Labels& labels) {
    for (const auto& n : labels.names)
        if (n == "foot" || n == "lowerleg") return false;
    return category != "Human" && category != "Armadillo";
}

}  // namespace

TEST(Sweep, DISABLED_Psb) {
    const std::string psb = env_or("SEGTRANSFER_PSB", std::string(SEGTRANSFER_SOURCE_DIR) + "/build/psb");
    if (!fs::exists(psb + "/off")) GTEST_SKIP() << "no benchmark at " << psb;
    const std::string out_dir = env_or("SEGTRANSFER_GALLERY_DIR", "");
    const std::string only = env_or("SEGTRANSFER_CATEGORIES", "");
    const std::vector<std::string> categories{"Human", "FourLeg", "Ant",  "Teddy",   "Armadillo", "Bird",
                                              "Fish",  "Octopus", "Hand", "Plier", "Airplane"};
    std::printf("| category | model | faces | nodes | junctions | terminals | loops | seconds | "
                "extremity pieces without terminal | terminals in torso/body | notes |\n");
    std::printf("|---|---|---|---|---|---|---|---|---|---|---|\n");
    int total_missing = 0, total_torso = 0, models = 0;
    std::map<std::string, std::pair<int, int>> per_category;  // models ok, models
    for (const auto& category : categories) {
        if (!only.empty() && only.find(category) == std::string::npos) continue;
        const std::string dir = psb + "/labels/" + category;
        const std::string only_ids = env_or("SEGTRANSFER_IDS", "");
        if (!fs::exists(dir)) continue;
        std::vector<std::string> ids;
        for (const auto& e : fs::directory_iterator(dir)) {
            const std::string name = e.path().filename().string();
            ids.push_back(name.substr(0, name.find('_')));
        }
        std::sort(ids.begin(), ids.end(), [](const std::string& a, const std::string& b) { return std::stoi(a) < std::stoi(b); });
        for (const auto& id : ids) {
            if (!only_ids.empty() && (" " + only_ids + " ").find(" " + id + " ") == std::string::npos) continue;
            const std::string off = psb + "/off/" + id + ".off";
            Report report;
            const PolygonSoup soup = read_mesh_file(off);
            const Mesh m = intake_polygons(soup, IntakeOptions{}, report);
            const Labels labels = read_labels_file(dir + "/" + id + "_labels.txt", m.polygon_count);
            const auto t0 = std::chrono::steady_clock::now();
            const SurfaceFunctions f = analyse_surface(m, analysis_options(), Progress(), report);
            const Skeleton s = extract_skeleton(m, f, skeleton_options(), Progress(), report);
            const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
            std::vector<int> tl = triangle_labels_from_polygons(m, labels.ids);
            const Instances inst = label_instances(m, f.topology, tl);
            const auto node_inst = test::node_majority_label(s, m, inst.triangle_instance);
            double area = 0.0;
            for (double a : f.vertex_areas) area += a;
            const bool leg_tip = leg_is_extremity(category, labels);
            std::set<int> with_terminal;
            int in_torso = 0;
            std::string notes;
            for (int n = 0; n < s.node_count(); ++n) {
                if (!s.is_terminal(n) || node_inst[n] < 0) continue;
                with_terminal.insert(node_inst[n]);
                const std::string& name = labels.names[inst.instance_label[node_inst[n]]];
                if (name == "torso" || name == "body") ++in_torso, notes += " T:" + name;
            }
            int missing = 0;
            for (size_t i = 0; i < inst.instance_label.size(); ++i) {
                const std::string& name = labels.names[inst.instance_label[i]];
                if (!extremity_names().count(name)) continue;
                if (name == "leg" && !leg_tip) continue;
                if (inst.instance_area[i] < 0.002 * area) continue;  // label speckle
                if (!with_terminal.count(static_cast<int>(i))) ++missing, notes += " M:" + name;
            }
            const auto sum = test::summarise(s);
            if (std::getenv("SEGTRANSFER_SWEEP_STAGES")) {
                char buf[256];
                std::snprintf(buf, sizeof buf, " [msp %.3f steps/v %.0f agd %.3f grad %.3f contract %.3f links %.3f]",
                              report.seconds("analysis.msp"), report.counter("analysis.msp_steps") / m.vertex_count(),
                              report.seconds("analysis.agd"), report.seconds("analysis.msp_gradient"),
                              report.seconds("skeleton.contract"), report.seconds("skeleton.links"));
                notes += buf;
            }
            std::printf("| %s | %s | %d | %d | %d | %d | %d | %.3f | %d | %d |%s\n", category.c_str(),
                        id.c_str(), m.triangle_count(), sum.nodes, sum.junctions, sum.terminals,
                        sum.loops, secs, missing, in_torso, notes.c_str());
            std::fflush(stdout);
            total_missing += missing;
            total_torso += in_torso;
            ++models;
            auto& pc = per_category[category];
            pc.first += (missing == 0 && in_torso == 0);
            ++pc.second;
            if (!out_dir.empty()) {
                fs::create_directories(out_dir);
                nlohmann::json j;
                j["mesh"] = fs::absolute(off).string();
                j["title"] = category + " " + id;
                j["skeleton"] = skeleton_to_json(s);
                std::vector<std::string> node_part;
                for (int n = 0; n < s.node_count(); ++n)
                    node_part.push_back(node_inst[n] >= 0 ? labels.names[inst.instance_label[node_inst[n]]] : "");
                j["node_part"] = node_part;
                j["notes"] = notes;
                write_json(out_dir + "/" + category + "_" + id + ".json", j);
            }
        }
    }
    std::printf("\nmodels %d, extremity pieces without terminal %d, terminals in torso/body %d\n",
                models, total_missing, total_torso);
    for (const auto& [c, v] : per_category) std::printf("%s: %d/%d models pass\n", c.c_str(), v.first, v.second);
}

TEST(Sweep, DISABLED_Shapes) {
    const std::string out_dir = env_or("SEGTRANSFER_GALLERY_DIR", "");
    std::printf("| shape | faces | nodes | junctions | terminals | loops | seconds | extremities without terminal | other terminals | junction/r | junction/r on the axis | inside |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    const std::vector<int> resolutions{2000, 20000, 200000};
    int bad = 0;
    for (auto body : {fixtures::Body::Biped, fixtures::Body::Quadruped})
        for (double pose : {0.0, 0.5, 1.0})
            for (double proportion : {0.0, 1.0})
                for (int faces : resolutions) {
                    if (faces == 200000 && (pose != 0.5 || proportion != 0.0)) continue;
                    fixtures::ShapeParams p;
                    p.body = body;
                    p.pose = pose;
                    p.proportion = proportion;
                    p.seed = 7;
                    p.target_faces = faces;
                    const fixtures::Shape shape = fixtures::make_shape(p);
                    const Mesh m = fixtures::to_mesh(shape);
                    Report report;
                    const auto t0 = std::chrono::steady_clock::now();
                    const SurfaceFunctions f = analyse_surface(m, analysis_options(), Progress(), report);
                    const Skeleton s = extract_skeleton(m, f, skeleton_options(), Progress(), report);
                    const double secs = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
                    const auto c = test::check_against_shape(s, f, m, shape, faces <= 20000);
                    const auto sum = test::summarise(s);
                    char name[128];
                    std::snprintf(name, sizeof name, "%s_pose%.1f_prop%.1f_%dk", fixtures::body_name(body), pose,
                                  proportion, faces / 1000);
                    std::printf("| %s | %d | %d | %d | %d | %d | %.3f | %d | %d | %.2f | %.3f | %.3f |\n", name,
                                m.triangle_count(), sum.nodes, sum.junctions, sum.terminals, sum.loops, secs,
                                c.extremities_without_terminal, c.terminals_not_at_extremity,
                                c.worst_junction_ratio, c.worst_axis_junction_ratio, c.inside_fraction);
                    std::fflush(stdout);
                    bad += c.extremities_without_terminal + c.terminals_not_at_extremity;
                    if (!out_dir.empty()) {
                        fs::create_directories(out_dir);
                        const std::string mesh_path = out_dir + "/" + name + ".off";
                        write_mesh_file(mesh_path, shape.soup);
                        nlohmann::json j;
                        j["mesh"] = fs::absolute(mesh_path).string();
                        j["title"] = name;
                        j["skeleton"] = skeleton_to_json(s);
                        j["notes"] = c.text;
                        write_json(out_dir + "/" + name + ".json", j);
                    }
                }
    std::printf("terminal mismatches: %d\n", bad);
}

TEST(Sweep, DISABLED_Timing) {
    // The stages as analyse_and_extract runs them (the shrink and contraction overlap the
    // gradient, AGD and feature): "wall" is its whole time, "sum" the sum of the stages.
    std::printf("| faces | topology | msp | msp_gradient | agd | feature | shrink | contract | links | sum | wall |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
    for (int faces : {5000, 20000, 80000, 200000}) {
        if (faces > std::atoi(env_or("SEGTRANSFER_MAX_FACES", "200000").c_str())) continue;
        fixtures::ShapeParams p;
        p.target_faces = faces;
        p.pose = 0.5;
        const Mesh m = fixtures::to_mesh(fixtures::make_shape(p));
        Report report;
        const std::clock_t c0 = std::clock();
        const SurfaceSkeleton result =
            analyse_and_extract(m, analysis_options(), skeleton_options(), Progress(), report);
        const Skeleton& s = result.skeleton;
        const std::clock_t c1 = std::clock();
        std::printf("   cpu seconds: %.3f\n", double(c1 - c0) / CLOCKS_PER_SEC);
        std::printf("| %d | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f |\n",
                    m.triangle_count(), report.seconds("analysis.topology"), report.seconds("analysis.msp"),
                    report.seconds("analysis.msp_gradient"), report.seconds("analysis.agd"),
                    report.seconds("analysis.feature"), report.seconds("skeleton.shrink"),
                    report.seconds("skeleton.contract"), report.seconds("skeleton.links"),
                    seconds_of(report, "analysis.") + seconds_of(report, "skeleton."),
                    report.seconds("analysis_and_skeleton"));
        std::printf("   msp steps/vertex %.0f, collapses %.0f, nodes %d\n",
                    report.counter("analysis.msp_steps") / m.vertex_count(),
                    report.counter("skeleton.collapses"), s.node_count());
        std::fflush(stdout);
    }
}
