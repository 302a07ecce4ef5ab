#pragma once
// Declarations shared by the binding files; pybind11 glue only, no logic.

#include "segtransfer/core/mesh.h"
#include "segtransfer/core/report.h"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <nlohmann/json.hpp>

#include <vector>

namespace segtransfer::python {

//! The Python `Mesh`: a validated mesh plus its intake report, so intake warnings (open_mesh,
//! several_components, ...) are `Mesh.warnings` and reach the transfer's report of that mesh.
//! Bound as a subclass of the plain Mesh, so every function taking a `const Mesh&` takes it.
struct IntakeMesh : Mesh {
    IntakeMesh(Mesh mesh, Report report) : Mesh(std::move(mesh)), intake(std::move(report)) {}
    Report intake;
};

void bind_errors(pybind11::module_& m);
void bind_mesh(pybind11::module_& m);
void bind_transfer(pybind11::module_& m);
void bind_eval(pybind11::module_& m);
void bind_correspond(pybind11::module_& m);

//! A Python dict/list/number/str/None -> JSON and back (through the json module's text).
nlohmann::json to_json(const pybind11::handle& obj);
pybind11::object from_json(const nlohmann::json& j);

//! A 1-D int32 copy of a Python sequence / array of labels of the expected length: every value
//! -1 (unassigned) or 0 to INT32_MAX, the same bound as the .seg reader.
std::vector<int> label_vector(const pybind11::handle& obj, int expected, const char* what);
pybind11::array_t<int> label_array(const std::vector<int>& v);

//! Warnings as a list of {"code", "message", "where", "skipped"} dicts (the report's form).
pybind11::list warning_list(const Report& report);

}  // namespace segtransfer::python
