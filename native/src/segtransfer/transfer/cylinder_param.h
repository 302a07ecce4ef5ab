#pragma once
//! \file cylinder_param.h
//! Cylindrical parameterisation of a cutting region (thesis 5.5): a band of triangles between two
//! boundary loops is mapped to [0, 1) x [0, 1]: v harmonic from 0 on one loop to 1 on the other,
//! u its harmonic conjugate (period 1 across a seam), so u follows the angle without twist. Plus
//! the u-offset alignment of eq. 5.3 and the map from (u, v) back onto the surface.

#include "segtransfer/core/mesh.h"
#include "segtransfer/core/report.h"

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include <array>
#include <vector>

namespace segtransfer {

struct CylinderOptions {
    bool cotan_weights = true;  //!< cotangent Laplacian (false: uniform weights, for meshes with very bad triangles)
    int offset_samples = 720;   //!< u-offsets tried on [0, 1) for eq. 5.3 before the golden-section refinement
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(CylinderOptions, cotan_weights, offset_samples)

//! The parameterisation of one band. Vertex arrays are indexed by local vertex (see `vertices`).
struct CylinderParam {
    bool ok = false;                          //!< false: not a band (see the report), arrays empty
    std::vector<int> triangles;               //!< band triangles (mesh ids), as given
    std::vector<int> vertices;                //!< local vertex -> mesh vertex
    std::vector<double> u;                    //!< per local vertex, in [0, 1)
    std::vector<double> v;                    //!< per local vertex, in [0, 1]
    std::vector<std::array<double, 3>> corner_u;  //!< per band triangle: u of its corners, continuous inside the triangle (may leave [0, 1))
    std::vector<int> loop0;                   //!< the loop with v = 0 (mesh vertices), in the direction of increasing u
    std::vector<int> loop1;                   //!< the loop with v = 1 (mesh vertices), in the direction of increasing u
    std::vector<int> seam;                    //!< mesh vertices of the seam path from loop0 (start vertex, u = 0) to loop1
    int start_vertex = -1;                    //!< mesh vertex with (u, v) = (0, 0)

    //! Local index of a mesh vertex, -1 when not in the band.
    int local_index(int mesh_vertex) const;
    std::vector<int> local_;                  //!< mesh vertex -> local index (-1), sized by the mesh
};

//! u increases counter-clockwise about the direction of increasing v (right-handed, seen with
//! outward normals). `start_vertex` is a vertex of one boundary loop of the band: that loop gets
//! v = 0 and the start vertex u = 0; -1 takes the first vertex of the loop found first. Returns
//! ok = false with warning cylinder_not_a_band (not one piece with exactly two boundary loops and
//! Euler characteristic 0, or a pinched boundary), cylinder_bad_start (start vertex on no
//! boundary loop) or cylinder_solve_failed. Report: seconds "transfer.cylinder_param".
CylinderParam parameterize_cylinder(const Mesh& mesh, const std::vector<int>& band_triangles,
                                    int start_vertex, const CylinderOptions& options, Report& report);

//! A point on the surface: a mesh triangle and barycentric coordinates in it.
struct SurfacePoint {
    int triangle = -1;
    Eigen::Vector3d bary = Eigen::Vector3d::Zero();
    Vec3 position = Vec3::Zero();
    bool inside = false;  //!< false: (u, v) fell outside the band; the nearest band point is given
};

//! Maps (u, v) points (u taken modulo 1, v clamped to [0, 1]) onto the band's surface.
std::vector<SurfacePoint> map_to_surface(const Mesh& mesh, const CylinderParam& param,
                                         const std::vector<Eigen::Vector2d>& uv);

//! (u, v) of band vertices (mesh ids); u unwrapped so consecutive points differ by less than 1/2,
//! which keeps a polyline continuous across the seam. Vertices outside the band are skipped.
std::vector<Eigen::Vector2d> vertex_uv(const CylinderParam& param, const std::vector<int>& mesh_vertices);

//! A local frame: origin and the x, y, z axes as columns (thesis 5.4).
struct LocalFrame {
    Vec3 origin = Vec3::Zero();
    Eigen::Matrix3d axes = Eigen::Matrix3d::Identity();
};

//! Alignment values of thesis 5.5: both point sets in their local frames, the coordinate with the
//! largest range over both sets. Returns {source values, target values}.
std::array<std::vector<double>, 2> alignment_values(const std::vector<Vec3>& source_points,
                                                    const LocalFrame& source_frame,
                                                    const std::vector<Vec3>& target_points,
                                                    const LocalFrame& target_frame);

//! u-offset u_o in [0, 1) minimising eq. 5.3: sum_i (AV(B_s, u_i) - AV(B_t, u_i + u_o))^2, AV(B_t, .)
//! interpolated linearly and periodically between the target samples. Grid of
//! `offset_samples`, then golden-section refinement.
double align_u_offset(const std::vector<double>& source_u, const std::vector<double>& source_values,
                      const std::vector<double>& target_u, const std::vector<double>& target_values,
                      const CylinderOptions& options);

}  // namespace segtransfer
