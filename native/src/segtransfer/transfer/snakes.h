#pragma once
//! \file snakes.h
//! Boundary refinement by snakes (thesis 5.6, after Bischoff et al. 2005): snaxels on mesh
//! vertices and edges move to the candidate of least energy w_f E_feature + (1 - w_f) E_shape,
//! where E_shape compares signed offsets from the fitting plane with the source boundary's and
//! E_feature pulls towards the nearest vertex (within the searching range) whose dihedral feature
//! matches the source's.

#include "segtransfer/analysis/mesh_topology.h"
#include "segtransfer/core/mesh.h"
#include "segtransfer/core/progress.h"
#include "segtransfer/core/report.h"
#include "segtransfer/transfer/cylinder_param.h"

#include <nlohmann/json.hpp>

#include <vector>

namespace segtransfer {

struct SnakeOptions {
    double step = 0.1;               //!< interval between a snaxel and its candidates / mean edge length (thesis: 0.1)
    double search_range = 0.02;      //!< searching range of the feature term / longest geodesic distance of the model (thesis: 0.02)
    double feature_threshold = 0.1;  //!< feature values closer than this are "enough similar" (thesis: 0.1)
    double flat_deviations = 1.0;    //!< flat region: feature within mean +- this x standard deviation (thesis: 1)
    int max_iterations = 300;        //!< bound of snake iterations (warning snake_iteration_bound when hit)
    int reference_samples = 256;     //!< samples of the source boundary's offset and feature along its arc length
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(SnakeOptions, step, search_range, feature_threshold,
                                                flat_deviations, max_iterations, reference_samples)

//! A point on an edge: (1 - t) a + t b; on vertex a when b < 0 (t = 0).
struct Snaxel {
    int a = -1;
    int b = -1;
    double t = 0.0;
};

//! The source boundary as the snake sees it: offset and feature sampled uniformly in arc length
//! from the boundary's start, and the source fitting-plane normal mapped to the target (the target
//! plane's normal is oriented to agree with it).
struct SnakeReference {
    std::vector<double> offset;   //!< signed distance from the source fitting plane / source bounding-box diagonal
    std::vector<double> feature;  //!< dihedral feature of the source surface, [0, 1]
    Vec3 target_normal = Vec3::UnitZ();  //!< orientation of the target fitting plane's normal
};

//! Samples the reference of a closed source vertex loop against its fitting plane (centroid,
//! normal). `target_normal` is the transferred normal (thesis 5.4: N_t = M_t^-1 M_s N_s).
SnakeReference make_snake_reference(const Mesh& source, const std::vector<int>& loop,
                                    const std::vector<double>& source_feature, const Vec3& centroid,
                                    const Vec3& normal, const Vec3& target_normal,
                                    const SnakeOptions& options);

struct SnakeResult {
    std::vector<Snaxel> snaxels;
    std::vector<Vec3> positions;
    int iterations = 0;
    bool converged = false;        //!< no snaxel moved in the last iteration
    double feature_weight = 0.0;   //!< w_f of the last iteration
    double residual = 0.0;         //!< mean snake energy of the snaxels at the end (0 = source matched)
    std::vector<int> nearest_vertices;  //!< per snaxel: the nearer end vertex (seeds for labels_out's snap_loop)
};

Vec3 snaxel_position(const Mesh& mesh, const Snaxel& s);
//! Snaxels from a vertex loop (each on its vertex).
std::vector<Snaxel> snaxels_from_vertices(const std::vector<int>& loop);
//! Snaxels from points inside triangles: each moves onto the nearest edge of its triangle.
std::vector<Snaxel> snaxels_from_points(const Mesh& mesh, const std::vector<SurfacePoint>& points);

//! Evolves the closed snake `initial` on the target. The corresponding source point of snaxel i is
//! the reference at the same arc-length fraction from the start (the caller aligns the starts, by
//! eq. 5.3). `feature` is the target's per-vertex dihedral feature; `geodesic_diameter` the
//! target's longest geodesic distance (0: its bounding-box diagonal). Report: seconds
//! "transfer.snakes", counter snakes.iterations (added); warnings snake_iteration_bound (bound
//! hit), snake_too_short (fewer than 3 snaxels: returned unchanged). Throws CancelledError.
SnakeResult refine_boundary(const Mesh& target, const MeshTopology& topology,
                            const std::vector<double>& feature, const std::vector<Snaxel>& initial,
                            const SnakeReference& reference, double geodesic_diameter,
                            const SnakeOptions& options, const Progress& progress, Report& report);

}  // namespace segtransfer
