#pragma once
//! \file surface_functions.h
//! The analysis stage (thesis chapter 3): per-vertex MSP, MSP gradient, AGD and dihedral
//! feature, computed once per mesh and used by the skeleton, correspondence and transfer.

#include "segtransfer/analysis/canonical_order.h"
#include "segtransfer/analysis/mesh_topology.h"
#include "segtransfer/core/mesh.h"
#include "segtransfer/core/progress.h"
#include "segtransfer/core/report.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <vector>

namespace segtransfer {

struct AnalysisOptions {
    int slice_directions = 16;     //!< MSP slice planes per vertex, 180/n degrees apart (thesis 3.1)
    double gradient_radius = 0.02; //!< MSP gradient neighbourhood radius / bounding-box diagonal (3.2)
    int agd_samples = 48;          //!< AGD geodesic sources (farthest-point sampled); 0 = exact
    int msp_skip_hops = -1;        //!< MSP traced over all slice_directions at vertices more than this many edges apart only (see msp_guided for the others); 0 = every vertex; -1 = by size (0 below 1000 vertices, 1 below 60k, else 2)
    int msp_skip_hops_offset = 0;  //!< added to the hops msp_skip_hops gives (by size or as set; the sum at least 0): the second opinion's later draws (skeleton_transfer.draws) trace more widely spaced vertices, a cheaper and different sample of the same surface
    bool msp_guided = false;       //!< with msp_skip_hops > 0, the vertices between the fully traced ones are traced too, over only the minimum slice planes of their ring neighbours already done (about 2 planes instead of slice_directions; all of them where none closes), instead of taking their traced neighbours' mean: closer to tracing every vertex, at about twice the MSP time of the mean (docs/stages/analysis.md)
    bool canonical_order = false;  //!< analyse (and extract the skeleton) on the mesh numbered from an extremity along the surface (canonical_order.h): the result no longer depends on the vertex and face order of the file
    int canonical_start = 0;       //!< with canonical_order, the numbering: 0 = from the vertex farthest from the centroid, 1 = from the vertex farthest by edge paths from that one, 2 = 0's order under a fixed pseudo-random permutation (canonical_order.h)
    bool geometric_draws = false;  //!< the analyses of the realizations (correspondence draws) in two numberings that follow the geometry (canonical_start 0 for even draws, 2 for odd ones) instead of canonical start 0 and the file's order: the whole skeleton chain no longer depends on how the file numbers the mesh (docs/stages/skeleton.md, "Vertex and face order")
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(AnalysisOptions, slice_directions, gradient_radius,
                                                agd_samples, msp_skip_hops, msp_skip_hops_offset,
                                                msp_guided,
                                                canonical_order, canonical_start, geometric_draws)

//! The mesh in the canonical numbering a canonical analysis worked in (when that is not the
//! mesh's own), with its topology: kept with the functions so that the skeleton extraction and
//! a later analysis reusing them (analyse_surface's `earlier`) do not number and build it again.
struct CanonicalWorking {
    CanonicalOrder order;
    Mesh mesh;
    MeshTopology topology;
};

//! Per-vertex functions of one mesh; every vector has one entry per mesh vertex.
struct SurfaceFunctions {
    std::vector<double> msp;           //!< minimum slice perimeter, mesh units (3.1)
    std::vector<double> msp_depth;     //!< inward thickness in the minimum slice (+inf: none)
    std::vector<double> msp_inscribed; //!< inscribed disc radius of the minimum slice (msp.h)
    std::vector<double> msp_gradient;  //!< MSP gradient magnitude, dimensionless (3.2)
    std::vector<double> agd;           //!< average geodesic distance normalised to [0, 1]
    std::vector<double> agd_raw;       //!< the same in mesh units
    std::vector<double> feature;       //!< mean dihedral angle of the vertex's edges, [0, 1]
    std::vector<double> concavity;     //!< mean signed dihedral angle, radians (< 0: concave)
    std::vector<Vec3> normals;         //!< unit outward vertex normals (angle weighted)
    std::vector<double> vertex_areas;  //!< a third of the area of the vertex's triangles
    MeshTopology topology;             //!< adjacency of the mesh (in its own numbering)
    bool canonical = false;            //!< computed on the canonical numbering (AnalysisOptions::canonical_order); extract_skeleton then uses it too
    int canonical_start = 0;           //!< with `canonical`, its start (AnalysisOptions::canonical_start)
    std::shared_ptr<const CanonicalWorking> working;  //!< with `canonical`, that numbering, unless it is the mesh's own (null)

    //! Radius of the circle whose perimeter is the MSP of v.
    double msp_radius(int v) const { return msp[v] / (2.0 * M_PI); }
    //! The MSP radius, capped by the slice's inscribed disc where the minimum slice is much
    //! longer than thick (at tips and on flat parts): how far v is from the skeleton.
    double local_radius(int v) const { return std::min(msp_radius(v), msp_inscribed[v]); }
};

//! `f` with every per-vertex function permuted by `order`: into the canonical numbering
//! (`to_canonical`) or back into the mesh's; the topology is built from `renumbered`, the mesh
//! in the numbering of the result, unless `topology` (of `renumbered`) is given. `working` is
//! not carried over.
SurfaceFunctions renumber_functions(const SurfaceFunctions& f, const CanonicalOrder& order,
                                    bool to_canonical, const Mesh& renumbered,
                                    const MeshTopology* topology = nullptr);

//! Computes every function. Report: seconds under "analysis.topology", "analysis.msp",
//! "analysis.msp_gradient", "analysis.agd", "analysis.feature"; warnings msp_open_contour,
//! msp_unresolved, analysis_degenerate_normals. Throws InputError for a mesh without
//! triangles, CancelledError when cancelled.
//!
//! With `earlier` (analyse_surface of the same mesh with the same canonical_order and
//! agd_samples, other MSP options), only the MSP and its gradient are computed: the topology,
//! normals, areas, AGD and dihedral feature do not depend on the MSP options and are copied,
//! so the result is the same as without `earlier` (std::logic_error when `earlier` is of
//! another mesh or numbering).
//!
//! `after_msp`, when given, is called once the MSP is known, with the mesh in the numbering the
//! functions are computed in (its canonical one with canonical_order) and the functions so far
//! in that numbering (topology, normals, vertex_areas, msp, msp_depth, msp_inscribed); it runs
//! on another task while the MSP gradient, AGD and dihedral feature are computed, so it must
//! only read them and must not touch `report` or report progress (checking for cancellation is
//! fine). analyse_surface returns after it; its exception, if any, is rethrown.
using AfterMsp = std::function<void(const Mesh& working, const SurfaceFunctions& so_far)>;
SurfaceFunctions analyse_surface(const Mesh& mesh, const AnalysisOptions& options,
                                 const Progress& progress, Report& report,
                                 const SurfaceFunctions* earlier = nullptr,
                                 const AfterMsp& after_msp = {});

}  // namespace segtransfer
