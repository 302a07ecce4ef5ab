// segtransfer_cgal_skeleton: CGAL's mean-curvature-flow skeleton (Tagliasacchi et al. 2012,
// CGAL::extract_mean_curvature_flow_skeleton, default parameters) on one mesh, timed, written as
// JSON for tools/cgal_compare.py. Standalone on purpose (CGAL + Eigen only): it is the reference
// we measure our skeleton against, not part of the pipeline.
//
//   segtransfer_cgal_skeleton MESH.off --out FILE.json [--repeat N]
//
// The mesh is read as a polygon soup and built vertex by vertex, so skeleton vertex indices are
// the file's 0-based order. Input CGAL cannot take (not triangles, borders, non-manifold, several
// components) is rejected with a sentence saying what is wrong and exit code 2; I/O errors exit 1.
#include <CGAL/Simple_cartesian.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/extract_mean_curvature_flow_skeleton.h>
#include <CGAL/IO/OFF.h>
#include <CGAL/boost/graph/helpers.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <exception>
#include <filesystem>
#include <fstream>
#include <numeric>
#include <sstream>
#include <string>
#include <vector>

namespace {

// The kernel of CGAL's own skeletonization example.
using Kernel = CGAL::Simple_cartesian<double>;
using Point = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point>;
using Skeletonization = CGAL::Mean_curvature_flow_skeletonization<Mesh>;
using Skeleton = Skeletonization::Skeleton;

struct InputError {
    std::string what;
};
struct IoError {
    std::string what;
};

[[noreturn]] void input_fail(const std::string& path, const std::string& why) {
    throw InputError{path + ": " + why};
}

struct Soup {
    std::vector<Point> points;
    std::vector<std::vector<std::size_t>> faces;
};

Soup read_soup(const std::string& path) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (!fs::exists(path, ec)) throw IoError{path + ": no such file"};
    if (fs::is_directory(path, ec)) throw IoError{path + ": is a directory, not a mesh file"};
    std::ifstream in(path);
    if (!in) throw IoError{path + ": cannot open for reading"};
    std::string ext = fs::path(path).extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (ext != ".off") throw IoError{path + ": only OFF meshes are read (got '" + ext + "')"};
    Soup soup;
    if (!CGAL::IO::read_OFF(in, soup.points, soup.faces))
        throw IoError{path + ": not a readable OFF file (bad header or counts, a number that "
                             "does not parse, a face index out of range, or the file ends early)"};
    return soup;
}

// Everything Mean_curvature_flow_skeletonization's precondition asks for ("a triangulated surface
// mesh without borders and with exactly one connected component"), checked with a reason.
Mesh build_mesh(const std::string& path, const Soup& soup, int& degenerate_faces) {
    const std::size_t nv = soup.points.size();
    if (nv == 0 || soup.faces.empty()) input_fail(path, "the mesh is empty (no vertices or no faces)");
    for (std::size_t v = 0; v < nv; ++v) {
        const Point& p = soup.points[v];
        if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z()))
            input_fail(path, "vertex " + std::to_string(v) + " has a non-finite coordinate");
    }
    std::vector<int> faces_at(nv, 0);
    for (std::size_t f = 0; f < soup.faces.size(); ++f) {
        const auto& face = soup.faces[f];
        if (face.size() != 3)
            input_fail(path, "face " + std::to_string(f) + " has " + std::to_string(face.size()) +
                                 " vertices; CGAL's skeletonization needs a triangle mesh "
                                 "(triangulate it first)");
        for (std::size_t v : face)
            if (v >= nv)
                input_fail(path, "face " + std::to_string(f) + " uses vertex " + std::to_string(v) +
                                     " but the file has " + std::to_string(nv) + " vertices");
        if (face[0] == face[1] || face[1] == face[2] || face[0] == face[2])
            input_fail(path, "face " + std::to_string(f) + " uses the same vertex twice");
        for (std::size_t v : face) ++faces_at[v];
    }
    for (std::size_t v = 0; v < nv; ++v)
        if (faces_at[v] == 0)
            input_fail(path, "vertex " + std::to_string(v) +
                                 " is used by no face (isolated vertices are not a surface)");

    Mesh mesh;
    mesh.reserve(nv, 3 * soup.faces.size() / 2, soup.faces.size());
    std::vector<Mesh::Vertex_index> vertex(nv);
    for (std::size_t v = 0; v < nv; ++v) vertex[v] = mesh.add_vertex(soup.points[v]);
    degenerate_faces = 0;
    for (std::size_t f = 0; f < soup.faces.size(); ++f) {
        const auto& face = soup.faces[f];
        if (mesh.add_face(vertex[face[0]], vertex[face[1]], vertex[face[2]]) == Mesh::null_face())
            input_fail(path, "face " + std::to_string(f) + " (" + std::to_string(face[0]) + " " +
                                 std::to_string(face[1]) + " " + std::to_string(face[2]) +
                                 ") cannot be joined: an edge of it already has two faces or the "
                                 "same direction in a neighbour, or a vertex of it would join two fans "
                                 "(non-manifold edge or vertex, or faces not consistently oriented)");
        if (CGAL::collinear(soup.points[face[0]], soup.points[face[1]], soup.points[face[2]]))
            ++degenerate_faces;
    }
    std::size_t border = 0;
    for (auto h : mesh.halfedges())
        if (mesh.is_border(h)) ++border;
    if (border > 0)
        input_fail(path, "the mesh has " + std::to_string(border) +
                             " border edges (holes or an open surface); CGAL's skeletonization "
                             "needs a closed mesh");
    // A vertex joining two fans of faces (non-manifold vertex) is accepted by add_face but its
    // halfedge ring then misses faces: compare the ring with the soup's count.
    for (auto v : mesh.vertices()) {
        int ring = 0;
        for (auto h : CGAL::halfedges_around_target(mesh.halfedge(v), mesh)) {
            (void)h;
            ++ring;
        }
        if (ring != faces_at[v.idx()])
            input_fail(path, "vertex " + std::to_string(v.idx()) +
                                 " is non-manifold (its faces form more than one fan)");
    }
    // Connected components over the faces' vertices (union-find).
    std::vector<std::size_t> parent(nv);
    std::iota(parent.begin(), parent.end(), std::size_t{0});
    auto find = [&](std::size_t a) {
        while (parent[a] != a) a = parent[a] = parent[parent[a]];
        return a;
    };
    for (const auto& face : soup.faces) {
        parent[find(face[1])] = find(face[0]);
        parent[find(face[2])] = find(face[0]);
    }
    std::size_t components = 0;
    for (std::size_t v = 0; v < nv; ++v) components += find(v) == v;
    if (components != 1)
        input_fail(path, "the mesh has " + std::to_string(components) +
                             " connected components; CGAL's skeletonization needs exactly one");
    if (!CGAL::is_valid_polygon_mesh(mesh)) input_fail(path, "the halfedge structure is not valid");
    return mesh;
}

struct SkeletonStats {
    std::size_t nodes = 0, edges = 0, terminals = 0, junctions = 0, components = 0;
    long loops = 0;
};

SkeletonStats skeleton_stats(const Skeleton& s) {
    SkeletonStats out;
    out.nodes = boost::num_vertices(s);
    out.edges = boost::num_edges(s);
    std::vector<std::size_t> parent(out.nodes);
    std::iota(parent.begin(), parent.end(), std::size_t{0});
    auto find = [&](std::size_t a) {
        while (parent[a] != a) a = parent[a] = parent[parent[a]];
        return a;
    };
    for (auto e : CGAL::make_range(boost::edges(s)))
        parent[find(boost::source(e, s))] = find(boost::target(e, s));
    for (std::size_t n = 0; n < out.nodes; ++n) {
        const auto degree = boost::degree(n, s);
        out.terminals += degree == 1;
        out.junctions += degree >= 3;
        out.components += find(n) == n;
    }
    out.loops = static_cast<long>(out.edges) - static_cast<long>(out.nodes) +
                static_cast<long>(out.components);
    return out;
}

std::string number(double x) {
    if (!std::isfinite(x)) return "null";
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.9g", x);
    return buffer;
}

std::string number_list(const std::vector<double>& xs) {
    std::string out = "[";
    for (std::size_t i = 0; i < xs.size(); ++i) out += (i ? "," : "") + number(xs[i]);
    return out + "]";
}

std::string json_string(const std::string& s) {
    std::string out = "\"";
    for (char c : s) {
        if (c == '"' || c == '\\') out += '\\', out += c;
        else if (static_cast<unsigned char>(c) < 0x20) {
            char buffer[8];
            std::snprintf(buffer, sizeof buffer, "\\u%04x", c);
            out += buffer;
        } else
            out += c;
    }
    return out + "\"";
}

double median(std::vector<double> xs) {
    std::sort(xs.begin(), xs.end());
    const std::size_t n = xs.size();
    return n % 2 ? xs[n / 2] : 0.5 * (xs[n / 2 - 1] + xs[n / 2]);
}

void usage(const char* argv0) {
    std::fprintf(stderr, "usage: %s MESH.off --out FILE.json [--repeat N]\n", argv0);
}

}  // namespace

int main(int argc, char** argv) {
    std::string mesh_path, out_path;
    int repeat = 1;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--out" && i + 1 < argc)
            out_path = argv[++i];
        else if (a == "--repeat" && i + 1 < argc) {
            char* end = nullptr;
            const long r = std::strtol(argv[++i], &end, 10);
            if (*end || r < 1 || r > 1000) {
                std::fprintf(stderr, "error: --repeat wants an integer 1..1000, got '%s'\n", argv[i]);
                return 2;
            }
            repeat = static_cast<int>(r);
        } else if (a == "-h" || a == "--help") {
            usage(argv[0]);
            return 0;
        } else if (!a.empty() && a[0] != '-' && mesh_path.empty())
            mesh_path = a;
        else {
            std::fprintf(stderr, "error: unexpected argument '%s'\n", a.c_str());
            usage(argv[0]);
            return 2;
        }
    }
    if (mesh_path.empty() || out_path.empty()) {
        usage(argv[0]);
        return 2;
    }
    try {
        const auto l0 = std::chrono::steady_clock::now();
        const Soup soup = read_soup(mesh_path);
        int degenerate_faces = 0;
        const Mesh mesh = build_mesh(mesh_path, soup, degenerate_faces);
        const double load_seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - l0).count();

        // The first run's skeleton is written: later runs in the same process draw other numbers
        // from CGAL's default random generator and can give a (slightly) different skeleton,
        // while a first run is the same in every process. Their node/terminal counts are listed.
        std::vector<double> wall, cpu;
        std::vector<double> run_nodes, run_terminals;
        Skeleton skeleton;
        for (int r = 0; r < repeat; ++r) {
            Skeleton s;
            const std::clock_t c0 = std::clock();
            const auto t0 = std::chrono::steady_clock::now();
            CGAL::extract_mean_curvature_flow_skeleton(mesh, s);
            wall.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
            cpu.push_back(static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC);
            const SkeletonStats run = skeleton_stats(s);
            run_nodes.push_back(static_cast<double>(run.nodes));
            run_terminals.push_back(static_cast<double>(run.terminals));
            if (r == 0) skeleton = s;
        }
        const SkeletonStats st = skeleton_stats(skeleton);
        for (auto n : CGAL::make_range(boost::vertices(skeleton))) {
            const Point& p = skeleton[n].point;
            if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z()))
                input_fail(mesh_path, "CGAL returned a skeleton node with a non-finite position "
                                      "(degenerate input?)");
        }
        std::vector<int> owner_count(soup.points.size(), 0);

        std::ostringstream o;
        o << "{\"mesh\":" << json_string(std::filesystem::absolute(mesh_path).string())
          << ",\"method\":\"CGAL::extract_mean_curvature_flow_skeleton\",\"cgal_version\":"
          << json_string(CGAL_VERSION_STR) << ",\"faces\":" << soup.faces.size()
          << ",\"vertices\":" << soup.points.size() << ",\"degenerate_faces\":" << degenerate_faces
          << ",\"load_seconds\":" << number(load_seconds) << ",\"repeat\":" << repeat
          << ",\"seconds\":" << number_list(wall) << ",\"median_seconds\":" << number(median(wall))
          << ",\"cpu_seconds\":" << number_list(cpu) << ",\"median_cpu_seconds\":" << number(median(cpu))
          << ",\"run_node_counts\":" << number_list(run_nodes)
          << ",\"run_terminal_counts\":" << number_list(run_terminals) << ",\"node_count\":" << st.nodes << ",\"edge_count\":" << st.edges
          << ",\"terminals\":" << st.terminals << ",\"junctions\":" << st.junctions
          << ",\"components\":" << st.components << ",\"loops\":" << st.loops << ",\"nodes\":[";
        bool first = true;
        for (auto n : CGAL::make_range(boost::vertices(skeleton))) {
            const Point& p = skeleton[n].point;
            o << (first ? "" : ",") << "{\"position\":[" << number(p.x()) << "," << number(p.y()) << ","
              << number(p.z()) << "],\"degree\":" << boost::degree(n, skeleton) << ",\"vertices\":[";
            first = false;
            bool first_v = true;
            for (auto v : skeleton[n].vertices) {
                o << (first_v ? "" : ",") << v.idx();
                first_v = false;
                if (v.idx() < owner_count.size()) ++owner_count[v.idx()];
            }
            o << "]}";
        }
        o << "],\"edges\":[";
        first = true;
        for (auto e : CGAL::make_range(boost::edges(skeleton))) {
            o << (first ? "" : ",") << "[" << boost::source(e, skeleton) << ","
              << boost::target(e, skeleton) << "]";
            first = false;
        }
        const auto unowned = std::count(owner_count.begin(), owner_count.end(), 0);
        o << "],\"vertices_without_node\":" << unowned << "}\n";

        std::ofstream out(out_path);
        if (!out) throw IoError{out_path + ": cannot open for writing"};
        out << o.str();
        out.close();
        if (!out) throw IoError{out_path + ": write failed"};
        std::printf("%s: %zu faces, %d run(s), median %.3f s wall, %.3f s CPU; %zu nodes, %zu "
                    "terminals, %zu junctions, %ld loops\n",
                    mesh_path.c_str(), soup.faces.size(), repeat, median(wall), median(cpu), st.nodes,
                    st.terminals, st.junctions, st.loops);
        return 0;
    } catch (const IoError& e) {
        std::fprintf(stderr, "error: %s\n", e.what.c_str());
        return 1;
    } catch (const InputError& e) {
        std::fprintf(stderr, "error: %s\n", e.what.c_str());
        return 2;
    } catch (const std::bad_alloc&) {
        std::fprintf(stderr, "error: %s: out of memory\n", mesh_path.c_str());
        return 3;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "error: %s: CGAL failed: %s\n", mesh_path.c_str(), e.what());
        return 3;
    }
}
