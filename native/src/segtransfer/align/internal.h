#pragma once
//! \file internal.h
//! Private to the align stage (not installed, not included by nearest.h): the normalised frame,
//! the sample kd-tree, ICP and the closest-point surface index. No Embree or nanoflann types.

#include "segtransfer/core/mesh.h"

#include <Eigen/Core>

#include <array>
#include <memory>
#include <string>
#include <vector>

namespace segtransfer::align_detail {

//! Normalised PCA frame of a surface: y = axes^T (x - centroid) / radius.
struct Frame {
    Vec3 centroid = Vec3::Zero();                     //!< area-weighted surface centroid
    double radius = 1.0;                              //!< RMS distance of the surface to it
    Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();  //!< PCA axes as columns, det = +1
    double area = 0.0;                                //!< total surface area

    Vec3 to_frame(const Vec3& x) const { return axes.transpose() * (x - centroid) / radius; }
};

//! Checks the mesh can be aligned (triangles present, indices in range, positive area) and
//! computes its frame from the exact surface moments. `which` ("source", "target") names the
//! mesh in InputError messages.
Frame compute_frame(const Mesh& mesh, const std::string& which);

//! Throws InputError when a triangle refers to a vertex that does not exist.
void check_triangle_indices(const Mesh& mesh, const std::string& which);

//! Area-uniform surface samples with the unit normal of the triangle each lies on.
struct Samples {
    std::vector<Vec3> points;
    std::vector<Vec3> normals;
};
//! The sampler behind sample_surface(), keeping normals.
Samples sample_surface_with_normals(const Mesh& mesh, int count, int seed);

//! kd-tree over a fixed point set (nanoflann), with an optional normal per point.
class PointTree {
public:
    explicit PointTree(Samples samples);
    ~PointTree();
    PointTree(const PointTree&) = delete;
    PointTree& operator=(const PointTree&) = delete;

    //! Index of the nearest point; `distance2` receives the squared distance.
    int nearest(const Vec3& query, double& distance2) const;
    const std::vector<Vec3>& points() const;
    const std::vector<Vec3>& normals() const;

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
};

//! One ICP run: maps target-frame points onto source-frame points, y = rotation * z + translation.
struct IcpResult {
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
    Vec3 translation = Vec3::Zero();
    double chamfer = 0.0;    //!< symmetric chamfer distance (mean of both directions' means)
    int iterations = 0;      //!< rigid updates done
    bool hit_limit = false;  //!< stopped by the iteration bound, not by the tolerance
};

enum class IcpMetric {
    point_to_point,  //!< Kabsch on nearest samples: wide basin, linear convergence
    point_to_plane,  //!< linearised point-to-plane on the source normals: fast near a solution
};

//! ICP from (rotation, translation) of `start` with nearest-sample correspondences, then the
//! symmetric chamfer distance between the two sample sets. point_to_plane needs source normals.
IcpResult run_icp(const PointTree& source, const PointTree& target, const IcpResult& start,
                  int max_iterations, double tolerance, IcpMetric metric);

//! Symmetric chamfer distance of the sample sets under y = rotation * z + translation.
double chamfer_distance(const PointTree& source, const PointTree& target,
                        const Eigen::Matrix3d& rotation, const Vec3& translation);

//! Exact closest point on a set of triangles (Embree BVH + point query).
class SurfaceIndex {
public:
    //! Indexes `triangle_ids` (indices into `triangles`) of the surface.
    SurfaceIndex(const std::vector<Vec3>& positions,
                 const std::vector<std::array<int, 3>>& triangles,
                 std::vector<int> triangle_ids);
    ~SurfaceIndex();
    SurfaceIndex(const SurfaceIndex&) = delete;
    SurfaceIndex& operator=(const SurfaceIndex&) = delete;

    struct Hit {
        int triangle = -1;            //!< index into the mesh's triangles
        Vec3 point = Vec3::Zero();    //!< closest point on it
        double distance2 = 0.0;       //!< squared distance to the query
    };
    //! Closest indexed triangle to p (ties: the lowest triangle index). `hint`, an indexed
    //! triangle likely to be close (the previous query's answer), only bounds the search
    //! and never changes the answer. Thread-safe.
    Hit closest(const Vec3& p, int hint = -1) const;

    struct Impl;

private:
    std::unique_ptr<Impl> impl_;
};

}  // namespace segtransfer::align_detail
