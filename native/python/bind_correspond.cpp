// skeleton(), match() and skeleton_correspondence() (the add-on's "show skeletons" overlay).

#include "bindings.h"

#include "segtransfer/core/options.h"
#include "segtransfer/correspond/correspond.h"
#include "segtransfer/correspond/realizations.h"
#include "segtransfer/skeleton/skeleton.h"

namespace py = pybind11;

namespace segtransfer::python {

namespace {

struct StageOptions {
    AnalysisOptions analysis;
    SkeletonOptions skeleton;
    CorrespondOptions correspond;
};

// {"analysis": {...}, "skeleton": {...}, "correspond": {...}}; other top-level keys (a whole
// preset's align, method, ...) are left to the stages that own them.
StageOptions stage_options(const py::handle& options) {
    StageOptions o;
    const nlohmann::json j = to_json(options);
    if (j.is_null()) return o;
    if (!j.is_object()) throw InputError("options must be a dict");
    if (j.contains("analysis")) apply_options(o.analysis, j["analysis"], "analysis");
    if (j.contains("skeleton")) apply_options(o.skeleton, j["skeleton"], "skeleton");
    if (j.contains("correspond")) apply_options(o.correspond, j["correspond"], "correspond");
    return o;
}

SurfaceSkeleton skeletonise(const Mesh& mesh, const StageOptions& o, Report& report) {
    return analyse_and_extract(mesh, o.analysis, o.skeleton, Progress(), report);
}

// The `segtransfer match` result (realizations.h: every draw of both meshes analysed, the
// realizations matched, the one the others agree with most kept) into `m`, as JSON.
nlohmann::json match_json(const Mesh& source, const Mesh& target, const StageOptions& o,
                          MeshesMatch& m) {
    Report report;
    m = match_meshes(source, target, o.analysis, o.skeleton, o.correspond, Progress(), report);
    nlohmann::json j = correspondence_to_json(m.source().skeleton, m.target().skeleton, m.correspondence());
    j["report"] = report.to_json();
    return j;
}

}  // namespace

void bind_correspond(py::module_& m) {
    m.def(
        "skeleton",
        [](const Mesh& mesh, const py::handle& options) {
            const StageOptions o = stage_options(options);
            nlohmann::json j;
            {
                py::gil_scoped_release release;
                Report report;
                const SurfaceSkeleton s = skeletonise(mesh, o, report);
                j = skeleton_to_json(s.skeleton);
                j["report"] = report.to_json();
            }
            return from_json(j);
        },
        py::arg("mesh"), py::arg("options") = py::none(),
        "The MSP curve skeleton as a dict: nodes (position, radius, vertices), links (nodes), "
        "report. options: {'analysis': {...}, 'skeleton': {...}}.");
    m.def(
        "match",
        [](const Mesh& source, const Mesh& target, const py::handle& options) {
            const StageOptions o = stage_options(options);
            nlohmann::json j;
            {
                py::gil_scoped_release release;
                MeshesMatch m;
                j = match_json(source, target, o, m);
            }
            return from_json(j);
        },
        py::arg("source"), py::arg("target"), py::arg("options") = py::none(),
        "Skeleton correspondence as a dict (the `segtransfer match` JSON): source, target, "
        "node_pairs, key_node_pairs, link_pairs, unmatched, costs, tree_nodes_explored, ...");
    m.def(
        "skeleton_correspondence",
        [](const Mesh& source, const Mesh& target, const py::handle& options) {
            const StageOptions o = stage_options(options);
            MeshesMatch m;
            {
                py::gil_scoped_release release;
                match_json(source, target, o, m);
            }
            auto side = [](const Skeleton& k, const std::vector<std::vector<int>>& link_match,
                           py::dict& d, const std::string& prefix) {
                py::list links, match;
                for (size_t l = 0; l < k.links.size(); ++l) {
                    links.append(py::cast(k.links[l].nodes));
                    match.append(link_match[l].empty() ? -1 : link_match[l].front());
                }
                // Lists, not tuples, so the overlay may treat the dict as JSON.
                py::list node_lists;
                for (const auto& n : k.nodes)
                    node_lists.append(py::cast(std::vector<double>{n.position.x(), n.position.y(), n.position.z()}));
                d[(prefix + "_nodes").c_str()] = node_lists;
                d[(prefix + "_links").c_str()] = links;
                d[(prefix + "_link_match").c_str()] = match;
            };
            py::dict d;
            side(m.source().skeleton, m.correspondence().source_link_match, d, "source");
            side(m.target().skeleton, m.correspondence().target_link_match, d, "target");
            return d;
        },
        py::arg("source"), py::arg("target"), py::arg("options") = py::none(),
        "For the add-on's skeleton overlay: source_nodes ([x, y, z] each), source_links (node "
        "index lists), source_link_match (matched target link per source link, -1 = none), and "
        "the same three target_ keys.");
}

}  // namespace segtransfer::python
