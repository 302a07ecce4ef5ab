#pragma once
// The intake the proxy tests give the defective meshes (fixtures/defects.h): non-manifold input
// is allowed unless a test asks otherwise.

#include "segtransfer/core/report.h"
#include "segtransfer/mesh/intake.h"

namespace segtransfer::proxy_tests {

inline Mesh intake(const PolygonSoup& soup, bool allow_non_manifold = true) {
    IntakeOptions o;
    o.allow_non_manifold = allow_non_manifold;
    Report r;
    return intake_polygons(soup, o, r);
}

}  // namespace segtransfer::proxy_tests
