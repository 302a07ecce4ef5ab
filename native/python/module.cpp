// The compiled module segtransfer._native: exceptions, then one bind_<stage> per stage.

#include "bindings.h"

#include "segtransfer/core/errors.h"

namespace py = pybind11;

PYBIND11_MODULE(_native, m) {
    m.doc() = "segtransfer native core (use the `segtransfer` package, not this module)";
    segtransfer::python::bind_errors(m);
    segtransfer::python::bind_mesh(m);
    segtransfer::python::bind_transfer(m);
    segtransfer::python::bind_eval(m);
    segtransfer::python::bind_correspond(m);
}
