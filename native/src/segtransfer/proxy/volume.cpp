// The "volume" path: OpenVDB's mesh -> signed distance grid -> mesh, the conversion Blender's
// voxel remesher uses, with a minimum wall thickness and a memory cap on the grid.

#include "segtransfer/core/errors.h"
#include "segtransfer/proxy/internal.h"

#include <Eigen/Geometry>
#include <openvdb/openvdb.h>
#include <openvdb/tools/MeshToVolume.h>
#include <openvdb/tools/VolumeToMesh.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <mutex>
#include <numeric>

namespace segtransfer::proxy_detail {

namespace {

void init_openvdb() {
    static std::once_flag once;
    std::call_once(once, [] { openvdb::initialize(); });
}

// Lets OpenVDB's conversions stop when the caller cancels.
struct CancelInterrupter : openvdb::util::NullInterrupter {
    explicit CancelInterrupter(const Progress& p) : progress(p) {}
    bool wasInterrupted(int = -1) override { return progress.cancelled(); }
    const Progress& progress;
};

constexpr double kMiB = 1024.0 * 1024.0;
// First guess of the grid size (resolution_bytes) from the surface area: about 70 bytes of
// leaves per voxel^2 of surface on the generated shapes with the default bands (90 with a
// margin), plus the leaves' parents (0.3-0.6 MiB). The real size is checked after conversion.
constexpr double kBytesPerSurfaceVoxel = 90.0;
constexpr double kParentBytes = 0.5 * 1024.0 * 1024.0;
// Triangles that volumeToMesh extracts per voxel^2 of surface: one quad (two triangles) per
// voxel edge the surface crosses, 1.5 crossings per voxel^2 averaged over orientations, so 3;
// measured 3.4 on the generated 20k biped (the thickening moves the surface out a little).
constexpr double kTrianglesPerSurfaceVoxel = 3.4;
constexpr int kMaxAttempts = 4;  // conversions at most (memory overrun or broken topology retries)

struct Extracted {
    std::vector<Vec3> points;
    std::vector<std::array<int, 3>> triangles;
};

Extracted extract(const openvdb::FloatGrid& grid) {
    std::vector<openvdb::Vec3s> points;
    std::vector<openvdb::Vec3I> tris;
    std::vector<openvdb::Vec4I> quads;
    openvdb::tools::volumeToMesh(grid, points, tris, quads, 0.0, 0.0);
    Extracted out;
    out.points.reserve(points.size());
    for (const auto& p : points) out.points.emplace_back(p.x(), p.y(), p.z());
    out.triangles.reserve(2 * quads.size() + tris.size());
    for (const auto& q : quads) {
        const int a = static_cast<int>(q[0]), b = static_cast<int>(q[1]),
                  c = static_cast<int>(q[2]), d = static_cast<int>(q[3]);
        // The shorter diagonal gives the better-shaped pair.
        if ((out.points[a] - out.points[c]).squaredNorm() <=
            (out.points[b] - out.points[d]).squaredNorm()) {
            out.triangles.push_back({a, b, c});
            out.triangles.push_back({a, c, d});
        } else {
            out.triangles.push_back({a, b, d});
            out.triangles.push_back({b, c, d});
        }
    }
    for (const auto& t : tris)
        out.triangles.push_back(
            {static_cast<int>(t[0]), static_cast<int>(t[1]), static_cast<int>(t[2])});
    return out;
}

int find_root(std::vector<int>& parent, int x) {
    while (parent[x] != x) {
        parent[x] = parent[parent[x]];
        x = parent[x];
    }
    return x;
}

// The largest piece (by area) as a Mesh; `dropped` receives the number of other pieces.
Mesh largest_piece(const Extracted& e, int& dropped) {
    const int nv = static_cast<int>(e.points.size());
    std::vector<int> parent(nv);
    std::iota(parent.begin(), parent.end(), 0);
    for (const auto& t : e.triangles) {
        const int a = find_root(parent, t[0]);
        for (int k = 1; k < 3; ++k) {
            const int b = find_root(parent, t[k]);
            if (a != b) parent[b] = a;
        }
    }
    std::vector<double> area(nv, 0.0);
    std::vector<char> is_root(nv, 0);
    for (const auto& t : e.triangles) {
        const int r = find_root(parent, t[0]);
        area[r] += 0.5 * (e.points[t[1]] - e.points[t[0]]).cross(e.points[t[2]] - e.points[t[0]]).norm();
        is_root[r] = 1;
    }
    int best = -1, roots = 0;
    for (int v = 0; v < nv; ++v) {
        if (!is_root[v]) continue;
        ++roots;
        if (best < 0 || area[v] > area[best]) best = v;
    }
    dropped = std::max(0, roots - 1);
    Mesh mesh;
    std::vector<int> remap(nv, -1);
    for (const auto& t : e.triangles) {
        if (find_root(parent, t[0]) != best) continue;
        std::array<int, 3> f{};
        for (int k = 0; k < 3; ++k) {
            if (remap[t[k]] < 0) {
                remap[t[k]] = mesh.vertex_count();
                mesh.positions.push_back(e.points[t[k]]);
            }
            f[k] = remap[t[k]];
        }
        mesh.triangles.push_back(f);
    }
    return mesh;
}

// Every undirected edge in exactly two triangles, traversed once each way.
// Memory of the parts of the grid that grow with the resolution: the leaves (8^3 voxels with
// their values) and their parents (16^3 leaves each). The fixed top of the tree (about 2 MB,
// 8 nodes of 32^3 entries at most) is left out: it is the same for every voxel size.
struct GridBytes {
    double leaves = 0.0;
    double parents = 0.0;
    double total() const { return leaves + parents; }
};

GridBytes resolution_bytes(const openvdb::FloatGrid& grid) {
    using Tree = openvdb::FloatTree;
    using Leaf = Tree::LeafNodeType;
    using Parent = Tree::RootNodeType::ChildNodeType::ChildNodeType;
    const std::vector<openvdb::Index32> counts = grid.tree().nodeCount();  // leaves first
    GridBytes b;
    if (counts.size() > 0)
        b.leaves = counts[0] * static_cast<double>(sizeof(Leaf) + Leaf::SIZE * sizeof(float));
    if (counts.size() > 1) b.parents = counts[1] * static_cast<double>(sizeof(Parent));
    return b;
}

bool closed_oriented_manifold(const Mesh& mesh) {
    std::vector<uint64_t> directed;
    directed.reserve(3 * mesh.triangles.size());
    for (const auto& t : mesh.triangles)
        for (int k = 0; k < 3; ++k)
            directed.push_back(static_cast<uint64_t>(t[k]) << 32 | static_cast<uint32_t>(t[(k + 1) % 3]));
    std::sort(directed.begin(), directed.end());
    for (size_t i = 0; i < directed.size(); ++i) {
        if (i + 1 < directed.size() && directed[i + 1] == directed[i]) return false;  // twice one way
        const uint64_t reverse = (directed[i] & 0xffffffffu) << 32 | directed[i] >> 32;
        if (!std::binary_search(directed.begin(), directed.end(), reverse)) return false;  // open
    }
    return !mesh.triangles.empty();
}

}  // namespace

VolumeResult build_volume(const std::vector<Vec3>& positions,
                          const std::vector<std::array<int, 3>>& triangles,
                          const ProxyOptions& options, const Progress& progress) {
    init_openvdb();
    ST_ASSERT(!triangles.empty(), "the volume proxy needs triangles");
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    double area = 0.0;
    for (const auto& t : triangles) {
        for (int k = 0; k < 3; ++k) {
            lo = lo.cwiseMin(positions[t[k]]);
            hi = hi.cwiseMax(positions[t[k]]);
        }
        area += 0.5 * (positions[t[1]] - positions[t[0]]).cross(positions[t[2]] - positions[t[0]]).norm();
    }
    const double diagonal = (hi - lo).norm();
    if (!(diagonal > 0.0)) throw InputError("the pieces to make a proxy of have no extent");
    const double budget = options.memory_mb * kMiB;

    VolumeResult result;
    double h = options.voxel_ratio * diagonal;
    if (options.max_triangles > 0) {
        // About as many proxy triangles as the input has, within [min, max]: the voxel that
        // gives that many on this much surface, never finer than voxel_ratio x diagonal.
        result.target_triangles = static_cast<int>(std::clamp<size_t>(
            triangles.size(), static_cast<size_t>(options.min_triangles),
            static_cast<size_t>(options.max_triangles)));
        h = std::max(h, std::sqrt(kTrianglesPerSurfaceVoxel * area / result.target_triangles));
    }
    const double h_cap = std::sqrt(area * kBytesPerSurfaceVoxel / std::max(budget - kParentBytes, 0.1 * budget));
    if (h_cap > h) {
        h = h_cap;
        result.memory_capped = true;
    }
    const double half_thickness = 0.5 * options.min_thickness;  // voxels
    // Narrow bands, in voxels: the extracted level lies half_thickness outside the surface and
    // volumeToMesh reads one voxel beyond it; the conversion's cost grows with the band width.
    const float exterior_band = static_cast<float>(std::max(2.0, std::ceil(half_thickness + 1.0)));
    const float interior_band = 2.0f;

    CancelInterrupter interrupter(progress);
    for (int attempt = 1; attempt <= kMaxAttempts; ++attempt) {
        result.attempts = attempt;
        // Index space: x / h; voxel centres at integer coordinates.
        std::vector<openvdb::Vec3s> points(positions.size());
        for (size_t i = 0; i < positions.size(); ++i)
            points[i] = openvdb::Vec3s(static_cast<float>(positions[i].x() / h),
                                       static_cast<float>(positions[i].y() / h),
                                       static_cast<float>(positions[i].z() / h));
        std::vector<openvdb::Vec3I> faces(triangles.size());
        for (size_t i = 0; i < triangles.size(); ++i)
            faces[i] = openvdb::Vec3I(static_cast<uint32_t>(triangles[i][0]),
                                      static_cast<uint32_t>(triangles[i][1]),
                                      static_cast<uint32_t>(triangles[i][2]));
        const auto transform = openvdb::math::Transform::createLinearTransform(h);
        openvdb::tools::QuadAndTriangleDataAdapter<openvdb::Vec3s, openvdb::Vec3I> adapter(points, faces);
        // Through the base class: the conversion OpenVDB's library instantiates for
        // NullInterrupter (extern template) is used instead of compiling it here again (about
        // 150 s of a release build); wasInterrupted is virtual, so cancelling still works.
        openvdb::util::NullInterrupter& base_interrupter = interrupter;
        openvdb::FloatGrid::Ptr grid = openvdb::tools::meshToVolume<openvdb::FloatGrid>(
            base_interrupter, adapter, *transform, exterior_band, interior_band, 0);
        progress.check();
        const GridBytes bytes = resolution_bytes(*grid);
        const double grid_bytes = bytes.total();
        if (grid_bytes > budget) {
            // The first guess was optimistic: the leaves go with 1 / h^2 (a band around the
            // surface); the parents hardly change.
            const double room = budget - bytes.parents;
            if (room <= 0.0 || attempt == kMaxAttempts)
                throw InputError("option 'proxy.memory_mb' (" + std::to_string(options.memory_mb) +
                                 " MiB) is too small for a volume proxy of this mesh: the grid "
                                 "needs " + std::to_string(grid_bytes / kMiB) + " MiB at voxel " +
                                 std::to_string(h));
            h *= std::sqrt(bytes.leaves / room) * 1.05;
            result.memory_capped = true;
            continue;
        }
        result.grid_mb = grid_bytes / kMiB;

        // Minimum thickness: union with the shell of half-width t/2 around the surface,
        // phi' = min(phi, |phi| - t/2). Where the mesh encloses a volume this moves the surface
        // out by t/2; an open sheet (no inside) becomes a closed shell t thick.
        const float shell = static_cast<float>(half_thickness * h);
        for (auto it = grid->tree().beginValueOn(); it; ++it) {
            const float v = *it;
            it.setValue(std::min(v, std::abs(v) - shell));
        }
        const Extracted extracted = extract(*grid);
        progress.check();
        if (extracted.triangles.empty())
            throw InputError("the volume proxy came out empty (the mesh is smaller than a voxel "
                             "of " + std::to_string(h) + ")");
        result.mesh = largest_piece(extracted, result.pieces_dropped);
        result.voxel_size = h;
        result.closed_manifold = closed_oriented_manifold(result.mesh);
        if (result.closed_manifold) break;
        // A rare ambiguous cell can leave an open or doubled edge; another sampling fixes it.
        if (attempt < kMaxAttempts) h *= 1.07;
    }
    Mesh& m = result.mesh;
    m.triangle_polygon.resize(m.triangles.size());
    std::iota(m.triangle_polygon.begin(), m.triangle_polygon.end(), 0);
    m.polygon_count = m.triangle_count();
    m.stats.components = 1;
    m.stats.closed = result.closed_manifold;
    m.stats.manifold = result.closed_manifold;
    return result;
}

}  // namespace segtransfer::proxy_detail
