#include "segtransfer/proxy/proxy.h"

#include "segtransfer/align/nearest.h"
#include "segtransfer/analysis/mesh_topology.h"
#include "segtransfer/core/errors.h"
#include "segtransfer/core/labels.h"
#include "segtransfer/core/union_find.h"
#include "segtransfer/proxy/internal.h"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <memory>
#include <numeric>
#include <sstream>

namespace segtransfer {

int Proxy::small_piece_count() const {
    return static_cast<int>(std::count(piece_small.begin(), piece_small.end(), 1));
}

namespace {

void check_options(const ProxyOptions& o) {
    if (o.mode != "auto" && o.mode != "volume" && o.mode != "never")
        throw InputError("option 'proxy.mode' must be \"auto\", \"volume\" or \"never\", got \"" +
                         o.mode + "\"");
    if (!(o.voxel_ratio > 0.0 && o.voxel_ratio <= 0.5))
        throw InputError("option 'proxy.voxel_ratio' must be in (0, 0.5], got " +
                         std::to_string(o.voxel_ratio));
    if (o.min_triangles < 100 || o.max_triangles < 0 || (o.max_triangles > 0 && o.max_triangles < o.min_triangles))
        throw InputError("options 'proxy.min_triangles' (" + std::to_string(o.min_triangles) +
                         ") and 'proxy.max_triangles' (" + std::to_string(o.max_triangles) +
                         ") must satisfy 100 <= min_triangles <= max_triangles, or max_triangles = 0");
    if (!(o.memory_mb > 0.0)) throw InputError("option 'proxy.memory_mb' must be positive");
    if (!(o.min_thickness >= 0.0 && o.min_thickness <= 10.0))
        throw InputError("option 'proxy.min_thickness' must be in [0, 10] voxels, got " +
                         std::to_string(o.min_thickness));
    if (!(o.small_piece_share >= 0.0 && o.small_piece_share < 1.0))
        throw InputError("option 'proxy.small_piece_share' must be in [0, 1), got " +
                         std::to_string(o.small_piece_share));
    if (!(o.min_body_share >= 0.0 && o.min_body_share <= 1.0))
        throw InputError("option 'proxy.min_body_share' must be in [0, 1], got " +
                         std::to_string(o.min_body_share));
    if (!(o.repair_hole_share >= 0.0 && o.repair_hole_share <= 1.0))
        throw InputError("option 'proxy.repair_hole_share' must be in [0, 1], got " +
                         std::to_string(o.repair_hole_share));
    if (!(o.weld_tolerance >= 0.0 && o.weld_tolerance < 0.1))
        throw InputError("option 'proxy.weld_tolerance' must be in [0, 0.1), got " +
                         std::to_string(o.weld_tolerance));
}

// Pieces of a triangle soup: union-find over vertices through triangles. Returns the piece of
// every triangle (numbered from 0 in order of first appearance) and the piece count.
std::vector<int> triangle_pieces(int vertex_count, const std::vector<std::array<int, 3>>& tris,
                                 int& count) {
    std::vector<int> parent(vertex_count);
    std::iota(parent.begin(), parent.end(), 0);
    for (const auto& t : tris) {
        const int a = find_root(parent, t[0]);
        for (int k = 1; k < 3; ++k) {
            const int b = find_root(parent, t[k]);
            if (a != b) parent[b] = a;
        }
    }
    std::vector<int> id(vertex_count, -1), piece(tris.size());
    count = 0;
    for (size_t i = 0; i < tris.size(); ++i) {
        const int r = find_root(parent, tris[i][0]);
        if (id[r] < 0) id[r] = count++;
        piece[i] = id[r];
    }
    return piece;
}

// Welding: vertices whose positions round to the same cell are one. Returns the welded index of
// every input vertex; `welded` receives the positions (first of each cell). Welded vertices are
// numbered in the order of their first input vertex, so an input without duplicates keeps its
// vertex order (the analysis is not indifferent to it: the welded proxy of an input that only
// gained small pieces must be the clean input, vertex for vertex).
std::vector<int> weld_vertices(const Mesh& mesh, double cell, std::vector<Vec3>& welded) {
    const int n = mesh.vertex_count();
    std::vector<int> map(n);
    welded.clear();
    if (!(cell > 0.0)) {  // no welding: every vertex is its own
        std::iota(map.begin(), map.end(), 0);
        welded = mesh.positions;
        return map;
    }
    using Key = std::array<long long, 3>;
    std::vector<std::pair<Key, int>> keys(n);
    for (int v = 0; v < n; ++v) {
        const Vec3& p = mesh.positions[v];
        keys[v] = {Key{std::llround(p.x() / cell), std::llround(p.y() / cell),
                       std::llround(p.z() / cell)},
                   v};
    }
    std::sort(keys.begin(), keys.end());
    std::vector<int> first(n);  // welded index -> a representative input vertex
    for (int i = 0; i < n; ++i) {
        if (i == 0 || keys[i].first != keys[i - 1].first) {
            first[welded.size()] = keys[i].second;
            welded.push_back(mesh.positions[keys[i].second]);
        }
        map[keys[i].second] = static_cast<int>(welded.size()) - 1;
    }
    std::vector<int> order(welded.size(), -1);  // sorted-cell index -> index by first input vertex
    std::vector<Vec3> ordered;
    ordered.reserve(welded.size());
    for (int v = 0; v < n; ++v) {
        int& o = order[map[v]];
        if (o < 0) {
            o = static_cast<int>(ordered.size());
            ordered.push_back(welded[map[v]]);
        }
        map[v] = o;
    }
    welded = std::move(ordered);
    return map;
}

// Edge-based defects of a triangle set: edges in one triangle, edges in three or more, and
// vertices whose triangles form several fans (bowties).
struct EdgeDefects {
    int boundary_edges = 0;
    int nonmanifold_edges = 0;
    int nonmanifold_vertices = 0;
};

EdgeDefects edge_defects(const Mesh& mesh) {
    EdgeDefects d;
    const MeshTopology topo = build_topology(mesh);
    d.boundary_edges = topo.boundary_edge_count;
    d.nonmanifold_edges = topo.nonmanifold_edge_count;
    // Fans: triangles around v joined across manifold edges that contain v.
    std::vector<int> parent;
    for (int v = 0; v < mesh.vertex_count(); ++v) {
        const int begin = topo.vertex_triangle_start[v], end = topo.vertex_triangle_start[v + 1];
        if (end - begin < 2) continue;
        parent.resize(end - begin);
        std::iota(parent.begin(), parent.end(), 0);
        for (int i = begin; i < end; ++i) {
            const int t = topo.vertex_triangles[i];
            for (int e = 0; e < 3; ++e) {
                const int u = topo.triangle_neighbors[t][e];
                if (u < 0) continue;
                const auto& f = mesh.triangles[t];
                if (f[e] != v && f[(e + 1) % 3] != v) continue;  // edge does not touch v
                const auto it = std::find(topo.vertex_triangles.begin() + begin,
                                          topo.vertex_triangles.begin() + end, u);
                if (it == topo.vertex_triangles.begin() + end) continue;
                const int a = find_root(parent, i - begin);
                const int b = find_root(parent, static_cast<int>(it - topo.vertex_triangles.begin()) - begin);
                if (a != b) parent[b] = a;
            }
        }
        int fans = 0;
        for (int i = 0; i < end - begin; ++i) fans += find_root(parent, i) == i ? 1 : 0;
        if (fans > 1) ++d.nonmanifold_vertices;
    }
    return d;
}

std::string describe_defects(int pieces, const EdgeDefects& d, int welded) {
    std::ostringstream s;
    std::string sep;
    if (pieces > 1) { s << pieces << " pieces"; sep = ", "; }
    if (d.boundary_edges > 0) { s << sep << d.boundary_edges << " open boundary edges"; sep = ", "; }
    if (d.nonmanifold_edges > 0) { s << sep << d.nonmanifold_edges << " non-manifold edges"; sep = ", "; }
    if (d.nonmanifold_vertices > 0) { s << sep << d.nonmanifold_vertices << " non-manifold vertices"; sep = ", "; }
    if (welded > 0) { s << sep << welded << " duplicated vertices"; sep = ", "; }
    return s.str();
}

// Closes one closed boundary loop (vertices in the boundary's direction) by concentric rings
// shrinking towards its centroid c, about `edge` apart, each with fewer vertices, the innermost
// fanned to c: triangles of about the loop's edge length instead of one fan of long spokes.
void fill_loop_with_rings(const std::vector<int>& loop, const Vec3& c, double edge,
                          std::vector<Vec3>& positions, std::vector<std::array<int, 3>>& tris) {
    const int n = static_cast<int>(loop.size());
    std::vector<double> along(n + 1, 0.0);  // arc length to each loop vertex, along[n] = perimeter
    double radius = 0.0;
    for (int i = 0; i < n; ++i) {
        along[i + 1] = along[i] + (positions[loop[(i + 1) % n]] - positions[loop[i]]).norm();
        radius += (positions[loop[i]] - c).norm() / n;
    }
    const double perimeter = along[n];
    const int rings = std::clamp(static_cast<int>(std::lround(radius / std::max(edge, 1e-300))), 1, 64);
    auto loop_at = [&](double s) {  // the loop's point at arc-length fraction s in [0, 1)
        const double target = s * perimeter;
        const int i = std::clamp(static_cast<int>(std::upper_bound(along.begin(), along.end(), target) -
                                                  along.begin()) - 1, 0, n - 1);
        const double len = along[i + 1] - along[i];
        const double t = len > 0.0 ? (target - along[i]) / len : 0.0;
        return ((1.0 - t) * positions[loop[i]] + t * positions[loop[(i + 1) % n]]).eval();
    };
    std::vector<int> outer = loop;
    std::vector<double> outer_s(n);
    for (int i = 0; i < n; ++i) outer_s[i] = perimeter > 0.0 ? along[i] / perimeter : double(i) / n;
    for (int k = 1; k < rings; ++k) {
        const double w = static_cast<double>(k) / rings;
        const int m = std::max(3, static_cast<int>(std::lround(n * (1.0 - w))));
        std::vector<int> inner(m);
        std::vector<double> inner_s(m);
        for (int j = 0; j < m; ++j) {
            inner_s[j] = outer_s[0] + static_cast<double>(j) / m;  // aligned with the outer start
            inner[j] = static_cast<int>(positions.size());
            positions.push_back((1.0 - w) * loop_at(std::fmod(inner_s[j], 1.0)) + w * c);
        }
        // Zip the two rings, advancing on the one whose next vertex comes first along the loop.
        const int no = static_cast<int>(outer.size());
        int i = 0, j = 0;
        while (i < no || j < m) {
            const double next_o = i + 1 < no ? outer_s[i + 1] : outer_s[0] + 1.0;
            const double next_i = j + 1 < m ? inner_s[j + 1] : inner_s[0] + 1.0;
            if (j == m || (i < no && next_o <= next_i)) {
                tris.push_back({outer[(i + 1) % no], outer[i % no], inner[j % m]});
                ++i;
            } else {
                tris.push_back({outer[i % no], inner[j % m], inner[(j + 1) % m]});
                ++j;
            }
        }
        outer = std::move(inner);
        outer_s = std::move(inner_s);
    }
    const int ci = static_cast<int>(positions.size());
    positions.push_back(c);
    const int no = static_cast<int>(outer.size());
    for (int i = 0; i < no; ++i) tris.push_back({outer[(i + 1) % no], outer[i], ci});
}

// Closes the boundary loops of `tris`: directed boundary edges a->b get triangles b, a, c with c
// the centroid of the loop (one fan), or, with ring_edge > 0, concentric rings about ring_edge
// apart between the loop and c (fill_loop_with_rings). Non-manifold boundary vertices may split
// a loop into chains; a chain is fanned. Returns the number of loops closed.
int close_holes(std::vector<Vec3>& positions, std::vector<std::array<int, 3>>& tris,
                double ring_edge = 0.0) {
    std::vector<std::pair<uint64_t, int>> undirected;  // (edge key, direction sign) per corner
    undirected.reserve(3 * tris.size());
    for (const auto& t : tris)
        for (int k = 0; k < 3; ++k) {
            const int a = t[k], b = t[(k + 1) % 3];
            const uint64_t key = static_cast<uint64_t>(std::min(a, b)) << 32 | static_cast<uint32_t>(std::max(a, b));
            undirected.emplace_back(key, a < b ? 1 : 0);
        }
    std::sort(undirected.begin(), undirected.end());
    std::multimap<int, int> from;  // start vertex -> end vertex of each boundary half-edge
    for (size_t i = 0; i < undirected.size();) {
        size_t j = i;
        while (j < undirected.size() && undirected[j].first == undirected[i].first) ++j;
        if (j - i == 1) {
            const int lo = static_cast<int>(undirected[i].first >> 32);
            const int hi = static_cast<int>(undirected[i].first & 0xffffffffu);
            if (undirected[i].second) from.emplace(lo, hi); else from.emplace(hi, lo);
        }
        i = j;
    }
    int loops = 0;
    const size_t bound = from.size() + 1;
    while (!from.empty()) {
        auto it = from.begin();
        std::vector<std::pair<int, int>> chain{{it->first, it->second}};
        const int start = it->first;
        from.erase(it);
        for (size_t step = 0; step < bound && chain.back().second != start; ++step) {
            auto next = from.find(chain.back().second);
            if (next == from.end()) break;  // an open chain (non-manifold boundary)
            chain.emplace_back(next->first, next->second);
            from.erase(next);
        }
        Vec3 c = Vec3::Zero();
        for (const auto& e : chain) c += positions[e.first];
        c /= static_cast<double>(chain.size());
        if (ring_edge > 0.0 && chain.back().second == start && chain.size() >= 3) {
            std::vector<int> loop;
            for (const auto& e : chain) loop.push_back(e.first);
            fill_loop_with_rings(loop, c, ring_edge, positions, tris);
            ++loops;
            continue;
        }
        const int ci = static_cast<int>(positions.size());
        positions.push_back(c);
        for (const auto& e : chain) tris.push_back({e.second, e.first, ci});
        ++loops;
    }
    return loops;
}

// A proxy made of the input's own triangles (welded, repaired): one polygon per triangle, and
// the stats of one closed manifold piece (checked by the caller).
Mesh as_closed_proxy(Mesh mesh) {
    mesh.triangle_polygon.resize(mesh.triangles.size());
    std::iota(mesh.triangle_polygon.begin(), mesh.triangle_polygon.end(), 0);
    mesh.polygon_count = mesh.triangle_count();
    mesh.stats.components = 1;
    mesh.stats.closed = true;
    mesh.stats.manifold = true;
    return mesh;
}

// Triangles per undirected edge of `tris`, as (edge key, triangle) sorted by key.
std::vector<std::pair<uint64_t, int>> edge_triangles(const std::vector<std::array<int, 3>>& tris) {
    std::vector<std::pair<uint64_t, int>> edges;
    edges.reserve(3 * tris.size());
    for (int t = 0; t < static_cast<int>(tris.size()); ++t)
        for (int k = 0; k < 3; ++k) {
            const int a = tris[t][k], b = tris[t][(k + 1) % 3];
            edges.emplace_back(static_cast<uint64_t>(std::min(a, b)) << 32 | static_cast<uint32_t>(std::max(a, b)), t);
        }
    std::sort(edges.begin(), edges.end());
    return edges;
}

// Local repair of a welded body that is nearly one closed manifold piece: fins (triangles on an
// edge shared by three or more that have an open edge of their own) are dropped, round after
// round, then every boundary loop is closed by a fan around its centroid, if all fans together
// cover at most `max_hole_share` of the body's area. `ok` when the result is one closed manifold
// piece; `from` gives, per result triangle, the body triangle it is (-1 for a fan triangle).
struct Repaired {
    bool ok = false;
    Mesh mesh;
    std::vector<int> from;
    int fins_removed = 0;
    int holes_closed = 0;
    double hole_share = 0.0;
    std::string why_not;
};

Repaired repair_body(const Mesh& body, double max_hole_share) {
    Repaired r;
    std::vector<std::array<int, 3>> tris = body.triangles;
    std::vector<int> from(tris.size());
    std::iota(from.begin(), from.end(), 0);
    for (int round = 0; round < 8; ++round) {
        const auto edges = edge_triangles(tris);
        std::vector<int> open_edges(tris.size(), 0);  // edges of the triangle in no other triangle
        std::vector<char> on_crowded(tris.size(), 0);  // on an edge of three or more triangles
        for (size_t i = 0; i < edges.size();) {
            size_t j = i;
            while (j < edges.size() && edges[j].first == edges[i].first) ++j;
            if (j - i == 1) ++open_edges[edges[i].second];
            if (j - i >= 3)
                for (size_t k = i; k < j; ++k) on_crowded[edges[k].second] = 1;
            i = j;
        }
        size_t out = 0;
        for (size_t t = 0; t < tris.size(); ++t) {
            if (on_crowded[t] && open_edges[t] > 0) {
                ++r.fins_removed;
                continue;
            }
            tris[out] = tris[t];
            from[out++] = from[t];
        }
        if (out == tris.size()) break;
        tris.resize(out);
        from.resize(out);
    }
    auto area_of = [](const std::vector<Vec3>& p, const std::array<int, 3>& f) {
        return 0.5 * (p[f[1]] - p[f[0]]).cross(p[f[2]] - p[f[0]]).norm();
    };
    double area = 0.0;
    for (const auto& f : tris) area += area_of(body.positions, f);
    std::vector<Vec3> positions = body.positions;
    const size_t before = tris.size();
    double edge = 0.0;  // the rings' spacing: the body's mean edge length
    for (const auto& f : tris)
        for (int k = 0; k < 3; ++k) edge += (body.positions[f[k]] - body.positions[f[(k + 1) % 3]]).norm();
    edge /= std::max<size_t>(1, 3 * tris.size());
    r.holes_closed = close_holes(positions, tris, edge);
    double fan_area = 0.0;
    for (size_t t = before; t < tris.size(); ++t) fan_area += area_of(positions, tris[t]);
    from.resize(tris.size(), -1);
    r.hole_share = area > 0.0 ? fan_area / area : 0.0;
    if (r.hole_share > max_hole_share) {
        std::ostringstream why;
        why << "its holes' fans would cover " << r.hole_share << " of its area, more than proxy.repair_hole_share ("
            << max_hole_share << ")";
        r.why_not = why.str();
        return r;
    }
    // Vertices only the dropped fins used go; the others keep their order.
    std::vector<int> remap(positions.size(), -1);
    for (const auto& f : tris)
        for (int v : f) remap[v] = 0;
    for (size_t v = 0; v < positions.size(); ++v)
        if (remap[v] == 0) {
            remap[v] = r.mesh.vertex_count();
            r.mesh.positions.push_back(positions[v]);
        }
    for (auto f : tris) {
        for (int& v : f) v = remap[v];
        r.mesh.triangles.push_back(f);
    }
    int pieces = 0;
    triangle_pieces(r.mesh.vertex_count(), r.mesh.triangles, pieces);
    const EdgeDefects d = edge_defects(r.mesh);
    r.ok = pieces == 1 && d.boundary_edges == 0 && d.nonmanifold_edges == 0 && d.nonmanifold_vertices == 0;
    if (!r.ok) r.why_not = "repaired it is still not one closed manifold piece (" + describe_defects(pieces, d, 0) + ")";
    r.from = std::move(from);
    return r;
}

double seconds_since(std::chrono::steady_clock::time_point start) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// Nearest labelled triangle of `mesh` for each query point (labels < 0 are left out); -1 when
// the mesh has no labelled triangle.
std::vector<int> nearest_labels(const Mesh& mesh, const std::vector<int>& labels,
                                const std::vector<Vec3>& queries) {
    std::vector<int> out(queries.size(), kUnassigned);
    if (std::none_of(labels.begin(), labels.end(), [](int v) { return v >= 0; })) return out;
    AlignOptions light;  // only the closest-point structure is used: keep the sampling minimal
    light.samples = 16;
    light.coarse_samples = 4;
    const NearestSource index(mesh, labels, light);
    tbb::parallel_for(tbb::blocked_range<size_t>(0, queries.size(), 512),
                      [&](const tbb::blocked_range<size_t>& r) {
                          for (size_t i = r.begin(); i < r.end(); ++i)
                              out[i] = labels[index.closest_labelled_triangle(queries[i])];
                      });
    return out;
}

std::vector<Vec3> centroids(const Mesh& mesh, const std::vector<int>& triangles) {
    std::vector<Vec3> out(triangles.size());
    for (size_t i = 0; i < triangles.size(); ++i) out[i] = triangle_centroid(mesh, triangles[i]);
    return out;
}

void check_labels_size(const std::vector<int>& labels, int triangles, const char* what) {
    if (static_cast<int>(labels.size()) != triangles)
        throw InputError(std::string(what) + ": " + std::to_string(labels.size()) +
                         " labels for " + std::to_string(triangles) + " triangles");
}

}  // namespace

Proxy find_pieces(const Mesh& input, const ProxyOptions& options) {
    check_options(options);
    if (input.triangles.empty()) throw InputError("the mesh has no triangles to make a proxy of");
    Proxy proxy;
    std::vector<Vec3> welded;
    const std::vector<int> weld =
        weld_vertices(input, options.weld_tolerance * bounding_box_diagonal(input), welded);
    proxy.welded_vertices = input.vertex_count() - static_cast<int>(welded.size());
    std::vector<std::array<int, 3>> tris(input.triangles.size());
    for (size_t t = 0; t < tris.size(); ++t)
        for (int k = 0; k < 3; ++k) tris[t][k] = weld[input.triangles[t][k]];
    int count = 0;
    proxy.input_piece = triangle_pieces(static_cast<int>(welded.size()), tris, count);
    proxy.piece_area.assign(count, 0.0);
    double total = 0.0;
    for (int t = 0; t < input.triangle_count(); ++t) {
        const double a = triangle_area(input, t);
        proxy.piece_area[proxy.input_piece[t]] += a;
        total += a;
    }
    const int largest = static_cast<int>(
        std::max_element(proxy.piece_area.begin(), proxy.piece_area.end()) - proxy.piece_area.begin());
    proxy.piece_small.assign(count, 0);
    double body = 0.0;  // area of the pieces that are not small
    for (int p = 0; p < count; ++p) {
        proxy.piece_small[p] =
            p != largest && proxy.piece_area[p] < options.small_piece_share * total ? 1 : 0;
        if (!proxy.piece_small[p]) body += proxy.piece_area[p];
    }
    // Small pieces are details of a body (eyes, buttons). An object made only of small pieces
    // (500 bolts, a bead curtain) has no body to give them a part: keep every piece.
    if (body < options.min_body_share * total) proxy.piece_small.assign(count, 0);
    return proxy;
}

Proxy make_proxy(const Mesh& input, const ProxyOptions& options, const Progress& progress,
                 Report& report) {
    const auto start = std::chrono::steady_clock::now();
    progress.check();
    Proxy proxy = find_pieces(input, options);
    int raw_pieces = 0;
    triangle_pieces(input.vertex_count(), input.triangles, raw_pieces);
    const EdgeDefects raw = edge_defects(input);
    const bool clean = raw_pieces == 1 && raw.boundary_edges == 0 && raw.nonmanifold_edges == 0 &&
                       raw.nonmanifold_vertices == 0;
    const std::string found = describe_defects(raw_pieces, raw, proxy.welded_vertices);

    auto finish = [&]() -> Proxy {
        nlohmann::json j = {{"used", proxy.used}, {"path", proxy.path}, {"reason", proxy.reason},
                            {"input_triangles", input.triangle_count()},
                            {"pieces", proxy.piece_area.size()},
                            {"small_pieces", proxy.small_piece_count()},
                            {"welded_vertices", proxy.welded_vertices}};
        if (proxy.used) j["triangles"] = proxy.mesh.triangle_count();
        if (proxy.path == "repaired") {
            j["fins_removed"] = proxy.fins_removed;
            j["holes_closed"] = proxy.holes_closed;
        }
        if (proxy.path == "volume") {
            j["voxel_size"] = proxy.voxel_size;
            j["memory_capped"] = proxy.memory_capped;
            j["target_triangles"] = proxy.target_triangles;
            j["grid_mb"] = proxy.grid_mb;
            j["holes_closed"] = proxy.holes_closed;
            j["pieces_dropped"] = proxy.pieces_dropped;
        }
        report.data()["proxy"] = j;
        report.add_seconds("proxy", seconds_since(start));
        return std::move(proxy);
    };

    if (options.mode == "never") {
        proxy.reason = "proxy.mode is \"never\"" + (clean ? std::string() : " (the input has " + found + ")");
        return finish();
    }
    const bool dense = options.dense_triangles > 0 && input.triangle_count() > options.dense_triangles;
    if (clean && options.mode == "auto" && !dense) {
        proxy.reason = "the input is one closed manifold piece";
        return finish();
    }

    // The kept pieces, welded, without the triangles welding collapsed.
    std::vector<Vec3> welded;
    const std::vector<int> weld =
        weld_vertices(input, options.weld_tolerance * bounding_box_diagonal(input), welded);
    // Vertices in welded order (the input's, see weld_vertices), only those the kept triangles use.
    Mesh body;
    std::vector<int> remap(welded.size(), -1);
    auto kept_triangle = [&](int t, std::array<int, 3>& f) {
        if (proxy.piece_small[proxy.input_piece[t]]) return false;
        for (int k = 0; k < 3; ++k) f[k] = weld[input.triangles[t][k]];
        return f[0] != f[1] && f[1] != f[2] && f[2] != f[0];
    };
    std::array<int, 3> f{};
    std::vector<char> used(welded.size(), 0);
    for (int t = 0; t < input.triangle_count(); ++t)
        if (kept_triangle(t, f))
            for (int v : f) used[v] = 1;
    for (size_t v = 0; v < welded.size(); ++v)
        if (used[v]) {
            remap[v] = body.vertex_count();
            body.positions.push_back(welded[v]);
        }
    for (int t = 0; t < input.triangle_count(); ++t) {
        if (!kept_triangle(t, f)) continue;
        for (int& v : f) v = remap[v];
        body.triangles.push_back(f);
        proxy.proxy_from_input.push_back(t);
    }
    progress.check();
    const std::string small =
        proxy.small_piece_count() > 0
            ? std::to_string(proxy.small_piece_count()) + " small pieces left out"
            : std::string();

    int body_pieces = 0;
    triangle_pieces(body.vertex_count(), body.triangles, body_pieces);
    const EdgeDefects welded_defects = edge_defects(body);
    const bool welded_clean = body_pieces == 1 && welded_defects.boundary_edges == 0 &&
                              welded_defects.nonmanifold_edges == 0 &&
                              welded_defects.nonmanifold_vertices == 0;
    if (welded_clean && options.mode == "auto" && !dense) {
        proxy.used = true;
        proxy.path = "welded";
        proxy.reason = "the input has " + found + "; welded" + (small.empty() ? "" : " with " + small) +
                       " it is one closed manifold piece";
        proxy.mesh = as_closed_proxy(std::move(body));
        return finish();
    }

    // Nearly clean (a few fins, holes small enough for a fan): the body repaired in place, its
    // triangles copied, is closer to the input than any voxel surface.
    std::string not_repaired;
    if (options.mode == "auto" && !dense && options.repair) {
        Repaired r = repair_body(body, options.repair_hole_share);
        if (r.ok) {
            proxy.used = true;
            proxy.path = "repaired";
            std::ostringstream why;
            why << "the input has " << found << "; welded" << (small.empty() ? "" : " with " + small)
                << ", " << r.fins_removed << " fin triangles dropped and " << r.holes_closed
                << " holes closed by fans (" << 100.0 * r.hole_share
                << " % of the area) it is one closed manifold piece";
            proxy.reason = why.str();
            proxy.fins_removed = r.fins_removed;
            proxy.holes_closed = r.holes_closed;
            std::vector<int> from_input(r.from.size(), -1);
            for (size_t t = 0; t < r.from.size(); ++t)
                if (r.from[t] >= 0) from_input[t] = proxy.proxy_from_input[r.from[t]];
            proxy.proxy_from_input = std::move(from_input);
            proxy.mesh = as_closed_proxy(std::move(r.mesh));
            return finish();
        }
        not_repaired = r.why_not;
    }

    // The volume: holes closed by fans first, so the flood fill that signs the distance cannot
    // leak through a neckline into the inside.
    proxy.proxy_from_input.clear();
    std::vector<Vec3> positions = std::move(body.positions);
    std::vector<std::array<int, 3>> tris = std::move(body.triangles);
    proxy.holes_closed = close_holes(positions, tris);
    progress.report(0.3, "proxy volume");
    proxy_detail::VolumeResult v = proxy_detail::build_volume(positions, tris, options, progress);
    proxy.used = true;
    proxy.path = "volume";
    std::ostringstream why;
    if (options.mode == "volume")
        why << "proxy.mode is \"volume\"" << (clean ? "" : " (the input has " + found + ")");
    else if (dense && (clean || welded_clean))
        why << "the input has " << input.triangle_count()
            << " triangles, more than proxy.dense_triangles (" << options.dense_triangles << ")"
            << (clean ? "" : " (and " + found + ")");
    else
        why << "the input has " << found << "; welded" << (small.empty() ? "" : " with " + small)
            << " it is still not one closed manifold piece ("
            << describe_defects(body_pieces, welded_defects, 0) << ")"
            << (not_repaired.empty() ? "" : ", and not repairable: " + not_repaired);
    why << "; a volume proxy at voxel " << v.voxel_size
        << (v.memory_capped ? " (enlarged to fit proxy.memory_mb)" : "");
    proxy.reason = why.str();
    proxy.voxel_size = v.voxel_size;
    proxy.memory_capped = v.memory_capped;
    proxy.target_triangles = v.target_triangles;
    proxy.grid_mb = v.grid_mb;
    proxy.pieces_dropped = v.pieces_dropped;
    proxy.mesh = std::move(v.mesh);
    report.warn("proxy_volume",
                "the analysis runs on a voxel proxy of the mesh (voxel " + std::to_string(v.voxel_size) +
                    "): " + proxy.reason);
    if (v.pieces_dropped > 0)
        report.warn("proxy_pieces_dropped",
                    std::to_string(v.pieces_dropped) +
                        " separate pieces of the volume proxy were left out; their faces take "
                        "the part of the nearest proxy surface");
    if (!v.closed_manifold)
        report.warn("proxy_not_manifold",
                    "the volume proxy still has open or non-manifold edges after " +
                        std::to_string(v.attempts) + " conversions");
    return finish();
}

bool body_without_small_pieces(const Proxy& pieces, const Mesh& input, Mesh& body,
                               std::vector<int>& kept) {
    body = Mesh();
    kept.clear();
    if (pieces.small_piece_count() == 0) return false;
    ST_ASSERT(static_cast<int>(pieces.input_piece.size()) == input.triangle_count(),
              "the pieces were found on another mesh");
    std::vector<int> remap(input.vertex_count(), -1);
    std::vector<int> polygon(input.polygon_count, -1);
    for (int t = 0; t < input.triangle_count(); ++t) {
        if (pieces.piece_small[pieces.input_piece[t]]) continue;
        std::array<int, 3> f{};
        for (int k = 0; k < 3; ++k) {
            int& v = remap[input.triangles[t][k]];
            if (v < 0) {
                v = body.vertex_count();
                body.positions.push_back(input.positions[input.triangles[t][k]]);
            }
            f[k] = v;
        }
        body.triangles.push_back(f);
        int& p = polygon[input.triangle_polygon[t]];
        if (p < 0) p = body.polygon_count++;
        body.triangle_polygon.push_back(p);
        kept.push_back(t);
    }
    body.stats = input.stats;
    body.stats.components = std::max(1, input.stats.components - pieces.small_piece_count());
    return true;
}

std::vector<int> proxy_labels_from_input(const Proxy& proxy, const Mesh& input,
                                         const std::vector<int>& input_triangle_labels) {
    check_labels_size(input_triangle_labels, input.triangle_count(), "input labels");
    if (!proxy.used) return input_triangle_labels;
    const int n = proxy.mesh.triangle_count();
    std::vector<int> out(n, kUnassigned);
    std::vector<int> rest;  // proxy triangles that are no input triangle: nearest labelled one
    if (!proxy.proxy_from_input.empty()) {
        for (int t = 0; t < n; ++t) {
            const int from = proxy.proxy_from_input[t];
            if (from >= 0) out[t] = input_triangle_labels[from];
            else rest.push_back(t);
        }
        if (rest.empty()) return out;
    } else {
        rest.resize(n);
        std::iota(rest.begin(), rest.end(), 0);
    }
    // Only the body's labels reach the proxy (a small piece is not part of it); if only small
    // pieces are labelled, they are all there is.
    std::vector<int> body = input_triangle_labels;
    for (int t = 0; t < input.triangle_count(); ++t)
        if (proxy.piece_small[proxy.input_piece[t]]) body[t] = kUnassigned;
    if (std::none_of(body.begin(), body.end(), [](int v) { return v >= 0; })) body = input_triangle_labels;
    const std::vector<int> nearest = nearest_labels(input, body, centroids(proxy.mesh, rest));
    for (size_t i = 0; i < rest.size(); ++i) out[rest[i]] = nearest[i];
    return out;
}

void relabel_small_pieces(const Proxy& proxy, const Mesh& input,
                          std::vector<int>& labels) {
    check_labels_size(labels, input.triangle_count(), "input labels");
    if (proxy.small_piece_count() == 0) return;
    std::vector<int> body = labels, small;
    for (int t = 0; t < input.triangle_count(); ++t)
        if (proxy.piece_small[proxy.input_piece[t]]) {
            body[t] = kUnassigned;
            small.push_back(t);
        }
    const std::vector<int> nearest = nearest_labels(input, body, centroids(input, small));
    // One part per piece: the one most of its area is nearest to.
    std::map<int, std::map<int, double>> votes;
    for (size_t i = 0; i < small.size(); ++i)
        if (nearest[i] >= 0) votes[proxy.input_piece[small[i]]][nearest[i]] += triangle_area(input, small[i]);
    for (int t : small) {
        const auto it = votes.find(proxy.input_piece[t]);
        if (it == votes.end()) continue;  // nothing labelled on the body: keep what it had
        int best = kUnassigned;
        double best_area = -1.0;
        for (const auto& [label, area] : it->second)
            if (area > best_area) best = label, best_area = area;
        labels[t] = best;
    }
}

std::vector<int> input_labels_from_proxy(const Proxy& proxy, const Mesh& input,
                                         const std::vector<int>& proxy_triangle_labels) {
    if (!proxy.used) {
        check_labels_size(proxy_triangle_labels, input.triangle_count(), "proxy labels");
        return proxy_triangle_labels;
    }
    check_labels_size(proxy_triangle_labels, proxy.mesh.triangle_count(), "proxy labels");
    std::vector<int> out(input.triangle_count(), kUnassigned);
    std::vector<char> done(input.triangle_count(), 0);
    if (!proxy.proxy_from_input.empty()) {
        for (size_t p = 0; p < proxy.proxy_from_input.size(); ++p) {
            const int t = proxy.proxy_from_input[p];
            if (t < 0) continue;  // a fan of the repaired path
            out[t] = proxy_triangle_labels[p];
            done[t] = 1;
        }
    }
    std::vector<int> body;  // body triangles not copied: nearest proxy surface
    for (int t = 0; t < input.triangle_count(); ++t)
        if (!done[t] && !proxy.piece_small[proxy.input_piece[t]]) body.push_back(t);
    if (!body.empty()) {
        const std::vector<int> nearest =
            nearest_labels(proxy.mesh, proxy_triangle_labels, centroids(input, body));
        for (size_t i = 0; i < body.size(); ++i) out[body[i]] = nearest[i];
    }
    relabel_small_pieces(proxy, input, out);
    return out;
}

Mesh welded_mesh(const Mesh& input, const ProxyOptions& options) {
    Mesh out;
    const std::vector<int> map =
        weld_vertices(input, options.weld_tolerance * bounding_box_diagonal(input), out.positions);
    out.triangles = input.triangles;
    for (auto& f : out.triangles)
        for (int& v : f) v = map[v];
    return out;
}

}  // namespace segtransfer
