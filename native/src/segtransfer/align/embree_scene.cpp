#include "segtransfer/align/embree_scene.h"

#include "segtransfer/core/errors.h"

#include <algorithm>
#include <limits>
#include <string>

namespace segtransfer {

EmbreeScene::EmbreeScene(const std::vector<Vec3>& positions,
                         const std::vector<std::array<int, 3>>& triangles,
                         const std::vector<int>* ids, const char* what) {
    Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
    for (const Vec3& p : positions) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
    }
    origin_ = 0.5 * (lo + hi);
    diagonal_ = (hi - lo).norm();
    device_ = rtcNewDevice(nullptr);
    if (!device_) throw Error("Embree device could not be created");
    scene_ = rtcNewScene(device_);
    RTCGeometry geometry = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
        geometry, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), positions.size()));
    for (std::size_t v = 0; v < positions.size(); ++v)
        for (int d = 0; d < 3; ++d) vertices[3 * v + d] = static_cast<float>(positions[v][d] - origin_[d]);
    const std::size_t count = ids ? ids->size() : triangles.size();
    auto* indices = static_cast<unsigned*>(rtcSetNewGeometryBuffer(
        geometry, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), count));
    for (std::size_t i = 0; i < count; ++i) {
        const auto& f = triangles[ids ? static_cast<std::size_t>((*ids)[i]) : i];
        for (int k = 0; k < 3; ++k) indices[3 * i + k] = static_cast<unsigned>(f[k]);
    }
    rtcCommitGeometry(geometry);
    rtcAttachGeometry(scene_, geometry);
    rtcReleaseGeometry(geometry);
    rtcCommitScene(scene_);
    const RTCError error = rtcGetDeviceError(device_);
    if (error != RTC_ERROR_NONE)
        throw Error(std::string("Embree failed to ") + what + " (error " +
                    std::to_string(static_cast<int>(error)) + ")");
}

EmbreeScene::RayHit EmbreeScene::intersect(const Vec3& origin, const Vec3& direction,
                                            double t_near, double t_far) const {
    const Vec3 o = origin - origin_;
    RTCIntersectContext context;
    rtcInitIntersectContext(&context);
    RTCRayHit rh;
    rh.ray.org_x = static_cast<float>(o.x());
    rh.ray.org_y = static_cast<float>(o.y());
    rh.ray.org_z = static_cast<float>(o.z());
    rh.ray.dir_x = static_cast<float>(direction.x());
    rh.ray.dir_y = static_cast<float>(direction.y());
    rh.ray.dir_z = static_cast<float>(direction.z());
    rh.ray.tnear = static_cast<float>(t_near);
    rh.ray.tfar = static_cast<float>(std::min(t_far, 1e30));
    rh.ray.mask = 0xFFFFFFFFu;
    rh.ray.flags = 0;
    rh.ray.time = 0.0f;
    rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
    rtcIntersect1(scene_, &context, &rh);
    if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return {};
    return {static_cast<int>(rh.hit.primID), static_cast<double>(rh.ray.tfar)};
}

EmbreeScene::~EmbreeScene() {
    if (scene_) rtcReleaseScene(scene_);
    if (device_) rtcReleaseDevice(device_);
}

}  // namespace segtransfer
