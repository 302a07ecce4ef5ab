#include "segtransfer/mesh/intake.h"

#include "segtransfer/core/errors.h"
#include "segtransfer/mesh/triangulate.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <string>
#include <unordered_set>

namespace segtransfer {

namespace {

// Individual warnings per code before the rest is summarised in one line.
constexpr int kMaxWarningsPerCode = 20;

class WarningSink {
public:
    WarningSink(Report& report, std::string code, std::string plural)
        : report_(report), code_(std::move(code)), plural_(std::move(plural)) {}
    void add(const std::string& message, const std::string& where) {
        if (count_++ < kMaxWarningsPerCode) report_.warn(code_, message, where);
    }
    int count() const { return count_; }
    void finish() {
        if (count_ > kMaxWarningsPerCode)
            report_.warn(code_,
                         "and " + std::to_string(count_ - kMaxWarningsPerCode) + " more " +
                             plural_ + " (" + std::to_string(count_) + " in all)",
                         "");
    }

private:
    Report& report_;
    std::string code_;
    std::string plural_;
    int count_ = 0;
};

// Union-find with path halving; sets are merged towards the smaller index.
class DisjointSets {
public:
    explicit DisjointSets(std::size_t n) : parent_(n) {
        std::iota(parent_.begin(), parent_.end(), 0);
    }
    int find(int x) {
        while (parent_[x] != x) {
            parent_[x] = parent_[parent_[x]];
            x = parent_[x];
        }
        return x;
    }
    void unite(int a, int b) {
        a = find(a);
        b = find(b);
        if (a == b) return;
        if (a < b) std::swap(a, b);
        parent_[a] = b;
    }

private:
    std::vector<int> parent_;
};

std::string describe_non_finite(double x) {
    if (std::isnan(x)) return "nan";
    return x > 0 ? "inf" : "-inf";
}

void check_positions(const PolygonSoup& soup) {
    static const char* axes[] = {"x", "y", "z"};
    for (std::size_t v = 0; v < soup.positions.size(); ++v)
        for (int k = 0; k < 3; ++k)
            if (!std::isfinite(soup.positions[v][k]))
                throw InputError("vertex " + std::to_string(v) + " has a non-finite coordinate (" +
                                 describe_non_finite(soup.positions[v][k]) + " in " + axes[k] + ")");
}

// Checks the polygon's corner count, index ranges and repeats; throws naming the face.
void check_polygon(const int* c, int n, int face, int vertex_count, std::vector<int>& scratch) {
    for (int k = 0; k < n; ++k)
        if (c[k] < 0 || c[k] >= vertex_count)
            throw InputError("face " + std::to_string(face) + " has vertex index " +
                             std::to_string(c[k]) + " out of range (mesh has " +
                             std::to_string(vertex_count) + " vertices)");
    auto repeated = [&](int v) {
        return InputError("face " + std::to_string(face) + " repeats vertex " + std::to_string(v));
    };
    if (n <= 16) {
        for (int a = 0; a < n; ++a)
            for (int b = a + 1; b < n; ++b)
                if (c[a] == c[b]) throw repeated(c[a]);
        return;
    }
    scratch.assign(c, c + n);
    std::sort(scratch.begin(), scratch.end());
    auto it = std::adjacent_find(scratch.begin(), scratch.end());
    if (it != scratch.end()) throw repeated(*it);
}

double soup_bbox_diagonal(const PolygonSoup& soup) {
    if (soup.positions.empty()) return 0.0;
    Vec3 lo = soup.positions[0], hi = soup.positions[0];
    for (const Vec3& p : soup.positions) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
    }
    return (hi - lo).norm();
}

std::string join_faces(std::vector<int> faces) {
    std::sort(faces.begin(), faces.end());
    faces.erase(std::unique(faces.begin(), faces.end()), faces.end());
    std::string s;
    for (std::size_t i = 0; i < faces.size(); ++i) {
        if (i) s += ", ";
        s += std::to_string(faces[i]);
    }
    return s;
}

// Topology of the triangulation: edges by sorting half-edge keys per lowest vertex (a CSR
// bucket sort, linear in the number of triangles), fans by union-find over corners,
// components by union-find over vertices, boundary loops by walking boundary edges.
void analyse_topology(Mesh& mesh, const IntakeOptions& options, Report& report) {
    const int nv = mesh.vertex_count();
    const int nt = mesh.triangle_count();
    const auto& tris = mesh.triangles;
    MeshStats& stats = mesh.stats;

    // Half-edge h = 3 t + k goes from corner k to corner k + 1 of triangle t.
    std::vector<int> offset(nv + 1, 0);
    for (const auto& t : tris)
        for (int k = 0; k < 3; ++k) ++offset[std::min(t[k], t[(k + 1) % 3]) + 1];
    for (int v = 0; v < nv; ++v) offset[v + 1] += offset[v];
    std::vector<std::uint64_t> bucket(3 * static_cast<std::size_t>(nt));
    {
        std::vector<int> fill(offset.begin(), offset.end() - 1);
        for (int t = 0; t < nt; ++t)
            for (int k = 0; k < 3; ++k) {
                const int a = tris[t][k], b = tris[t][(k + 1) % 3];
                bucket[fill[std::min(a, b)]++] =
                    (static_cast<std::uint64_t>(std::max(a, b)) << 32) |
                    static_cast<std::uint32_t>(3 * t + k);
            }
    }
    for (int v = 0; v < nv; ++v) std::sort(bucket.begin() + offset[v], bucket.begin() + offset[v + 1]);

    auto corner_at = [&](int h, int vertex) {
        const int t = h / 3, k = h % 3;
        return tris[t][k] == vertex ? h : 3 * t + (k + 1) % 3;
    };

    DisjointSets fans(3 * static_cast<std::size_t>(nt));
    std::vector<std::array<int, 2>> boundary;  // boundary edges (lo, hi)
    std::vector<int> edge_lo;  // the lower vertex of each edge, for per-component counts
    edge_lo.reserve(static_cast<std::size_t>(nt) * 3 / 2 + 16);
    WarningSink nm_edges(report, "non_manifold_edge", "non-manifold edges");
    WarningSink flipped(report, "inconsistent_orientation", "edges with inconsistent orientation");
    for (int lo = 0; lo < nv; ++lo) {
        for (int s = offset[lo]; s < offset[lo + 1];) {
            const int hi = static_cast<int>(bucket[s] >> 32);
            int e = s + 1;
            while (e < offset[lo + 1] && static_cast<int>(bucket[e] >> 32) == hi) ++e;
            const int count = e - s;
            edge_lo.push_back(lo);
            const int h0 = static_cast<int>(bucket[s] & 0xffffffffu);
            if (count == 1) {
                boundary.push_back({lo, hi});
            } else if (count == 2) {
                const int h1 = static_cast<int>(bucket[s + 1] & 0xffffffffu);
                fans.unite(corner_at(h0, lo), corner_at(h1, lo));
                fans.unite(corner_at(h0, hi), corner_at(h1, hi));
                // Consistent neighbours traverse the shared edge in opposite directions.
                if (tris[h0 / 3][h0 % 3] == tris[h1 / 3][h1 % 3])
                    flipped.add("faces " + std::to_string(mesh.triangle_polygon[h0 / 3]) + " and " +
                                    std::to_string(mesh.triangle_polygon[h1 / 3]) +
                                    " traverse edge (" + std::to_string(lo) + ", " +
                                    std::to_string(hi) + ") in the same direction (inconsistent orientation)",
                                "edge (" + std::to_string(lo) + ", " + std::to_string(hi) + ")");
            } else {
                std::vector<int> faces;
                for (int q = s; q < e; ++q)
                    faces.push_back(mesh.triangle_polygon[(bucket[q] & 0xffffffffu) / 3]);
                const std::string where =
                    "edge (" + std::to_string(lo) + ", " + std::to_string(hi) + ")";
                const std::string message = where + " is shared by " + std::to_string(count) +
                                            " faces (non-manifold): faces " + join_faces(faces);
                if (!options.allow_non_manifold) throw InputError(message);
                nm_edges.add(message, where);
            }
            s = e;
        }
    }
    nm_edges.finish();
    flipped.finish();

    // Fans: the corners of a vertex joined across its manifold edges.
    std::vector<int> fan_count(nv, 0);
    for (int c = 0; c < 3 * nt; ++c)
        if (fans.find(c) == c) ++fan_count[tris[c / 3][c % 3]];
    WarningSink nm_vertices(report, "non_manifold_vertex", "non-manifold vertices");
    for (int v = 0; v < nv; ++v) {
        if (fan_count[v] <= 1) continue;
        const std::string where = "vertex " + std::to_string(v);
        const std::string message = where + " is non-manifold (its faces form " +
                                    std::to_string(fan_count[v]) + " separate fans)";
        if (!options.allow_non_manifold) throw InputError(message);
        nm_vertices.add(message, where);
    }
    nm_vertices.finish();

    // Components by shared vertices.
    DisjointSets pieces(nv);
    for (const auto& t : tris) {
        pieces.unite(t[0], t[1]);
        pieces.unite(t[0], t[2]);
    }
    std::vector<int> used(nv, 0);
    for (const auto& t : tris)
        for (int k = 0; k < 3; ++k) used[t[k]] = 1;
    std::vector<int> component(nv, -1);
    int components = 0;
    for (int v = 0; v < nv; ++v)
        if (used[v] && pieces.find(v) == v) component[v] = components++;
    for (int v = 0; v < nv; ++v)
        if (used[v]) component[v] = component[pieces.find(v)];

    // Boundary loops: walk the boundary-edge graph, one loop per return to its start. Exact for
    // manifold meshes; where loops touch at a non-manifold vertex the split is one valid choice.
    std::vector<int> boffset(nv + 1, 0);
    for (const auto& e : boundary) ++boffset[e[0] + 1], ++boffset[e[1] + 1];
    for (int v = 0; v < nv; ++v) boffset[v + 1] += boffset[v];
    std::vector<int> bedges(boffset[nv]);
    {
        std::vector<int> fill(boffset.begin(), boffset.end() - 1);
        for (int e = 0; e < static_cast<int>(boundary.size()); ++e) {
            bedges[fill[boundary[e][0]]++] = e;
            bedges[fill[boundary[e][1]]++] = e;
        }
    }
    std::vector<char> visited(boundary.size(), 0);
    std::vector<int> cursor(boffset.begin(), boffset.end() - 1);
    std::vector<int> loops_per_component(components, 0);
    int loops = 0;
    for (int e0 = 0; e0 < static_cast<int>(boundary.size()); ++e0) {
        if (visited[e0]) continue;
        visited[e0] = 1;
        const int start = boundary[e0][0];
        int v = boundary[e0][1];
        while (v != start) {
            int next_edge = -1;
            while (cursor[v] < boffset[v + 1]) {
                const int cand = bedges[cursor[v]++];
                if (!visited[cand]) {
                    next_edge = cand;
                    break;
                }
            }
            if (next_edge < 0) break;  // an open chain (non-manifold input): counts as a loop
            visited[next_edge] = 1;
            v = boundary[next_edge][0] == v ? boundary[next_edge][1] : boundary[next_edge][0];
        }
        ++loops;
        ++loops_per_component[component[start]];
    }

    // Euler characteristic and genus per component: g = (2 - chi - b) / 2.
    std::vector<long long> chi(components, 0);
    for (int v = 0; v < nv; ++v)
        if (used[v]) ++chi[component[v]];
    for (int lo : edge_lo) --chi[component[lo]];
    for (const auto& t : tris) ++chi[component[t[0]]];
    long long euler = 0;
    int genus = 0;
    for (int c = 0; c < components; ++c) {
        euler += chi[c];
        genus += static_cast<int>(std::max(0LL, (2 - chi[c] - loops_per_component[c]) / 2));
    }

    stats.components = components;
    stats.boundary_edges = static_cast<int>(boundary.size());
    stats.boundary_loops = loops;
    stats.euler = static_cast<int>(euler);
    stats.genus = genus;
    stats.isolated_vertices = nv - static_cast<int>(std::count(used.begin(), used.end(), 1));
    stats.closed = boundary.empty();
    stats.manifold = nm_edges.count() == 0 && nm_vertices.count() == 0;
}

// A quad split along a diagonal that is already an edge of the mesh elsewhere (the quad around
// a vertex of valence three, whose two triangles were paired: the other diagonal joins two
// vertices that another triangle joins too) makes that edge non-manifold. Such quads are split
// along their other diagonal when that one is no edge yet. `quads` holds, per quad triangulated
// into two triangles, the index of its first triangle and its four corners. Returns how many
// were flipped.
struct QuadSplit {
    int first_triangle;
    std::array<int, 4> c;
};

int resplit_quads_on_crowded_edges(std::vector<std::array<int, 3>>& tris, const std::vector<QuadSplit>& quads) {
    if (quads.empty()) return 0;
    auto key = [](int a, int b) {
        return static_cast<uint64_t>(std::min(a, b)) << 32 | static_cast<uint32_t>(std::max(a, b));
    };
    std::vector<uint64_t> edges;
    edges.reserve(3 * tris.size());
    for (const auto& t : tris)
        for (int k = 0; k < 3; ++k) edges.push_back(key(t[k], t[(k + 1) % 3]));
    std::sort(edges.begin(), edges.end());
    auto count = [&](uint64_t e) {
        const auto range = std::equal_range(edges.begin(), edges.end(), e);
        return static_cast<int>(range.second - range.first);
    };
    int flipped = 0;
    std::unordered_set<uint64_t> added;  // alternative diagonals used so far (not in `edges`)
    for (const QuadSplit& q : quads) {
        const auto& t0 = tris[q.first_triangle];
        const bool along02 = t0[2] == q.c[2];  // split 02: (c0 c1 c2) (c0 c2 c3)
        const uint64_t diagonal = along02 ? key(q.c[0], q.c[2]) : key(q.c[1], q.c[3]);
        const uint64_t other = along02 ? key(q.c[1], q.c[3]) : key(q.c[0], q.c[2]);
        if (count(diagonal) <= 2 || count(other) > 0 || added.count(other)) continue;
        if (along02) {
            tris[q.first_triangle] = {q.c[0], q.c[1], q.c[3]};
            tris[q.first_triangle + 1] = {q.c[1], q.c[2], q.c[3]};
        } else {
            tris[q.first_triangle] = {q.c[0], q.c[1], q.c[2]};
            tris[q.first_triangle + 1] = {q.c[0], q.c[2], q.c[3]};
        }
        added.insert(other);
        ++flipped;
    }
    return flipped;
}

}  // namespace

Report with_intake_warnings(const Report& intake, const Report& report) {
    Report out;
    for (const Warning& w : intake.warnings()) {
        if (w.skipped)
            out.skip(w.code, w.message, w.where);
        else
            out.warn(w.code, w.message, w.where);
    }
    out.merge(report);
    return out;
}

Mesh intake_polygons(const PolygonSoup& soup, const IntakeOptions& options, Report& report) {
    StageTimer timer(report, "intake");
    if (soup.sizes.empty()) throw InputError("mesh has no faces");
    if (soup.positions.size() > static_cast<std::size_t>(INT32_MAX / 4))
        throw InputError("mesh has too many vertices (" + std::to_string(soup.positions.size()) + ")");
    check_positions(soup);

    const int nv = static_cast<int>(soup.positions.size());
    const int nf = static_cast<int>(soup.sizes.size());
    const double diagonal = soup_bbox_diagonal(soup);
    const double min_area = options.zero_area_tolerance * diagonal * diagonal;

    Mesh mesh;
    mesh.positions = soup.positions;
    mesh.polygon_count = nf;
    mesh.triangles.reserve(soup.indices.size() >= 2 * soup.sizes.size()
                               ? soup.indices.size() - 2 * soup.sizes.size()
                               : soup.sizes.size());
    mesh.triangle_polygon.reserve(mesh.triangles.capacity());

    WarningSink dropped(report, "zero_area_face_dropped", "zero-area faces dropped");
    WarningSink fallback(report, "polygon_not_simple", "polygons triangulated by the fallback");
    WarningSink unchecked(report, "polygon_crossing_unchecked",
                          "polygons not fully checked for crossing edges");
    std::vector<int> scratch;
    std::vector<QuadSplit> quads;
    std::size_t at = 0;
    for (int f = 0; f < nf; ++f) {
        const int n = soup.sizes[f];
        if (n < 3)
            throw InputError("face " + std::to_string(f) + " has " + std::to_string(n) +
                             " corners (needs at least 3)");
        if (at + n > soup.indices.size())
            throw InputError("face " + std::to_string(f) + " has " + std::to_string(n) +
                             " corners but only " + std::to_string(soup.indices.size() - at) +
                             " indices are left (sizes and indices disagree)");
        const int* c = soup.indices.data() + at;
        at += n;
        check_polygon(c, n, f, nv, scratch);

        const double area = 0.5 * (n == 3 ? (soup.positions[c[1]] - soup.positions[c[0]])
                                                .cross(soup.positions[c[2]] - soup.positions[c[0]])
                                                .norm()
                                          : polygon_normal(soup.positions, c, n).norm());
        if (!(area > min_area)) {
            const std::string where = "face " + std::to_string(f);
            if (!options.drop_zero_area) throw InputError(where + " has zero area");
            dropped.add(where + " has zero area and was dropped", where);
            continue;
        }
        if (n > 3) mesh.stats.is_triangle_input = false;
        if (n == 4) quads.push_back({static_cast<int>(mesh.triangles.size()), {c[0], c[1], c[2], c[3]}});
        bool crossing_unchecked = false;
        if (!triangulate_polygon(soup.positions, c, n, mesh.triangles, &crossing_unchecked))
            fallback.add("face " + std::to_string(f) + " (" + std::to_string(n) +
                             " corners) is not a simple polygon in its best-fit plane; its "
                             "triangles may overlap",
                         "face " + std::to_string(f));
        else if (crossing_unchecked)
            unchecked.add("face " + std::to_string(f) + " (" + std::to_string(n) +
                              " corners) has too many long edges side by side to check them all "
                              "for crossings; it was triangulated as a simple polygon",
                          "face " + std::to_string(f));
        mesh.triangle_polygon.resize(mesh.triangles.size(), f);
    }
    if (at != soup.indices.size())
        throw InputError("face sizes add up to " + std::to_string(at) + " corners but there are " +
                         std::to_string(soup.indices.size()) + " indices");
    dropped.finish();
    fallback.finish();
    unchecked.finish();
    const int resplit = resplit_quads_on_crowded_edges(mesh.triangles, quads);
    report.set_counter("quads_resplit", resplit);
    if (mesh.triangles.empty())
        throw InputError("mesh has no faces left (all " + std::to_string(nf) +
                         " faces have zero area)");

    analyse_topology(mesh, options, report);

    const MeshStats& s = mesh.stats;
    report.set_counter("vertices", nv);
    report.set_counter("polygons", nf);
    report.set_counter("triangles", mesh.triangle_count());
    report.set_counter("components", s.components);
    report.set_counter("boundary_edges", s.boundary_edges);
    report.set_counter("boundary_loops", s.boundary_loops);
    report.set_counter("genus", s.genus);
    report.set_counter("euler", s.euler);
    report.set_counter("isolated_vertices", s.isolated_vertices);
    report.set_counter("zero_area_faces_dropped", dropped.count());
    if (!s.closed)
        report.warn("open_mesh",
                    "mesh is open: " + std::to_string(s.boundary_edges) + " boundary edges in " +
                        std::to_string(s.boundary_loops) + " boundary loops",
                    "mesh");
    if (s.components > 1)
        report.warn("several_components",
                    "mesh has " + std::to_string(s.components) + " separate components", "mesh");
    if (s.isolated_vertices > 0)
        report.warn("isolated_vertices",
                    std::to_string(s.isolated_vertices) + " vertices are used by no face (ignored)",
                    "mesh");
    return mesh;
}

void validate_labels(const Mesh& mesh, const Labels& labels) {
    if (static_cast<int>(labels.ids.size()) != mesh.polygon_count)
        throw InputError("labels have " + std::to_string(labels.ids.size()) +
                         " entries but the mesh has " + std::to_string(mesh.polygon_count) +
                         " faces");
    for (std::size_t f = 0; f < labels.ids.size(); ++f) {
        const int v = labels.ids[f];
        if (v < kUnassigned)
            throw InputError("face " + std::to_string(f) + " has label " + std::to_string(v) +
                             " (labels are part numbers >= 0, or -1 for unassigned)");
        if (labels.has_names() && v >= static_cast<int>(labels.names.size()))
            throw InputError("face " + std::to_string(f) + " has label " + std::to_string(v) +
                             " but only " + std::to_string(labels.names.size()) +
                             " part names are given");
    }
}

std::vector<int> triangle_labels_from_polygons(const Mesh& mesh,
                                               const std::vector<int>& polygon_labels) {
    if (static_cast<int>(polygon_labels.size()) != mesh.polygon_count)
        throw InputError("labels have " + std::to_string(polygon_labels.size()) +
                         " entries but the mesh has " + std::to_string(mesh.polygon_count) +
                         " faces");
    std::vector<int> out(mesh.triangles.size());
    for (std::size_t t = 0; t < out.size(); ++t) out[t] = polygon_labels[mesh.triangle_polygon[t]];
    return out;
}

std::vector<int> polygon_labels_from_triangles(const Mesh& mesh,
                                               const std::vector<int>& triangle_labels) {
    if (triangle_labels.size() != mesh.triangles.size())
        throw InputError("labels have " + std::to_string(triangle_labels.size()) +
                         " entries but the mesh has " + std::to_string(mesh.triangles.size()) +
                         " triangles");
    const int np = mesh.polygon_count;
    std::vector<int> out(np, kUnassigned);
    // Triangles grouped by polygon (CSR), so any triangle order works.
    std::vector<int> offset(np + 1, 0);
    for (int p : mesh.triangle_polygon) ++offset[p + 1];
    for (int p = 0; p < np; ++p) offset[p + 1] += offset[p];
    std::vector<int> order(mesh.triangles.size());
    {
        std::vector<int> fill(offset.begin(), offset.end() - 1);
        for (int t = 0; t < mesh.triangle_count(); ++t) order[fill[mesh.triangle_polygon[t]]++] = t;
    }
    std::vector<std::pair<int, double>> votes;
    for (int p = 0; p < np; ++p) {
        const int begin = offset[p], end = offset[p + 1];
        if (begin == end) continue;
        if (end - begin == 1) {
            out[p] = triangle_labels[order[begin]];
            continue;
        }
        votes.clear();
        double total = 0;
        for (int q = begin; q < end; ++q) {
            const int t = order[q];
            const double a = triangle_area(mesh, t);
            total += a;
            auto it = std::find_if(votes.begin(), votes.end(),
                                   [&](const auto& vote) { return vote.first == triangle_labels[t]; });
            if (it == votes.end())
                votes.push_back({triangle_labels[t], a});
            else
                it->second += a;
        }
        // Areas equal up to rounding count as a tie, which the smaller label wins.
        const double tie = 1e-9 * total;
        int best = votes[0].first;
        double best_area = votes[0].second;
        for (std::size_t k = 1; k < votes.size(); ++k) {
            const auto& [label, area] = votes[k];
            if (area > best_area + tie || (std::abs(area - best_area) <= tie && label < best)) {
                best = label;
                best_area = area;
            }
        }
        out[p] = best;
    }
    return out;
}

std::vector<char> labelled_vertices(const Mesh& mesh, const std::vector<int>& triangle_labels) {
    std::vector<char> out(mesh.vertex_count(), 0);
    const int n = std::min<int>(mesh.triangle_count(), static_cast<int>(triangle_labels.size()));
    for (int t = 0; t < n; ++t)
        if (triangle_labels[t] >= 0)
            for (int v : mesh.triangles[t]) out[v] = 1;
    return out;
}

}  // namespace segtransfer
