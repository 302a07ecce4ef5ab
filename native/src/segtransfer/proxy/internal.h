#pragma once
//! \file internal.h
//! Private to the proxy stage: the OpenVDB conversion behind the "volume" path. No OpenVDB types.

#include "segtransfer/core/mesh.h"
#include "segtransfer/core/progress.h"
#include "segtransfer/proxy/proxy.h"

#include <array>
#include <vector>

namespace segtransfer::proxy_detail {

//! What the volume conversion produced.
struct VolumeResult {
    Mesh mesh;                   //!< largest piece of the extracted surface, triangles
    double voxel_size = 0.0;     //!< voxel edge used
    bool memory_capped = false;  //!< the voxel was enlarged to fit the budget
    int target_triangles = 0;    //!< triangle count the voxel aimed at (0: none)
    double grid_mb = 0.0;        //!< FloatGrid::memUsage of the distance grid, MiB
    int pieces_dropped = 0;      //!< further pieces of the extracted surface left out
    bool closed_manifold = false;  //!< every edge of `mesh` has exactly two triangles
    int attempts = 0;            //!< conversions run (a failed topology check retries coarser)
};

//! Distance grid of the triangles (closed or not: the sign comes from OpenVDB's flood fill, an
//! open sheet is thickened to `min_thickness` voxels), extracted at the zero level.
VolumeResult build_volume(const std::vector<Vec3>& positions,
                          const std::vector<std::array<int, 3>>& triangles,
                          const ProxyOptions& options, const Progress& progress);

}  // namespace segtransfer::proxy_detail
