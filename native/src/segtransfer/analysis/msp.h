#pragma once
//! \file msp.h
//! Minimum slice perimeter (thesis 3.1): for a vertex p, the shortest closed contour of the
//! planar slices through p that contain p's normal. Each contour is traced across faces from p
//! (the mesh is never intersected as a whole), and a trace stops as soon as it is longer than
//! the best contour found so far for that vertex.

#include "segtransfer/analysis/mesh_topology.h"
#include "segtransfer/core/mesh.h"
#include "segtransfer/core/progress.h"
#include "segtransfer/core/report.h"

#include <limits>
#include <vector>

namespace segtransfer {

//! One slice of the mesh through vertex v.
struct SliceContour {
    double perimeter = std::numeric_limits<double>::infinity();  //!< closed contour through v
    //! Distance from v along its inward normal to the far side of the same contour (the
    //! local thickness in that slice); +inf when the inward line leaves the contour unmet.
    double depth = std::numeric_limits<double>::infinity();
    //! Radius of the largest disc in the slice plane whose centre is on v's inward normal and
    //! whose circle passes through v (contour points within a quarter of the MSP radius of v
    //! ignored): the local thickness where the MSP slice is much longer than thick (tips, plates).
    double inscribed = std::numeric_limits<double>::infinity();
    bool open = false;  //!< the contour ran into a hole (boundary or non-manifold edge)
    long steps = 0;     //!< triangles crossed while tracing
};

//! Traces the slice of the plane through vertex v with unit normal `plane_normal` (which must
//! be perpendicular to v's normal). Where several loops meet at v (a saddle) the shortest is
//! returned. A trace longer than `give_up_after` stops early (perimeter stays +inf).
SliceContour trace_slice(const Mesh& mesh, const MeshTopology& topo, int v, const Vec3& plane_normal,
                         double give_up_after = std::numeric_limits<double>::infinity());

//! Per-vertex MSP values.
struct MspValues {
    std::vector<double> perimeter;    //!< MSP (mesh units); see compute_msp for unresolved vertices
    std::vector<double> depth;        //!< inward thickness in the minimum slice (+inf: not found)
    std::vector<double> inscribed;    //!< inscribed disc radius in the minimum slice (see SliceContour)
    std::vector<Vec3> plane_normal;   //!< normal of the minimum slice plane (zero if unresolved)
    int open_vertices = 0;            //!< vertices where some slice ran into a hole
    int unresolved_vertices = 0;      //!< vertices without any closed slice (value filled in)
    long steps = 0;                   //!< triangles crossed by all traces (the cost)
    int traced_vertices = 0;          //!< vertices whose slices were traced over all directions
    int guided_vertices = 0;          //!< vertices traced over their neighbours' minimum planes only
};

//! MSP of every vertex with `directions` planes rotated about the normal in steps of
//! 180 / directions degrees (the first plane is fixed by the vertex's first neighbour, so the
//! result does not change under rigid motions or scaling). A slice that runs into a hole of
//! an open mesh does not count; a vertex all of whose slices do is "unresolved" and takes the
//! mean of resolved neighbours (growing inwards from them, report code `msp_unresolved`).
//! With skip_hops = k > 0 only a maximal set of vertices more than k edges apart is traced
//! (about 1/4 of them for k = 1, 1/10 for k = 2). The others, layer by layer outwards from the
//! traced ones, are then either traced too over only the minimum planes of their ring
//! neighbours that have one (`guided`; all directions where none of those closes), or take the
//! mean of their traced neighbours (breadth first). Runs in parallel; CancelledError when
//! cancelled.
MspValues compute_msp(const Mesh& mesh, const MeshTopology& topo, int directions,
                      const Progress& progress, Report& report, int skip_hops = 0,
                      bool guided = false);

//! The skip_hops analyse_surface uses: `requested` when >= 0, else 0 below 1000 vertices, 1
//! below 60000, 2 above.
int msp_skip_hops_for(int vertex_count, int requested);

}  // namespace segtransfer
