#include "segtransfer/analysis/surface_functions.h"

#include "segtransfer/analysis/agd.h"
#include "segtransfer/analysis/canonical_order.h"
#include "segtransfer/analysis/feature.h"
#include "segtransfer/analysis/msp.h"
#include "segtransfer/analysis/msp_gradient.h"
#include "segtransfer/core/errors.h"

#include <tbb/task_group.h>

#include <algorithm>
#include <stdexcept>
#include <string>

namespace segtransfer {

namespace {

// analyse_surface's `after_msp`, run on another task while the caller goes on. wait() rethrows
// its exception; the destructor waits too (ignoring it) when the caller leaves by an exception,
// so the task never outlives what it reads.
class AfterMspTask {
public:
    explicit AfterMspTask(const AfterMsp& hook) : hook_(hook) {}
    AfterMspTask(const AfterMspTask&) = delete;
    AfterMspTask& operator=(const AfterMspTask&) = delete;
    ~AfterMspTask() {
        if (!running_) return;
        try {
            group_.wait();
        } catch (...) {  // the caller's own exception is already on its way
        }
    }
    void start(const Mesh& working, const SurfaceFunctions& so_far) {
        if (!hook_) return;
        running_ = true;
        group_.run([this, &working, &so_far] { hook_(working, so_far); });
    }
    void wait() {
        if (!running_) return;
        running_ = false;
        group_.wait();
    }

private:
    const AfterMsp& hook_;
    tbb::task_group group_;
    bool running_ = false;
};

// The MSP and its gradient of `mesh` as it is numbered, into `out` (whose topology, normals
// and areas are those of `mesh`); `after` is started between the two.
void analyse_msp(const Mesh& mesh, const AnalysisOptions& options, const Progress& progress,
                 Report& report, SurfaceFunctions& out, AfterMspTask& after) {
    const MeshTopology& topo = out.topology;
    progress.report(0.0, "MSP");
    const int hops = std::max(
        0, msp_skip_hops_for(mesh.vertex_count(), options.msp_skip_hops) + options.msp_skip_hops_offset);
    {
        StageTimer timer(report, "analysis.msp");
        MspValues msp = compute_msp(mesh, topo, options.slice_directions, progress, report, hops,
                                     options.msp_guided);
        report.set_counter("analysis.msp_traced_vertices", msp.traced_vertices);
        report.set_counter("analysis.msp_guided_vertices", msp.guided_vertices);
        out.msp = std::move(msp.perimeter);
        out.msp_depth = std::move(msp.depth);
        out.msp_inscribed = std::move(msp.inscribed);
        report.set_counter("analysis.msp_open_vertices", msp.open_vertices);
        report.set_counter("analysis.msp_unresolved_vertices", msp.unresolved_vertices);
        report.set_counter("analysis.msp_steps", static_cast<double>(msp.steps));
    }
    after.start(mesh, out);
    progress.report(0.6, "MSP gradient");
    {
        StageTimer timer(report, "analysis.msp_gradient");
        // Evaluated at spaced vertices only where the ball spans at least three mean edges per
        // hop of the spacing (large meshes), and never more sparsely than the MSP itself.
        const double radius = options.gradient_radius * topo.bbox_diagonal;
        const int gradient_hops =
            topo.mean_edge_length > 0.0
                ? std::clamp(static_cast<int>(radius / (3.0 * topo.mean_edge_length)), 0, hops)
                : 0;
        report.set_counter("analysis.msp_gradient_skip_hops", gradient_hops);
        out.msp_gradient = compute_msp_gradient(mesh, topo, out.msp, radius, progress, gradient_hops);
    }
}

// The functions of `mesh` as it is numbered (greedy choices follow the vertex order).
SurfaceFunctions analyse_in_order(const Mesh& mesh, const AnalysisOptions& options,
                                  const Progress& progress, Report& report,
                                  const AfterMsp& after_msp) {
    SurfaceFunctions out;
    AfterMspTask after(after_msp);
    {
        StageTimer timer(report, "analysis.topology");
        out.topology = build_topology(mesh);
    }
    const MeshTopology& topo = out.topology;
    out.normals = topo.vertex_normals;
    out.vertex_areas = topo.vertex_areas;
    int degenerate = 0;
    for (int v = 0; v < mesh.vertex_count(); ++v)
        if (topo.vertex_normals[v].squaredNorm() == 0.0) ++degenerate;
    if (degenerate > 0)
        report.warn("analysis_degenerate_normals",
                    std::to_string(degenerate) +
                        " vertices have no normal (isolated, or only in zero-area faces)",
                    "mesh");
    analyse_msp(mesh, options, progress, report, out, after);
    progress.report(0.7, "AGD");
    {
        StageTimer timer(report, "analysis.agd");
        out.agd_raw = compute_agd(mesh, topo, options.agd_samples, progress);
        out.agd = out.agd_raw;
        normalise_unit_range(out.agd);
    }
    {
        StageTimer timer(report, "analysis.feature");
        DihedralFeature f = compute_dihedral_feature(mesh, topo);
        out.feature = std::move(f.feature);
        out.concavity = std::move(f.concavity);
    }
    report.set_counter("analysis.vertices", mesh.vertex_count());
    report.set_counter("analysis.components", topo.component_count);
    after.wait();
    progress.report(1.0, "analysis done");
    return out;
}

// `earlier` with its MSP and gradient computed anew by `options` (see analyse_surface).
SurfaceFunctions reanalyse_msp(const Mesh& mesh, const AnalysisOptions& options,
                               const Progress& progress, Report& report,
                               const SurfaceFunctions& earlier, const AfterMsp& after_msp) {
    const int n = mesh.vertex_count();
    if (earlier.canonical != options.canonical_order ||
        (options.canonical_order && earlier.canonical_start != options.canonical_start) ||
        static_cast<int>(earlier.agd.size()) != n ||
        static_cast<int>(earlier.topology.vertex_normals.size()) != n)
        throw std::logic_error("analyse_surface: the earlier analysis is of another mesh or numbering");
    SurfaceFunctions out = earlier;
    // In the numbering `earlier` worked in: the mesh's own, or the canonical one kept with it
    // (its mesh and topology).
    const CanonicalWorking* w = out.working.get();
    SurfaceFunctions c;
    if (w) {
        c.topology = w->topology;
        c.normals = c.topology.vertex_normals;
        c.vertex_areas = c.topology.vertex_areas;
    }
    AfterMspTask after(after_msp);
    analyse_msp(w ? w->mesh : mesh, options, progress, report, w ? c : out, after);
    after.wait();
    if (w) {
        out.msp = to_mesh_order(c.msp, w->order);
        out.msp_depth = to_mesh_order(c.msp_depth, w->order);
        out.msp_inscribed = to_mesh_order(c.msp_inscribed, w->order);
        out.msp_gradient = to_mesh_order(c.msp_gradient, w->order);
    }
    progress.report(1.0, "analysis done");
    return out;
}

}  // namespace

SurfaceFunctions analyse_surface(const Mesh& mesh, const AnalysisOptions& options,
                                 const Progress& progress, Report& report,
                                 const SurfaceFunctions* earlier, const AfterMsp& after_msp) {
    if (mesh.triangle_count() == 0 || mesh.vertex_count() == 0)
        throw InputError("analysis: the mesh has no triangles");
    if (options.slice_directions < 1 || options.slice_directions > 360)
        throw InputError("option 'analysis.slice_directions' must be in [1, 360], got " +
                         std::to_string(options.slice_directions));
    if (!(options.gradient_radius > 0.0))
        throw InputError("option 'analysis.gradient_radius' must be positive");
    if (options.canonical_start < 0 || options.canonical_start > 2)
        throw InputError("option 'analysis.canonical_start' must be 0, 1 or 2, got " +
                         std::to_string(options.canonical_start));
    if (earlier) return reanalyse_msp(mesh, options, progress, report, *earlier, after_msp);
    // With canonical_order the functions are computed on the mesh in its canonical numbering
    // (identity when it is numbered so already) and put back in the mesh's order: the sampling
    // choices (traced MSP vertices, AGD sources, slice frames) and every floating-point sum then
    // follow the geometry, not the file's vertex and triangle order. Else in the mesh's own.
    CanonicalOrder order =
        options.canonical_order ? canonical_order(mesh, options.canonical_start) : CanonicalOrder{};
    SurfaceFunctions out;
    if (order.identity) {
        out = analyse_in_order(mesh, options, progress, report, after_msp);
    } else {
        auto working = std::make_shared<CanonicalWorking>();
        working->mesh = renumber_mesh(mesh, order);
        working->order = std::move(order);
        SurfaceFunctions c = analyse_in_order(working->mesh, options, progress, report, after_msp);
        out = renumber_functions(c, working->order, false, mesh);
        working->topology = std::move(c.topology);
        out.working = std::move(working);
    }
    out.canonical = options.canonical_order;
    out.canonical_start = options.canonical_order ? options.canonical_start : 0;
    return out;
}

SurfaceFunctions renumber_functions(const SurfaceFunctions& f, const CanonicalOrder& order,
                                    bool to_canonical, const Mesh& renumbered,
                                    const MeshTopology* topology) {
    auto permute = [&](const auto& values) {
        return to_canonical ? to_canonical_order(values, order) : to_mesh_order(values, order);
    };
    SurfaceFunctions out;
    out.canonical = f.canonical;
    out.canonical_start = f.canonical_start;
    out.msp = permute(f.msp);
    out.msp_depth = permute(f.msp_depth);
    out.msp_inscribed = permute(f.msp_inscribed);
    out.msp_gradient = permute(f.msp_gradient);
    out.agd = permute(f.agd);
    out.agd_raw = permute(f.agd_raw);
    out.feature = permute(f.feature);
    out.concavity = permute(f.concavity);
    out.normals = permute(f.normals);
    out.vertex_areas = permute(f.vertex_areas);
    out.topology = topology ? *topology : build_topology(renumbered);
    return out;
}

}  // namespace segtransfer
