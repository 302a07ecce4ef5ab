#include "segtransfer/analysis/feature.h"

#include <algorithm>
#include <cmath>

namespace segtransfer {

DihedralFeature compute_dihedral_feature(const Mesh& mesh, const MeshTopology& topo) {
    const int nv = mesh.vertex_count();
    const int nt = mesh.triangle_count();
    std::vector<Vec3> normals(nt);
    for (int t = 0; t < nt; ++t) normals[t] = triangle_normal(mesh, t);
    std::vector<double> sum(nv, 0.0), signed_sum(nv, 0.0);
    std::vector<int> count(nv, 0);
    for (int t = 0; t < nt; ++t) {
        const auto& f = mesh.triangles[t];
        for (int i = 0; i < 3; ++i) {
            const int tn = topo.triangle_neighbors[t][i];
            if (tn < t) continue;  // each interior edge once (and skips -1)
            const Vec3& n0 = normals[t];
            const Vec3& n1 = normals[tn];
            if (n0.squaredNorm() == 0.0 || n1.squaredNorm() == 0.0) continue;
            const double angle = std::acos(std::clamp(n0.dot(n1), -1.0, 1.0));
            // Convex when the far vertex of the neighbour lies below this face's plane.
            const auto& g = mesh.triangles[tn];
            const int far = g[(topo.triangle_neighbor_edge[t][i] + 2) % 3];
            const double side = n0.dot(mesh.positions[far] - mesh.positions[f[i]]);
            const double s = side <= 0.0 ? angle : -angle;
            for (int v : {f[i], f[(i + 1) % 3]}) {
                sum[v] += angle;
                signed_sum[v] += s;
                ++count[v];
            }
        }
    }
    DihedralFeature out;
    out.feature.assign(nv, 0.0);
    out.concavity.assign(nv, 0.0);
    double hi = 0.0;
    for (int v = 0; v < nv; ++v)
        if (count[v] > 0) {
            out.feature[v] = sum[v] / count[v];
            out.concavity[v] = signed_sum[v] / count[v];
            hi = std::max(hi, out.feature[v]);
        }
    if (hi > 0.0)
        for (double& x : out.feature) x /= hi;
    return out;
}

}  // namespace segtransfer
