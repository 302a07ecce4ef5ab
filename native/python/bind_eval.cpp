// evaluate() and label_accuracy().

#include "bindings.h"

#include "segtransfer/eval/metrics.h"
#include "segtransfer/mesh/intake.h"

namespace py = pybind11;

namespace segtransfer::python {

void bind_eval(py::module_& m) {
    m.def(
        "evaluate",
        [](const Mesh& mesh, const py::handle& candidate, const std::vector<py::object>& truths) {
            const auto cand = label_vector(candidate, mesh.polygon_count, "candidate");
            std::vector<std::vector<int>> gts;
            for (const auto& t : truths) gts.push_back(label_vector(t, mesh.polygon_count, "truth"));
            PartitionMetrics r;
            {
                py::gil_scoped_release release;
                std::vector<std::vector<int>> tri_gts;
                for (const auto& g : gts) tri_gts.push_back(triangle_labels_from_polygons(mesh, g));
                r = evaluate_partition_mean(mesh, triangle_labels_from_polygons(mesh, cand), tri_gts);
            }
            py::dict d;
            d["CD"] = r.cd;
            d["HD"] = r.hd;
            d["Rm"] = r.rm;
            d["Rf"] = r.rf;
            d["RI"] = r.ri;
            d["GCE"] = r.gce;
            d["LCE"] = r.lce;
            return d;
        },
        py::arg("mesh"), py::arg("candidate"), py::arg("truths"),
        "Chen et al. 2009 metrics (errors) of per-polygon candidate segments, averaged over truths.");
    m.def(
        "label_accuracy",
        [](const Mesh& mesh, const py::handle& candidate, const std::vector<std::string>& candidate_names,
           const py::handle& truth, const std::vector<std::string>& truth_names) {
            Labels c{label_vector(candidate, mesh.polygon_count, "candidate"), candidate_names};
            Labels t{label_vector(truth, mesh.polygon_count, "truth"), truth_names};
            py::gil_scoped_release release;
            return label_accuracy(mesh, c, t);
        },
        py::arg("mesh"), py::arg("candidate"), py::arg("candidate_names"), py::arg("truth"),
        py::arg("truth_names"), "Area-weighted share of labelled truth polygons with the same part name.");
}

}  // namespace segtransfer::python
