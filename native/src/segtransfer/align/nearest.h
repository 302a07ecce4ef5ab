#pragma once
//! \file nearest.h
//! The baseline: rigid alignment (normalise, 24 proper PCA rotations, ICP, symmetric chamfer)
//! and nearest-surface-point label transfer.

#include "segtransfer/core/mesh.h"
#include "segtransfer/core/progress.h"
#include "segtransfer/core/report.h"

#include <nlohmann/json.hpp>

#include <Eigen/Core>
#include <array>
#include <memory>
#include <vector>

namespace segtransfer {

struct AlignOptions {
    int samples = 2000;          //!< area-uniform surface samples per mesh for ICP and chamfer
    int icp_iterations = 30;     //!< ICP iterations per candidate rotation (bound)
    double icp_tolerance = 1e-6; //!< stop ICP when the RMS change (in normalised units) is below
    int seed = 1;                //!< sampling seed (results are deterministic)
    int coarse_samples = 250;    //!< samples (a subset of `samples`) with which all 24 rotations
                                 //!< are screened by point-to-point ICP and chamfer
    int refine_candidates = 3;   //!< best screened rotations refined by point-to-plane ICP on
                                 //!< all samples; 24 refines every rotation fully
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(AlignOptions, samples, icp_iterations,
                                                icp_tolerance, seed, coarse_samples,
                                                refine_candidates)

//! x_source = scale * rotation * x_target + translation.
struct RigidAlignment {
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
    Eigen::Vector3d translation = Eigen::Vector3d::Zero();
    double scale = 1.0;
    double chamfer = 0.0;    //!< symmetric chamfer distance after alignment, normalised units
    int rotation_index = 0;  //!< which of the 24 PCA rotations won
};

//! A source prepared once for many targets (normalisation, samples, kd-tree, closest-point
//! structure). Thread-safe for concurrent queries once built.
class NearestSource {
public:
    NearestSource(const Mesh& source, const std::vector<int>& triangle_labels,
                  const AlignOptions& options);
    ~NearestSource();
    NearestSource(const NearestSource&) = delete;
    NearestSource& operator=(const NearestSource&) = delete;

    //! Aligns target to the source: the refined candidate with the smallest chamfer.
    RigidAlignment align(const Mesh& target, const Progress& progress, Report& report) const;
    //! Every refined candidate (`refine_candidates` of them), smallest chamfer first; the first
    //! is what `align` returns. Report data "align" describes the first.
    std::vector<RigidAlignment> align_candidates(const Mesh& target, const Progress& progress,
                                                 Report& report) const;
    //! Per-target-triangle labels: each target triangle takes the label of the source triangle
    //! whose surface is closest to its (aligned) centroid.
    std::vector<int> transfer(const Mesh& target, const RigidAlignment& alignment,
                              const Progress& progress, Report& report) const;

    //! The labelled source triangle whose surface is closest to `point` (source coordinates),
    //! by an exact closest-point-on-triangle query; `closest` receives the closest point.
    int closest_labelled_triangle(const Vec3& point, Vec3* closest = nullptr) const;

    struct Impl;

private:
    std::unique_ptr<Impl> impl_;
};

//! The 24 proper rotations that map the coordinate axes onto themselves (axis permutations with
//! sign flips, det = +1); index 0 is the identity.
const std::array<Eigen::Matrix3d, 24>& axis_rotations();

//! Closest point of triangle (a, b, c) to p (Ericson, Real-Time Collision Detection, 5.1.5);
//! exact for degenerate triangles too.
Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

//! `count` points on the surface, uniform by area (stratified along the area CDF) and
//! deterministic for a given seed. The mesh must have positive area.
std::vector<Vec3> sample_surface(const Mesh& mesh, int count, int seed);

}  // namespace segtransfer
