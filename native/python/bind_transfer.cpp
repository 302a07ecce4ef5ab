// transfer(), options and presets, the cancel token.

#include "bindings.h"

#include "segtransfer/core/errors.h"
#include "segtransfer/mesh/intake.h"
#include "segtransfer/transfer/pipeline.h"

#include <memory>
#include <mutex>

namespace py = pybind11;

namespace segtransfer::python {

void bind_transfer(py::module_& m) {
    py::class_<CancelToken, std::shared_ptr<CancelToken>>(
        m, "CancelToken", "Set from any thread to stop a running transfer between steps.")
        .def(py::init<>())
        .def("cancel", &CancelToken::cancel)
        .def_property_readonly("cancelled", &CancelToken::cancelled);

    m.def("methods", &transfer_methods, "The transfer methods this build knows.");
    m.def("default_options", [] { return from_json(options_to_json(TransferOptions{})); },
          "The default options as a dict (the same as presets/default.json).");
    m.def(
        "resolve_options",
        [](const py::handle& options) { return from_json(options_to_json(options_from_json(to_json(options)))); },
        py::arg("options"), "Checks an options dict and fills in the defaults.");
    m.def("load_preset", [](const std::string& name) { return from_json(load_preset(name)); },
          py::arg("name_or_path"));
    m.def("preset_names", &preset_names);

    m.def(
        "_transfer",
        [](const IntakeMesh& source, const py::handle& source_labels, const std::vector<std::string>& names,
           const std::vector<const IntakeMesh*>& targets, const std::vector<std::string>& target_names,
           const py::handle& options, const py::object& progress,
           std::shared_ptr<CancelToken> cancel) {
            Labels labels{label_vector(source_labels, source.polygon_count, "source_labels"), names};
            const TransferOptions o = options_from_json(to_json(options));
            if (!cancel) cancel = std::make_shared<CancelToken>();
            std::vector<const Mesh*> meshes;
            for (const IntakeMesh* t : targets) {
                if (!t) throw InputError("targets must be segtransfer.Mesh objects, got None");
                meshes.push_back(t);
            }

            // The callback runs on worker threads: take the GIL, and turn a Python exception
            // raised by it into a cancellation that is re-raised once the work has stopped.
            auto callback_error = std::make_shared<py::object>();
            auto mutex = std::make_shared<std::mutex>();
            ProgressCallback cb;
            if (!progress.is_none()) {
                cb = [progress, callback_error, mutex, cancel](double f, const std::string& what) {
                    std::lock_guard<std::mutex> lock(*mutex);
                    py::gil_scoped_acquire gil;
                    if (*callback_error) return;
                    try {
                        progress(f, what);
                    } catch (py::error_already_set& e) {
                        *callback_error = e.value();
                        cancel->cancel();
                    }
                };
            }
            // the source's intake warnings lead the job's report, each target's its own
            Report report = with_intake_warnings(source.intake, Report{});
            std::vector<TargetResult> results;
            {
                py::gil_scoped_release release;
                Progress p(cb, cancel);
                results = transfer_labels(source, labels, meshes, o, p, report);
            }
            for (std::size_t i = 0; i < results.size(); ++i)
                results[i].report = with_intake_warnings(targets[i]->intake, results[i].report);
            if (*callback_error) {
                PyErr_SetObject(PyObject_Type(callback_error->ptr()), callback_error->ptr());
                throw py::error_already_set();
            }
            py::list out;
            for (const auto& r : results) out.append(r.ok ? py::object(label_array(r.labels)) : py::none());
            nlohmann::json j = transfer_report_json(report, results, target_names, labels);
            j["options"] = options_to_json(o);
            return py::make_tuple(out, from_json(j));
        },
        py::arg("source"), py::arg("source_labels"), py::arg("names"), py::arg("targets"),
        py::arg("target_names"), py::arg("options"), py::arg("progress"), py::arg("cancel"));
}

}  // namespace segtransfer::python
