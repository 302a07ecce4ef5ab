#pragma once
//! \file embree_scene.h
//! An Embree triangle scene in float coordinates relative to the bounding-box centre (so large
//! coordinates keep their precision), for the closest-point index (align/) and ray casting
//! (transfer/cutting_region). Queries subtract `origin` from their points.

#include "segtransfer/core/mesh.h"

#include <embree3/rtcore.h>

#include <array>
#include <vector>

namespace segtransfer {

class EmbreeScene {
public:
    //! The triangles `ids` of (positions, triangles), or all of them when `ids` is null; Embree
    //! primitive i is ids[i] (or triangle i). Throws Error naming `what` when Embree fails.
    EmbreeScene(const std::vector<Vec3>& positions, const std::vector<std::array<int, 3>>& triangles,
                const std::vector<int>* ids, const char* what);
    ~EmbreeScene();
    EmbreeScene(const EmbreeScene&) = delete;
    EmbreeScene& operator=(const EmbreeScene&) = delete;

    RTCScene scene() const { return scene_; }

    //! The first triangle along origin + t * direction (a unit vector) for t in (t_near, t_far]:
    //! its primitive id (-1: none) and t.
    struct RayHit {
        int primitive = -1;
        double distance = 0.0;
    };
    RayHit intersect(const Vec3& origin, const Vec3& direction, double t_near, double t_far) const;
    const Vec3& origin() const { return origin_; }
    double diagonal() const { return diagonal_; }  //!< of the positions' bounding box

private:
    RTCDevice device_ = nullptr;
    RTCScene scene_ = nullptr;
    Vec3 origin_ = Vec3::Zero();
    double diagonal_ = 0.0;
};

}  // namespace segtransfer
