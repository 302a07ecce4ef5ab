#include "segtransfer/transfer/thickness.h"

#include "segtransfer/align/embree_scene.h"

#include <Eigen/Geometry>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace segtransfer {

namespace {

// First hit along origin + t d (d unit), t > 0; 0 when nothing is hit.
double ray_distance(const EmbreeScene& scene, const Vec3& origin, const Vec3& d) {
    const EmbreeScene::RayHit hit =
        scene.intersect(origin, d, 1e-6 * scene.diagonal(), 2.0 * scene.diagonal());
    return hit.primitive < 0 ? 0.0 : hit.distance;
}

double signed_volume(const Mesh& mesh) {
    double v = 0;
    for (const auto& f : mesh.triangles)
        v += mesh.positions[f[0]].dot(mesh.positions[f[1]].cross(mesh.positions[f[2]]));
    return v / 6.0;
}

}  // namespace

std::vector<double> triangle_thickness(const Mesh& mesh) {
    std::vector<double> out(mesh.triangles.size(), 0.0);
    if (mesh.triangles.empty()) return out;
    const EmbreeScene scene(mesh.positions, mesh.triangles, nullptr, "build the thickness rays' scene");
    const double inward = signed_volume(mesh) < 0 ? 1.0 : -1.0;
    const double tilt = std::tan(15.0 * 3.14159265358979323846 / 180.0);
    tbb::parallel_for(size_t(0), mesh.triangles.size(), [&](size_t t) {
        const Vec3 n = triangle_normal(mesh, static_cast<int>(t));
        if (n.isZero()) return;
        const Vec3 d = inward * n;
        const Vec3 a = (std::abs(d.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY()).cross(d).normalized();
        const Vec3 c = triangle_centroid(mesh, static_cast<int>(t));
        double hits[3] = {ray_distance(scene, c, d), ray_distance(scene, c, (d + tilt * a).normalized()),
                          ray_distance(scene, c, (d - tilt * a).normalized())};
        std::sort(hits, hits + 3);
        // the median of the hits (a miss counts as none)
        const int first = static_cast<int>(std::find_if(hits, hits + 3, [](double h) { return h > 0; }) - hits);
        if (first < 3) out[t] = hits[(first + 2) / 2];
    });
    return out;
}

ThicknessProfile part_thickness_profile(const Mesh& mesh, const std::vector<double>& thickness,
                                        const std::vector<int>& triangle_labels) {
    std::map<int, std::pair<double, double>> sums;  // part -> (area x ln thickness, area)
    double all = 0, all_area = 0;
    for (size_t t = 0; t < mesh.triangles.size() && t < thickness.size() && t < triangle_labels.size(); ++t) {
        if (triangle_labels[t] < 0 || !(thickness[t] > 0)) continue;
        const double a = triangle_area(mesh, static_cast<int>(t)), l = std::log(thickness[t]);
        auto& s = sums[triangle_labels[t]];
        s.first += a * l;
        s.second += a;
        all += a * l;
        all_area += a;
    }
    ThicknessProfile profile;
    if (!(all_area > 0)) return profile;
    for (const auto& [part, s] : sums)
        if (s.second > 0) profile[part] = s.first / s.second - all / all_area;
    return profile;
}

double thickness_distance(const ThicknessProfile& source, const AreaShares& source_shares,
                          const ThicknessProfile& target) {
    double d = 0;
    for (const auto& [part, value] : source) {
        const auto it = target.find(part);
        const auto share = source_shares.find(part);
        if (it == target.end() || share == source_shares.end()) continue;
        d += share->second * std::abs(value - it->second);
    }
    return d;
}

}  // namespace segtransfer
