#include "segtransfer/align/embree_scene.h"

#include "segtransfer/core/errors.h"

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

EmbreeScene::~EmbreeScene() {
    if (scene_) rtcReleaseScene(scene_);
    if (device_) rtcReleaseDevice(device_);
}

}  // namespace segtransfer
