// Mesh intake from NumPy arrays, mesh and label files.

#include "bindings.h"

#include "segtransfer/core/errors.h"
#include "segtransfer/core/options.h"
#include "segtransfer/mesh/intake.h"
#include "segtransfer/mesh/io.h"

#include <cmath>
#include <cstdint>

namespace py = pybind11;

namespace segtransfer::python {

nlohmann::json to_json(const py::handle& obj) {
    if (obj.is_none()) return nullptr;
    py::module_ json = py::module_::import("json");
    return nlohmann::json::parse(py::str(json.attr("dumps")(obj)).cast<std::string>());
}

py::object from_json(const nlohmann::json& j) {
    py::module_ json = py::module_::import("json");
    return json.attr("loads")(j.dump());
}

std::vector<int> label_vector(const py::handle& obj, int expected, const char* what) {
    py::array_t<long long, py::array::c_style | py::array::forcecast> a;
    try {
        a = py::array_t<long long, py::array::c_style | py::array::forcecast>::ensure(obj);
    } catch (const py::error_already_set&) {
        a = {};
    }
    if (!a || a.ndim() != 1)
        throw InputError(std::string(what) + " must be a 1-D array of integers");
    if (expected >= 0 && a.shape(0) != expected)
        throw InputError(std::string(what) + " has " + std::to_string(a.shape(0)) +
                         " entries, the mesh has " + std::to_string(expected) + " polygons");
    std::vector<int> out(static_cast<size_t>(a.shape(0)));
    const long long* d = a.data();
    for (size_t i = 0; i < out.size(); ++i) {
        if (d[i] < kUnassigned || d[i] > INT32_MAX)
            throw InputError(std::string(what) + "[" + std::to_string(i) + "] = " +
                             std::to_string(d[i]) + " is not a label (-1 = none, or 0 to " +
                             std::to_string(INT32_MAX) + ")");
        out[i] = static_cast<int>(d[i]);
    }
    return out;
}

py::list warning_list(const Report& report) {
    py::list out;
    for (const Warning& w : report.warnings()) {
        py::dict d;
        d["code"] = w.code;
        d["message"] = w.message;
        d["where"] = w.where;
        d["skipped"] = w.skipped;
        out.append(d);
    }
    return out;
}

py::array_t<int> label_array(const std::vector<int>& v) {
    py::array_t<int> a(static_cast<py::ssize_t>(v.size()));
    std::copy(v.begin(), v.end(), a.mutable_data());
    return a;
}

namespace {

PolygonSoup soup_from_arrays(const py::handle& positions, const py::handle& indices,
                             const py::handle& sizes) {
    auto pos = py::array_t<double, py::array::c_style | py::array::forcecast>::ensure(positions);
    if (!pos || pos.ndim() != 2 || (pos.shape(0) > 0 && pos.shape(1) != 3))
        throw InputError("positions must be an N x 3 array of numbers");
    auto idx = py::array_t<long long, py::array::c_style | py::array::forcecast>::ensure(indices);
    auto siz = py::array_t<long long, py::array::c_style | py::array::forcecast>::ensure(sizes);
    if (!idx || idx.ndim() != 1) throw InputError("indices must be a 1-D array of integers");
    if (!siz || siz.ndim() != 1) throw InputError("sizes must be a 1-D array of integers");
    PolygonSoup soup;
    soup.positions.resize(static_cast<size_t>(pos.shape(0)));
    const double* p = pos.data();
    for (size_t i = 0; i < soup.positions.size(); ++i)
        soup.positions[i] = Vec3(p[3 * i], p[3 * i + 1], p[3 * i + 2]);
    long long total = 0;
    soup.sizes.resize(static_cast<size_t>(siz.shape(0)));
    for (size_t i = 0; i < soup.sizes.size(); ++i) {
        const long long s = siz.data()[i];
        if (s < 0 || s > 1000000)
            throw InputError("face " + std::to_string(i) + " has an invalid size " + std::to_string(s));
        soup.sizes[i] = static_cast<int>(s);
        total += s;
    }
    if (total != idx.shape(0))
        throw InputError("sizes add up to " + std::to_string(total) + " corners but indices has " +
                         std::to_string(idx.shape(0)));
    soup.indices.resize(static_cast<size_t>(idx.shape(0)));
    for (size_t i = 0; i < soup.indices.size(); ++i) {
        const long long v = idx.data()[i];
        soup.indices[i] = (v < 0 || v > 2000000000) ? -1 : static_cast<int>(v);
    }
    return soup;
}

IntakeOptions intake_options(const py::handle& options) {
    IntakeOptions o;
    apply_options(o, to_json(options), "intake");
    return o;
}

py::dict stats_dict(const Mesh& mesh) {
    const MeshStats& s = mesh.stats;
    py::dict d;
    d["vertices"] = mesh.vertex_count();
    d["polygons"] = mesh.polygon_count;
    d["triangles"] = mesh.triangle_count();
    d["components"] = s.components;
    d["boundary_loops"] = s.boundary_loops;
    d["boundary_edges"] = s.boundary_edges;
    d["genus"] = s.genus;
    d["euler"] = s.euler;
    d["isolated_vertices"] = s.isolated_vertices;
    d["closed"] = s.closed;
    d["manifold"] = s.manifold;
    d["triangle_input"] = s.is_triangle_input;
    return d;
}

}  // namespace

void bind_mesh(py::module_& m) {
    py::class_<Mesh>(m, "_CoreMesh", "The plain mesh data (base of Mesh).")
        .def_property_readonly("vertex_count", &Mesh::vertex_count)
        .def_property_readonly("triangle_count", &Mesh::triangle_count)
        .def_property_readonly("polygon_count", [](const Mesh& mesh) { return mesh.polygon_count; })
        .def_property_readonly("stats", &stats_dict)
        .def_property_readonly("positions",
                               [](const Mesh& mesh) {
                                   py::array_t<double> a({mesh.vertex_count(), 3});
                                   double* d = a.mutable_data();
                                   for (int i = 0; i < mesh.vertex_count(); ++i)
                                       for (int k = 0; k < 3; ++k) d[3 * i + k] = mesh.positions[i][k];
                                   return a;
                               })
        .def_property_readonly("triangles",
                               [](const Mesh& mesh) {
                                   py::array_t<int> a({mesh.triangle_count(), 3});
                                   int* d = a.mutable_data();
                                   for (int i = 0; i < mesh.triangle_count(); ++i)
                                       for (int k = 0; k < 3; ++k) d[3 * i + k] = mesh.triangles[i][k];
                                   return a;
                               })
        .def_property_readonly("triangle_polygon",
                               [](const Mesh& mesh) { return label_array(mesh.triangle_polygon); })
        .def("__repr__", [](const Mesh& mesh) {
            return "<segtransfer.Mesh " + std::to_string(mesh.vertex_count()) + " vertices, " +
                   std::to_string(mesh.polygon_count) + " polygons>";
        });
    py::class_<IntakeMesh, Mesh>(m, "Mesh", "A validated, triangulated mesh (intake from polygons).")
        .def(py::init([](const py::handle& positions, const py::handle& indices,
                         const py::handle& sizes, const py::handle& options) {
                 PolygonSoup soup = soup_from_arrays(positions, indices, sizes);
                 const IntakeOptions o = intake_options(options);
                 Report report;
                 py::gil_scoped_release release;
                 Mesh mesh = intake_polygons(soup, o, report);
                 return IntakeMesh(std::move(mesh), std::move(report));
             }),
             py::arg("positions"), py::arg("indices"), py::arg("sizes"),
             py::arg("options") = py::none(),
             "positions: N x 3 floats; indices: flat polygon corners; sizes: corners per polygon.")
        .def_property_readonly(
            "warnings", [](const IntakeMesh& mesh) { return warning_list(mesh.intake); },
            "Intake warnings (open_mesh, several_components, ...): dicts with code, message, "
            "where, skipped; transfer() puts them into the report of this mesh too.");

    m.def(
        "read_mesh",
        [](const std::string& path, const py::handle& options) {
            const IntakeOptions o = intake_options(options);
            py::gil_scoped_release release;
            const PolygonSoup soup = read_mesh_file(path);
            Report report;
            try {
                Mesh mesh = intake_polygons(soup, o, report);
                return IntakeMesh(std::move(mesh), std::move(report));
            } catch (const InputError& e) {
                throw InputError(path + ": " + e.what());
            }
        },
        py::arg("path"), py::arg("options") = py::none(), "Reads and validates OFF / OBJ / PLY.");
    m.def(
        "read_labels",
        [](const std::string& path, int polygon_count) {
            Labels l;
            {
                py::gil_scoped_release release;
                l = read_labels_file(path, polygon_count);
            }
            return py::make_tuple(label_array(l.ids), l.names);
        },
        py::arg("path"), py::arg("polygon_count"),
        "Reads .seg or _labels.txt: (labels per polygon as int32, part names or []).");
    m.def(
        "write_labels",
        [](const std::string& path, const py::handle& labels, const std::vector<std::string>& names) {
            Labels l{label_vector(labels, -1, "labels"), names};
            py::gil_scoped_release release;
            const bool seg = path.size() >= 4 && path.compare(path.size() - 4, 4, ".seg") == 0;
            if (seg)
                write_seg(path, l.ids);
            else
                write_labels_txt(path, l);
        },
        py::arg("path"), py::arg("labels"), py::arg("names") = std::vector<std::string>{},
        "Writes .seg (by extension) or _labels.txt (needs names).");
}

}  // namespace segtransfer::python
