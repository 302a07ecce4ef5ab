#include "segtransfer/align/embree_scene.h"
#include "segtransfer/align/internal.h"
#include "segtransfer/align/nearest.h"
#include "segtransfer/core/errors.h"

#include <Eigen/Geometry>
#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <string>

namespace segtransfer {

namespace {

Vec3 closest_point_on_segment(const Vec3& p, const Vec3& a, const Vec3& b) {
    const Vec3 ab = b - a;
    const double len2 = ab.squaredNorm();
    if (len2 <= 0.0) return a;
    const double t = std::clamp((p - a).dot(ab) / len2, 0.0, 1.0);
    return a + t * ab;
}

}  // namespace

Vec3 closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
    const Vec3 ab = b - a, ac = c - a;
    // Ericson's region tests divide by |ab|^2, |ac|^2, |bc|^2 and |ab x ac|^2; for a
    // (near-)degenerate triangle the closest point lies on one of its edges.
    const double cross2 = ab.cross(ac).squaredNorm();
    const double scale2 = std::max({ab.squaredNorm(), ac.squaredNorm(), (c - b).squaredNorm()});
    if (!(cross2 > 1e-24 * scale2 * scale2)) {
        const Vec3 q[3] = {closest_point_on_segment(p, a, b), closest_point_on_segment(p, b, c),
                           closest_point_on_segment(p, c, a)};
        int best = 0;
        for (int i = 1; i < 3; ++i)
            if ((q[i] - p).squaredNorm() < (q[best] - p).squaredNorm()) best = i;
        return q[best];
    }
    const Vec3 ap = p - a;
    const double d1 = ab.dot(ap), d2 = ac.dot(ap);
    if (d1 <= 0.0 && d2 <= 0.0) return a;  // vertex region a
    const Vec3 bp = p - b;
    const double d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0.0 && d4 <= d3) return b;  // vertex region b
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + d1 / (d1 - d3) * ab;  // edge ab
    const Vec3 cp = p - c;
    const double d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= 0.0 && d5 <= d6) return c;  // vertex region c
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + d2 / (d2 - d6) * ac;  // edge ac
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0)  // edge bc
        return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
    const double denom = 1.0 / (va + vb + vc);  // inside the face
    return a + ab * (vb * denom) + ac * (vc * denom);
}

namespace align_detail {

struct SurfaceIndex::Impl {
    const std::vector<Vec3>* positions = nullptr;
    const std::vector<std::array<int, 3>>* triangles = nullptr;
    std::vector<int> ids;  // Embree primID -> mesh triangle
    float slack = 0.0f;  // covers float rounding of the BVH coordinates
    std::unique_ptr<EmbreeScene> embree;

    Hit brute_force(const Vec3& p) const {
        Hit hit;
        hit.distance2 = std::numeric_limits<double>::infinity();
        for (int t : ids) {
            const auto& f = (*triangles)[t];
            const Vec3 q = closest_point_on_triangle(p, (*positions)[f[0]], (*positions)[f[1]],
                                                     (*positions)[f[2]]);
            const double d2 = (q - p).squaredNorm();
            if (d2 < hit.distance2) hit = {t, q, d2};
        }
        return hit;
    }
};

namespace {

struct QueryState {
    const SurfaceIndex::Impl* index;
    Vec3 p;
    SurfaceIndex::Hit hit;
};

bool closest_point_callback(RTCPointQueryFunctionArguments* args) {
    auto* state = static_cast<QueryState*>(args->userPtr);
    const auto& index = *state->index;
    const int t = index.ids[args->primID];
    const auto& f = (*index.triangles)[t];
    const auto& x = *index.positions;
    const Vec3 q = closest_point_on_triangle(state->p, x[f[0]], x[f[1]], x[f[2]]);
    const double d2 = (q - state->p).squaredNorm();
    // Ties go to the lower triangle index, so the answer does not depend on traversal order.
    if (d2 < state->hit.distance2 || (d2 == state->hit.distance2 && t < state->hit.triangle)) {
        state->hit = {t, q, d2};
        args->query->radius = static_cast<float>(std::sqrt(d2)) * (1.0f + 1e-6f) + index.slack;
        return true;
    }
    return false;
}


}  // namespace

SurfaceIndex::SurfaceIndex(const std::vector<Vec3>& positions,
                           const std::vector<std::array<int, 3>>& triangles,
                           std::vector<int> triangle_ids)
    : impl_(std::make_unique<Impl>()) {
    ST_ASSERT(!triangle_ids.empty(), "a surface index needs at least one triangle");
    Impl& m = *impl_;
    m.positions = &positions;
    m.triangles = &triangles;
    m.ids = std::move(triangle_ids);

    // Embree works in float (coordinates relative to the bounding-box centre); the exact
    // closest-point arithmetic stays in double on the original positions.
    m.embree = std::make_unique<EmbreeScene>(positions, triangles, &m.ids,
                                             "build the closest-point structure");
    m.slack = static_cast<float>(1e-6 * m.embree->diagonal());
}

SurfaceIndex::~SurfaceIndex() = default;

SurfaceIndex::Hit SurfaceIndex::closest(const Vec3& p, int hint) const {
    QueryState state{impl_.get(), p, {}};
    state.hit.distance2 = std::numeric_limits<double>::infinity();
    float radius = std::numeric_limits<float>::infinity();
    if (hint >= 0) {
        // An upper bound from the hint prunes the traversal for points far from the surface,
        // where an unbounded query would open many BVH nodes before finding anything.
        const auto& f = (*impl_->triangles)[hint];
        const auto& x = *impl_->positions;
        const Vec3 q = closest_point_on_triangle(p, x[f[0]], x[f[1]], x[f[2]]);
        radius = static_cast<float>((q - p).norm()) * (1.0f + 1e-6f) + impl_->slack;
    }
    RTCPointQuery query;
    const Vec3 local = p - impl_->embree->origin();
    query.x = static_cast<float>(local.x());
    query.y = static_cast<float>(local.y());
    query.z = static_cast<float>(local.z());
    query.time = 0.0f;
    query.radius = radius;
    RTCPointQueryContext context;
    rtcInitPointQueryContext(&context);
    rtcPointQuery(impl_->embree->scene(), &query, &context, closest_point_callback, &state);
    // Embree leaves out primitives it considers invalid (non-finite vertices); fall back to
    // the exact scan rather than return nothing.
    if (state.hit.triangle < 0) return impl_->brute_force(p);
    return state.hit;
}

}  // namespace align_detail
}  // namespace segtransfer
