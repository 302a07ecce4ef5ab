#pragma once
//! \file association.h
//! Boundary -> skeleton link association (thesis 5.2): the PCA fitting plane of each boundary is
//! intersected with the links; the crossing nearest to the boundary's centroid wins.

#include "segtransfer/core/report.h"
#include "segtransfer/skeleton/skeleton.h"
#include "segtransfer/transfer/boundaries.h"

#include <nlohmann/json.hpp>

#include <vector>

namespace segtransfer {

struct AssociationOptions {
    double extent_factor = 1.5;  //!< a crossing counts when it lies within this x the boundary's in-plane radius of its centroid (the thesis takes any crossing; far crossings belong to other parts the plane happens to cut)
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(AssociationOptions, extent_factor)

//! A point on a link: `ratio` is LR(p) of thesis 5.3, the arc length from the link's first node
//! over the link's length, in [0, 1].
struct LinkPoint {
    int link = -1;
    double ratio = 0.0;
    Vec3 position = Vec3::Zero();
    double distance = 0.0;  //!< distance from the plane centroid (or query point), mesh units
};

//! The link of one boundary.
struct BoundaryLink {
    int boundary = -1;   //!< index into the boundary list
    LinkPoint point;     //!< where the plane crosses the link (or the nearest link point)
    bool crossed = false;  //!< false: no link crossed the plane within the extent (fallback)
    int crossing_links = 0;  //!< links that crossed within the extent
};

//! Cumulative arc length at each node of a link, from 0 to the link length.
std::vector<double> link_arc_lengths(const Skeleton& skeleton, int link);
//! The point of a link at a ratio in [0, 1] (clamped).
Vec3 link_point_at(const Skeleton& skeleton, int link, double ratio);
//! Every crossing of the plane with one link, nearest to the plane centroid first.
std::vector<LinkPoint> plane_link_crossings(const FittingPlane& plane, const Skeleton& skeleton,
                                            int link);
//! The link point nearest to `p`.
LinkPoint nearest_link_point(const Skeleton& skeleton, int link, const Vec3& p);
//! The plane's crossing with one given link nearest to the centroid; without a crossing the link
//! point nearest to the centroid (`crossed` false). Used for MSP-gradient boundaries (5.3).
BoundaryLink locate_on_link(const FittingPlane& plane, const Skeleton& skeleton, int link);

//! One BoundaryLink per boundary, in order. A boundary whose plane crosses no link within
//! `extent_factor` x its radius takes the link point nearest to its centroid and gets warning
//! association_fallback (where "boundary <i>"). Links of a single node are never chosen. A
//! skeleton without links gives link -1 for every boundary and warning association_no_links.
//! Report: seconds "transfer.association"; counter association.fallbacks.
std::vector<BoundaryLink> associate_boundaries(const std::vector<Boundary>& boundaries,
                                               const Skeleton& skeleton,
                                               const AssociationOptions& options, Report& report);

}  // namespace segtransfer
