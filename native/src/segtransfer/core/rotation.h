#pragma once
//! \file rotation.h
//! The proper rotation nearest to a 3x3 matrix (the orthogonal polar factor with det = +1),
//! which is the Kabsch / Procrustes solution when the matrix is a cross-covariance.

#include <Eigen/Core>
#include <Eigen/SVD>

namespace segtransfer {

//! R = U D V^T with h = U S V^T and D = diag(1, 1, det(U V^T)): the rotation maximising
//! trace(R^T h), i.e. minimising sum w_i |R p_i - q_i|^2 for h = sum w_i q_i p_i^T.
inline Eigen::Matrix3d nearest_proper_rotation(const Eigen::Matrix3d& h) {
    const Eigen::JacobiSVD<Eigen::Matrix3d> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Eigen::Matrix3d d = Eigen::Matrix3d::Identity();
    if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0) d(2, 2) = -1.0;
    return svd.matrixU() * d * svd.matrixV().transpose();
}

}  // namespace segtransfer
