#include "segtransfer/core/mesh.h"

#include <Eigen/Geometry>

#include <limits>

namespace segtransfer {

double triangle_area(const Mesh& mesh, int t) {
    const auto& f = mesh.triangles[t];
    const Vec3& a = mesh.positions[f[0]];
    return 0.5 * (mesh.positions[f[1]] - a).cross(mesh.positions[f[2]] - a).norm();
}

Vec3 triangle_centroid(const Mesh& mesh, int t) {
    const auto& f = mesh.triangles[t];
    return (mesh.positions[f[0]] + mesh.positions[f[1]] + mesh.positions[f[2]]) / 3.0;
}

Vec3 triangle_normal(const Mesh& mesh, int t) {
    const auto& f = mesh.triangles[t];
    const Vec3& a = mesh.positions[f[0]];
    Vec3 n = (mesh.positions[f[1]] - a).cross(mesh.positions[f[2]] - a);
    const double len = n.norm();
    return len > 0 ? Vec3(n / len) : Vec3::Zero();
}

std::vector<double> triangle_areas(const Mesh& mesh) {
    std::vector<double> areas(mesh.triangles.size());
    for (int t = 0; t < mesh.triangle_count(); ++t) areas[t] = triangle_area(mesh, t);
    return areas;
}

std::vector<double> polygon_areas(const Mesh& mesh) {
    std::vector<double> areas(mesh.polygon_count, 0.0);
    for (int t = 0; t < mesh.triangle_count(); ++t)
        areas[mesh.triangle_polygon[t]] += triangle_area(mesh, t);
    return areas;
}

double bounding_box_diagonal(const Mesh& mesh) {
    if (mesh.positions.empty()) return 0.0;
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
    Vec3 hi = -lo;
    for (const Vec3& p : mesh.positions) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
    }
    return (hi - lo).norm();
}

}  // namespace segtransfer
