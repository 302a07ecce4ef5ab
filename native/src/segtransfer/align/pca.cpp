#include "segtransfer/align/internal.h"
#include "segtransfer/align/nearest.h"
#include "segtransfer/core/errors.h"

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <Eigen/LU>

#include <cmath>
#include <limits>

namespace segtransfer {

const std::array<Eigen::Matrix3d, 24>& axis_rotations() {
    static const std::array<Eigen::Matrix3d, 24> rotations = [] {
        std::array<Eigen::Matrix3d, 24> out;
        const int perms[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
        int n = 0;
        for (const auto& p : perms) {
            for (int signs = 0; signs < 8; ++signs) {
                Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
                for (int row = 0; row < 3; ++row)
                    m(row, p[row]) = (signs >> row) & 1 ? -1.0 : 1.0;
                if (m.determinant() > 0) out[n++] = m;
            }
        }
        ST_ASSERT(n == 24, "there are 24 proper axis rotations");
        return out;
    }();
    return rotations;
}

namespace align_detail {

void check_triangle_indices(const Mesh& mesh, const std::string& which) {
    const int nv = mesh.vertex_count();
    for (int t = 0; t < mesh.triangle_count(); ++t)
        for (int v : mesh.triangles[t])
            if (v < 0 || v >= nv)
                throw InputError(which + " mesh: triangle " + std::to_string(t) +
                                 " refers to vertex " + std::to_string(v) + ", but the mesh has " +
                                 std::to_string(nv) + " vertices");
}

Frame compute_frame(const Mesh& mesh, const std::string& which) {
    if (mesh.triangles.empty())
        throw InputError(which + " mesh has no triangles; it cannot be aligned");
    check_triangle_indices(mesh, which);

    // Moments about the bounding-box centre, so a mesh far from the origin does not lose the
    // covariance to cancellation. For a triangle (a, b, c) of area A:
    //   int x dA = A (a + b + c) / 3,   int x x^T dA = A / 12 (a a^T + b b^T + c c^T + s s^T),
    // with s = a + b + c.
    Vec3 lo = mesh.positions[mesh.triangles[0][0]], hi = lo;
    for (const auto& f : mesh.triangles)
        for (int v : f) {
            lo = lo.cwiseMin(mesh.positions[v]);
            hi = hi.cwiseMax(mesh.positions[v]);
        }
    const Vec3 origin = 0.5 * (lo + hi);
    double area = 0.0;
    Vec3 first = Vec3::Zero();
    Eigen::Matrix3d second = Eigen::Matrix3d::Zero();
    for (const auto& f : mesh.triangles) {
        const Vec3 a = mesh.positions[f[0]] - origin;
        const Vec3 b = mesh.positions[f[1]] - origin;
        const Vec3 c = mesh.positions[f[2]] - origin;
        const double A = 0.5 * (b - a).cross(c - a).norm();
        const Vec3 s = a + b + c;
        area += A;
        first += A / 3.0 * s;
        second += A / 12.0 *
                  (a * a.transpose() + b * b.transpose() + c * c.transpose() + s * s.transpose());
    }
    const double extent = (hi - lo).norm();
    if (!(area > 1e-12 * extent * extent) || !std::isfinite(area))
        throw InputError(which + " mesh has zero surface area (all " +
                         std::to_string(mesh.triangle_count()) +
                         " triangles are degenerate or it is a single point); it cannot be aligned");

    Frame frame;
    frame.area = area;
    const Vec3 mean = first / area;
    Eigen::Matrix3d covariance = second / area - mean * mean.transpose();
    covariance = 0.5 * (covariance + covariance.transpose());
    frame.centroid = mean + origin;
    frame.radius = std::sqrt(std::max(covariance.trace(), 0.0));
    if (!(frame.radius > 0.0))
        throw InputError(which + " mesh has no spatial extent; it cannot be aligned");

    // Eigenvectors by decreasing variance. Their signs and the order of equal eigenvalues are
    // arbitrary; the 24 candidate rotations cover both.
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(covariance);
    const Eigen::Matrix3d v = solver.eigenvectors();
    frame.axes.col(0) = v.col(2);
    frame.axes.col(1) = v.col(1);
    frame.axes.col(2) = v.col(0);
    if (frame.axes.determinant() < 0) frame.axes.col(2) = -frame.axes.col(2);
    return frame;
}

}  // namespace align_detail
}  // namespace segtransfer
