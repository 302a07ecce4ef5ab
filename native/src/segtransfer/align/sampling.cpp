#include "segtransfer/align/internal.h"
#include "segtransfer/align/nearest.h"
#include "segtransfer/core/errors.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>

namespace segtransfer {

std::vector<Vec3> sample_surface(const Mesh& mesh, int count, int seed) {
    return align_detail::sample_surface_with_normals(mesh, count, seed).points;
}

namespace align_detail {

Samples sample_surface_with_normals(const Mesh& mesh, int count, int seed) {
    if (count <= 0) return {};
    std::vector<double> cdf(mesh.triangles.size());
    double total = 0.0;
    for (int t = 0; t < mesh.triangle_count(); ++t) {
        total += triangle_area(mesh, t);
        cdf[t] = total;
    }
    if (!(total > 0.0)) throw InputError("cannot sample a mesh with zero surface area");

    // Stratified along the area CDF: sample i falls in [i, i+1) / count of the total area, so
    // every region gets its share and any every-k-th subset is itself well spread. mt19937_64
    // with generate_canonical is specified exactly by the standard, so samples are the same on
    // every platform.
    std::mt19937_64 rng(static_cast<std::uint64_t>(seed));
    auto uniform = [&rng] { return std::generate_canonical<double, 53>(rng); };
    Samples samples;
    samples.points.reserve(count);
    samples.normals.reserve(count);
    for (int i = 0; i < count; ++i) {
        const double x = (i + uniform()) / count * total;
        const auto it = std::upper_bound(cdf.begin(), cdf.end(), x);
        const int t = static_cast<int>(
            std::min<std::ptrdiff_t>(it - cdf.begin(), mesh.triangle_count() - 1));
        const auto& f = mesh.triangles[t];
        const double s = std::sqrt(uniform());
        const double r = uniform();
        samples.points.push_back((1.0 - s) * mesh.positions[f[0]] +
                                 s * (1.0 - r) * mesh.positions[f[1]] + s * r * mesh.positions[f[2]]);
        samples.normals.push_back(triangle_normal(mesh, t));
    }
    return samples;
}

}  // namespace align_detail

}  // namespace segtransfer
