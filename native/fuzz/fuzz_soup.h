#pragma once
// A small polygon soup drawn from fuzzer bytes: up to `max_vertices` positions (mostly
// moderate values, sometimes huge, tiny, NaN or inf) and up to `max_faces` polygons whose
// sizes and indices may be wrong (the intake must refuse those cleanly).

#include "segtransfer/core/mesh.h"

#include <fuzzer/FuzzedDataProvider.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace segtransfer::fuzz {

inline double coordinate(FuzzedDataProvider& in) {
    switch (in.ConsumeIntegralInRange<int>(0, 15)) {
        case 0: return std::numeric_limits<double>::quiet_NaN();
        case 1: return std::numeric_limits<double>::infinity();
        case 2: return in.ConsumeFloatingPoint<double>();
        case 3: return in.ConsumeFloatingPointInRange<double>(-1e-12, 1e-12);
        case 4: return in.ConsumeFloatingPointInRange<double>(-1e12, 1e12);
        default: return in.ConsumeIntegralInRange<int>(-8, 8) * 0.25;  // shared coordinates
    }
}

inline PolygonSoup draw_soup(FuzzedDataProvider& in, int max_vertices, int max_faces,
                             bool allow_bad) {
    PolygonSoup soup;
    const int nv = in.ConsumeIntegralInRange<int>(0, max_vertices);
    for (int v = 0; v < nv; ++v) {
        if (allow_bad) {
            const double x = coordinate(in), y = coordinate(in), z = coordinate(in);
            soup.positions.emplace_back(x, y, z);
        } else {
            const double x = in.ConsumeIntegralInRange<int>(-16, 16) * 0.125;
            const double y = in.ConsumeIntegralInRange<int>(-16, 16) * 0.125;
            const double z = in.ConsumeIntegralInRange<int>(-16, 16) * 0.125;
            soup.positions.emplace_back(x, y, z);
        }
    }
    const int nf = in.ConsumeIntegralInRange<int>(0, max_faces);
    for (int f = 0; f < nf && in.remaining_bytes() > 0; ++f) {
        const int n = allow_bad ? in.ConsumeIntegralInRange<int>(0, 9)
                                : in.ConsumeIntegralInRange<int>(3, 6);
        soup.sizes.push_back(n);
        for (int k = 0; k < n; ++k)
            soup.indices.push_back(allow_bad ? in.ConsumeIntegralInRange<int>(-2, nv + 1)
                                             : in.ConsumeIntegralInRange<int>(0, std::max(0, nv - 1)));
    }
    if (allow_bad && in.ConsumeBool() && !soup.indices.empty()) soup.indices.pop_back();
    return soup;
}

}  // namespace segtransfer::fuzz
