#pragma once
// A mesh renumbered at random (the `reorder` defect: vertices and triangles permuted, corners
// rotated) and the map from its vertices back to the original's, for the order-independence
// tests of the analysis, the skeleton and the correspondence.

#include "fixtures/defects.h"
#include "segtransfer/core/mesh.h"
#include "segtransfer/mesh/intake.h"

#include <array>
#include <cstdint>
#include <map>
#include <vector>

namespace segtransfer::test {

struct Renumbered {
    Mesh mesh;
    std::vector<int> original;  //!< vertex of `mesh` -> vertex of the original mesh
};

inline Renumbered renumbered(const Mesh& m, uint32_t seed) {
    fixtures::DefectOptions o;
    o.seed = seed;
    const auto d = fixtures::make_defective(m, std::vector<int>(m.triangle_count(), 0),
                                            fixtures::DefectKind::Reorder, o);
    Report report;
    Renumbered out;
    out.mesh = intake_polygons(d.soup, IntakeOptions{}, report);
    std::map<std::array<double, 3>, int> index;
    for (int v = 0; v < m.vertex_count(); ++v)
        index[{m.positions[v].x(), m.positions[v].y(), m.positions[v].z()}] = v;
    for (const Vec3& p : out.mesh.positions) {
        const auto it = index.find({p.x(), p.y(), p.z()});
        out.original.push_back(it == index.end() ? -1 : it->second);
    }
    return out;
}

}  // namespace segtransfer::test
