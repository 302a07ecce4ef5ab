#pragma once
// Declarations shared by the binding files; pybind11 glue only, no logic.

#include "segtransfer/core/mesh.h"

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <nlohmann/json.hpp>

#include <vector>

namespace segtransfer::python {

void bind_errors(pybind11::module_& m);
void bind_mesh(pybind11::module_& m);
void bind_transfer(pybind11::module_& m);
void bind_eval(pybind11::module_& m);
void bind_correspond(pybind11::module_& m);

//! A Python dict/list/number/str/None -> JSON and back (through the json module's text).
nlohmann::json to_json(const pybind11::handle& obj);
pybind11::object from_json(const nlohmann::json& j);

//! A 1-D int32 copy of a Python sequence / array of labels of the expected length.
std::vector<int> label_vector(const pybind11::handle& obj, int expected, const char* what);
pybind11::array_t<int> label_array(const std::vector<int>& v);

}  // namespace segtransfer::python
