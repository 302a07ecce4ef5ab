#include "segtransfer/align/internal.h"
#include "segtransfer/core/errors.h"
#include "segtransfer/core/rotation.h"

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/LU>
#include <Eigen/SVD>
#include <nanoflann.hpp>

#include <cmath>
#include <cstdint>
#include <limits>

namespace segtransfer::align_detail {

// The k-d tree's types are the Impl's own (not in an anonymous namespace: Impl has linkage).
struct PointTree::Impl {
    struct Cloud {
        std::vector<Vec3> points;
        std::size_t kdtree_get_point_count() const { return points.size(); }
        double kdtree_get_pt(std::size_t i, std::size_t d) const { return points[i][d]; }
        template <class Box>
        bool kdtree_get_bbox(Box&) const {
            return false;
        }
    };
    using Tree = nanoflann::KDTreeSingleIndexAdaptor<nanoflann::L2_Simple_Adaptor<double, Cloud>,
                                                     Cloud, 3, std::uint32_t>;

    Cloud cloud;
    std::vector<Vec3> normals;
    std::unique_ptr<Tree> tree;
};

PointTree::PointTree(Samples samples) : impl_(std::make_unique<Impl>()) {
    ST_ASSERT(!samples.points.empty(), "a point tree needs at least one point");
    impl_->cloud.points = std::move(samples.points);
    impl_->normals = std::move(samples.normals);
    impl_->tree = std::make_unique<Impl::Tree>(3, impl_->cloud, nanoflann::KDTreeSingleIndexAdaptorParams(10));
}

PointTree::~PointTree() = default;

int PointTree::nearest(const Vec3& query, double& distance2) const {
    std::uint32_t index = 0;
    distance2 = std::numeric_limits<double>::infinity();
    impl_->tree->knnSearch(query.data(), 1, &index, &distance2);
    return static_cast<int>(index);
}

const std::vector<Vec3>& PointTree::points() const { return impl_->cloud.points; }
const std::vector<Vec3>& PointTree::normals() const { return impl_->normals; }

double chamfer_distance(const PointTree& source, const PointTree& target,
                        const Eigen::Matrix3d& rotation, const Vec3& translation) {
    double to_source = 0.0, to_target = 0.0, d2 = 0.0;
    for (const Vec3& z : target.points()) {
        source.nearest(rotation * z + translation, d2);
        to_source += std::sqrt(d2);
    }
    const Eigen::Matrix3d inverse = rotation.transpose();
    for (const Vec3& y : source.points()) {
        target.nearest(inverse * (y - translation), d2);
        to_target += std::sqrt(d2);
    }
    return 0.5 * (to_source / target.points().size() + to_target / source.points().size());
}

namespace {

// Kabsch: the rotation minimising sum |R z_i + t - y_match(i)|^2, det = +1.
void kabsch_step(const std::vector<Vec3>& z, const std::vector<Vec3>& y,
                 const std::vector<int>& match, IcpResult& r) {
    const std::size_t n = z.size();
    Vec3 mean_z = Vec3::Zero(), mean_y = Vec3::Zero();
    for (std::size_t i = 0; i < n; ++i) {
        mean_z += z[i];
        mean_y += y[match[i]];
    }
    mean_z /= static_cast<double>(n);
    mean_y /= static_cast<double>(n);
    Eigen::Matrix3d h = Eigen::Matrix3d::Zero();
    for (std::size_t i = 0; i < n; ++i) h += (y[match[i]] - mean_y) * (z[i] - mean_z).transpose();
    r.rotation = nearest_proper_rotation(h);
    r.translation = mean_y - r.rotation * mean_z;
}

// Point-to-plane (Chen & Medioni): minimise sum ((p_i + w x p_i + v - y_i) . n_i)^2 over the
// small rotation w and translation v, p_i = R z_i + t; then R <- exp(w) R, t <- exp(w) t + v.
// A tiny ridge keeps directions the surface does not constrain (a sphere's rotations, a
// plane's sliding) where they are instead of letting them run off.
void point_to_plane_step(const std::vector<Vec3>& z, const std::vector<Vec3>& y,
                         const std::vector<Vec3>& normals, const std::vector<int>& match,
                         IcpResult& r) {
    Eigen::Matrix<double, 6, 6> a = Eigen::Matrix<double, 6, 6>::Zero();
    Eigen::Matrix<double, 6, 1> b = Eigen::Matrix<double, 6, 1>::Zero();
    for (std::size_t i = 0; i < z.size(); ++i) {
        const Vec3 p = r.rotation * z[i] + r.translation;
        const Vec3& n = normals[match[i]];
        Eigen::Matrix<double, 6, 1> j;
        j << p.cross(n), n;
        const double residual = (p - y[match[i]]).dot(n);
        a += j * j.transpose();
        b -= residual * j;
    }
    a.diagonal().array() += 1e-9 * a.trace() + 1e-12;
    const Eigen::Matrix<double, 6, 1> x = a.ldlt().solve(b);
    const Vec3 w = x.head<3>();
    const double angle = w.norm();
    const Eigen::Matrix3d step =
        angle > 0 ? Eigen::AngleAxisd(angle, w / angle).toRotationMatrix()
                  : Eigen::Matrix3d::Identity();
    r.rotation = step * r.rotation;
    r.translation = step * r.translation + x.tail<3>();
    // Re-orthonormalise against drift.
    Eigen::JacobiSVD<Eigen::Matrix3d> svd(r.rotation, Eigen::ComputeFullU | Eigen::ComputeFullV);
    r.rotation = svd.matrixU() * svd.matrixV().transpose();
}

}  // namespace

IcpResult run_icp(const PointTree& source, const PointTree& target, const IcpResult& start,
                  int max_iterations, double tolerance, IcpMetric metric) {
    ST_ASSERT(metric != IcpMetric::point_to_plane ||
                  source.normals().size() == source.points().size(),
              "point-to-plane ICP needs a normal per source sample");
    IcpResult result;
    result.rotation = start.rotation;
    result.translation = start.translation;
    const auto& z = target.points();
    const auto& y = source.points();
    const std::size_t n = z.size();
    std::vector<int> match(n);
    double previous_rms = std::numeric_limits<double>::infinity();
    bool converged = false;
    for (int it = 0; it < max_iterations; ++it) {
        double sum2 = 0.0, d2 = 0.0;
        for (std::size_t i = 0; i < n; ++i) {
            match[i] = source.nearest(result.rotation * z[i] + result.translation, d2);
            sum2 += d2;
        }
        const double rms = std::sqrt(sum2 / n);
        if (std::abs(previous_rms - rms) < tolerance) {
            converged = true;
            break;
        }
        previous_rms = rms;
        if (metric == IcpMetric::point_to_point)
            kabsch_step(z, y, match, result);
        else
            point_to_plane_step(z, y, source.normals(), match, result);
        result.iterations = it + 1;
    }
    result.hit_limit = max_iterations > 0 && !converged;
    result.chamfer = chamfer_distance(source, target, result.rotation, result.translation);
    return result;
}

}  // namespace segtransfer::align_detail
