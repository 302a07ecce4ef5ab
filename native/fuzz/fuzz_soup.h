#pragma once
// A small polygon soup drawn from fuzzer bytes: up to `max_vertices` positions (mostly
// moderate values, sometimes huge, tiny, NaN or inf) and up to `max_faces` polygons whose
// sizes and indices may be wrong (the intake must refuse those cleanly).

#include "segtransfer/core/mesh.h"

#include <fuzzer/FuzzedDataProvider.h>

#include <algorithm>
#include <cmath>
#include <initializer_list>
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

//! A closed UV sphere (triangle fans at the poles, quads between) whose vertices sit at radii
//! drawn from the bytes: lumpy, sometimes pinched to a point (radius 0: coincident vertices,
//! zero-area faces) or spiked; optionally stretched along x into a limb-like shape. Well-formed
//! topology, so the skeleton stages get past intake.
inline PolygonSoup draw_blob(FuzzedDataProvider& in) {
    PolygonSoup soup;
    const int rings = in.ConsumeIntegralInRange<int>(2, 9);
    const int segments = in.ConsumeIntegralInRange<int>(3, 12);
    const double stretch = in.ConsumeIntegralInRange<int>(1, 8) * 0.5;
    auto radius = [&] {
        switch (in.ConsumeIntegralInRange<int>(0, 15)) {
            case 0: return 0.0;
            case 1: return in.ConsumeFloatingPointInRange<double>(0.0, 50.0);
            default: return 1.0 + in.ConsumeIntegralInRange<int>(-4, 4) * 0.1;
        }
    };
    soup.positions.emplace_back(0.0, 0.0, radius());
    for (int i = 1; i < rings; ++i) {
        const double t = M_PI * i / rings;
        for (int j = 0; j < segments; ++j) {
            const double p = 2.0 * M_PI * j / segments;
            const double r = radius();
            soup.positions.emplace_back(stretch * r * std::sin(t) * std::cos(p),
                                        r * std::sin(t) * std::sin(p), r * std::cos(t));
        }
    }
    soup.positions.emplace_back(0.0, 0.0, -radius());
    const int south = static_cast<int>(soup.positions.size()) - 1;
    auto ring = [&](int i, int j) { return 1 + (i - 1) * segments + j % segments; };
    auto face = [&](std::initializer_list<int> corners) {
        soup.sizes.push_back(static_cast<int>(corners.size()));
        soup.indices.insert(soup.indices.end(), corners.begin(), corners.end());
    };
    for (int j = 0; j < segments; ++j) face({0, ring(1, j), ring(1, j + 1)});
    for (int i = 1; i < rings - 1; ++i)
        for (int j = 0; j < segments; ++j)
            face({ring(i, j), ring(i + 1, j), ring(i + 1, j + 1), ring(i, j + 1)});
    for (int j = 0; j < segments; ++j) face({ring(rings - 1, j), south, ring(rings - 1, j + 1)});
    return soup;
}

}  // namespace segtransfer::fuzz
