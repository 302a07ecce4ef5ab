#pragma once
//! \file cutting_region.h
//! Cutting regions (thesis 5.4): consistent local frames on a source and a target link, the
//! source fitting-plane normal carried to the target (N_t = M_t^-1 M_s N_s), the planar
//! intersection of the plane with the mesh reduced by ray sampling (P_a / P_b / P_c, nearest to
//! the link), its samples joined by dual-graph Dijkstra, and the band expanded to the source
//! boundary's extent (scaled to the target). The band is what cylinder_param parameterises.

#include "segtransfer/analysis/mesh_topology.h"
#include "segtransfer/core/mesh.h"
#include "segtransfer/core/report.h"
#include "segtransfer/skeleton/skeleton.h"
#include "segtransfer/transfer/boundaries.h"
#include "segtransfer/transfer/cylinder_param.h"

#include <nlohmann/json.hpp>

#include <memory>
#include <vector>

namespace segtransfer {

struct CuttingRegionOptions {
    int sample_rays = 16;              //!< rays about the plane normal for the intersection reduction (thesis: 16)
    double frame_reach = 1.0;          //!< a link's local direction at a node is taken to the link point this x the node radius away (at least two node spacings; thesis 4.3.2)
    double min_expansion = 2.0;        //!< the band is expanded at least this x the mean edge length beyond the reduced intersection (keeps a band on a coarse mesh)
    double max_expansion_ratio = 0.5;  //!< an expansion farther than this x the local link radius x 2 pi is refused (warning cutting_region_too_wide): the band would swallow neighbouring parts
    int max_dijkstra_faces = 200000;   //!< bound on faces settled by one dual-graph Dijkstra (joining two samples)
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(CuttingRegionOptions, sample_rays, frame_reach,
                                                min_expansion, max_expansion_ratio,
                                                max_dijkstra_faces)

//! First-hit ray casting and the dual graph of one mesh, built once and reused for every
//! boundary of that mesh (Embree scene inside; thread-safe queries).
class RayMesh {
public:
    RayMesh(const Mesh& mesh, const MeshTopology& topology);
    ~RayMesh();
    RayMesh(const RayMesh&) = delete;
    RayMesh& operator=(const RayMesh&) = delete;

    struct Hit {
        int triangle = -1;  //!< -1: no hit
        Vec3 point = Vec3::Zero();
        double distance = 0.0;
    };
    //! First surface point along origin + t * direction, t in (0, max_distance].
    Hit cast(const Vec3& origin, const Vec3& direction, double max_distance = 1e300) const;

    const Mesh& mesh() const;
    const MeshTopology& topology() const;
    const std::vector<Vec3>& centroids() const;  //!< triangle centroids (dual-graph nodes)

    struct Impl;

private:
    std::unique_ptr<Impl> impl_;
};

//! A node chain of a skeleton path (a link, or a run of links), in path order, with arc lengths.
struct SkeletonPath {
    std::vector<int> nodes;
    std::vector<double> arc;  //!< cumulative arc length per node, arc.front() = 0
    double length() const { return arc.empty() ? 0.0 : arc.back(); }
};
SkeletonPath make_skeleton_path(const Skeleton& skeleton, const std::vector<int>& nodes);
//! Point of the path at a ratio in [0, 1] (clamped).
Vec3 path_point(const Skeleton& skeleton, const SkeletonPath& path, double ratio);
//! Radius of the path at a ratio (node radii interpolated).
double path_radius(const Skeleton& skeleton, const SkeletonPath& path, double ratio);
//! Ratio of the path point nearest to p; `distance` receives the distance.
double path_ratio_of(const Skeleton& skeleton, const SkeletonPath& path, const Vec3& p,
                     double* distance = nullptr);
//! Unit local direction of the path at a ratio: from the point there to the path point
//! `reach` further along (backwards at the far end), thesis 4.3.2.
Vec3 path_direction(const Skeleton& skeleton, const SkeletonPath& path, double ratio, double reach);

//! Consistent frames of a matched source / target path pair (thesis 5.4, figure 5.4).
struct FramePair {
    LocalFrame source;
    LocalFrame target;
    bool constrained = false;  //!< false: no other matched link at the start node fixed the roll about x
};

//! Frames at the start nodes (x = local direction of the path, y from the other matched paths
//! leaving the same start node: a rotation fitted to all of them, as in the shape matching of
//! 4.3.2), then moved to the points at `source_ratio` / `target_ratio` and turned so x follows
//! the local direction there. `others` are pairs (source path, target path) leaving the same
//! start nodes, oriented away from them. Without others the target frame is the source frame
//! turned by the smallest rotation taking x_s onto x_t (`constrained` false).
FramePair consistent_frames(const Skeleton& source, const SkeletonPath& source_path,
                            double source_ratio, const Skeleton& target,
                            const SkeletonPath& target_path, double target_ratio,
                            const std::vector<std::pair<SkeletonPath, SkeletonPath>>& others,
                            const CuttingRegionOptions& options);

//! N_t = M_t^-1 M_s N_s for frames whose axes are orthonormal columns.
Vec3 transfer_normal(const Vec3& source_normal, const FramePair& frames);

//! One cutting region.
struct CuttingRegion {
    bool ok = false;                 //!< false: see the report; `triangles` empty
    std::vector<int> triangles;      //!< the band (ascending triangle ids)
    std::vector<int> intersection;   //!< faces of the reduced planar intersection
    std::vector<Vec3> samples;       //!< chosen sample point per ray that hit
    std::vector<int> choice;         //!< per sample: 0 = P_a (plane ray), 1 = P_b (+normal), 2 = P_c (-normal)
    std::vector<double> ray_lengths; //!< per ray: distance from the origin to the boundary in the plane (the source's; scaled on the target)
    int start_axis = 0;              //!< frame axis (0 x, 1 y, 2 z) whose projection started the rays
    double expansion = 0.0;          //!< Dijkstra distance the band was expanded to, mesh units
    Vec3 origin = Vec3::Zero();      //!< plane origin (the link point)
    Vec3 normal = Vec3::UnitZ();     //!< plane normal
};

//! Pieces of triangles joined across manifold edges whose two triangles have the same class:
//! the piece id per triangle (0 .. count - 1, in order of their first triangle).
std::vector<int> same_class_pieces(const MeshTopology& topology, const std::vector<int>& triangle_class,
                                   int& count);

//! The source side: the plane of `boundary` (its loop), rays from the projected link point,
//! ray lengths from the projected loop, and the band expanded until every vertex of the loop and
//! its one ring are inside. `origin` is the link point of the boundary. Warnings (skips, where
//! = `where`): cutting_region_no_samples (fewer than 3 rays found the surface),
//! cutting_region_disconnected (samples could not be joined), cutting_region_not_a_band (the
//! region does not go around the part once), cutting_region_too_wide.
CuttingRegion source_cutting_region(const RayMesh& mesh, const Skeleton& skeleton,
                                    const SkeletonPath& path, const Vec3& origin,
                                    const LocalFrame& frame, const Boundary& boundary,
                                    const CuttingRegionOptions& options, Report& report,
                                    const std::string& where);

//! The target side: plane through `origin` with normal `normal`, the source's ray lengths x
//! `ray_scale` (ratio of local MSP radii), rays started from the frame axis the source started
//! from, the band expanded to `expansion`. Same warnings as the source side.
CuttingRegion target_cutting_region(const RayMesh& mesh, const Skeleton& skeleton,
                                    const SkeletonPath& path, const Vec3& origin,
                                    const Vec3& normal, const LocalFrame& frame,
                                    const CuttingRegion& source, double ray_scale,
                                    double expansion, const CuttingRegionOptions& options,
                                    Report& report, const std::string& where);

}  // namespace segtransfer
