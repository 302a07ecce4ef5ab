// segtransfer.Error and its subclasses; InputError is also a ValueError, IoError an OSError.

#include "bindings.h"

#include "segtransfer/core/errors.h"

#include <new>

namespace py = pybind11;

namespace segtransfer::python {

namespace {
PyObject* g_error = nullptr;
PyObject* g_input = nullptr;
PyObject* g_io = nullptr;
PyObject* g_cancelled = nullptr;
PyObject* g_internal = nullptr;

PyObject* make(py::module_& m, const char* name, PyObject* bases) {
    const std::string full = std::string("segtransfer.") + name;
    PyObject* cls = PyErr_NewException(full.c_str(), bases, nullptr);
    m.add_object(name, py::handle(cls));
    return cls;
}
}  // namespace

void bind_errors(py::module_& m) {
    g_error = make(m, "Error", PyExc_Exception);
    py::tuple input_bases = py::make_tuple(py::handle(g_error), py::handle(PyExc_ValueError));
    g_input = make(m, "InputError", input_bases.ptr());
    py::tuple io_bases = py::make_tuple(py::handle(g_error), py::handle(PyExc_OSError));
    g_io = make(m, "IoError", io_bases.ptr());
    g_cancelled = make(m, "CancelledError", g_error);
    g_internal = make(m, "InternalError", g_error);
    py::register_exception_translator([](std::exception_ptr p) {
        try {
            if (p) std::rethrow_exception(p);
        } catch (const InputError& e) {
            PyErr_SetString(g_input, e.what());
        } catch (const IoError& e) {
            PyErr_SetString(g_io, e.what());
        } catch (const CancelledError& e) {
            PyErr_SetString(g_cancelled, e.what());
        } catch (const InternalError& e) {
            PyErr_SetString(g_internal, e.what());
        } catch (const Error& e) {
            PyErr_SetString(g_error, e.what());
        }
    });
}

}  // namespace segtransfer::python
