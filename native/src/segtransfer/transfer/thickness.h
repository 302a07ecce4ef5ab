#pragma once
//! \file thickness.h
//! How thick a part is: the shape diameter (Shapira et al. 2008, reduced to three rays) per
//! triangle, and per part the area-weighted mean of its logarithm against the whole mesh's.
//! Part areas alone cannot tell an airplane's fuselage from its wings when both have about
//! the same area; their thickness can (the skeleton chain's realizations are chosen by both).

#include "segtransfer/core/mesh.h"
#include "segtransfer/transfer/auto_method.h"

#include <map>
#include <vector>

namespace segtransfer {

//! Distance from each triangle's centroid through the mesh along its inward normal (the median
//! of three rays: along the normal and 15 degrees off it both ways); 0 where none hits (an
//! open mesh, a degenerate triangle). The inward side is the one the mesh's signed volume
//! says, so an inside-out mesh measures the same.
std::vector<double> triangle_thickness(const Mesh& mesh);

//! Part -> area-weighted mean of ln(thickness) over its triangles, less the same mean over every
//! labelled triangle (so the mesh's size drops out); triangles with no thickness are left out.
using ThicknessProfile = std::map<int, double>;
ThicknessProfile part_thickness_profile(const Mesh& mesh, const std::vector<double>& thickness,
                                        const std::vector<int>& triangle_labels);

//! Sum over the parts both profiles have of the source's area share x |difference| (ln units:
//! 0.1 is a part 10 % thicker or thinner, relatively, than the source's).
double thickness_distance(const ThicknessProfile& source, const AreaShares& source_shares,
                          const ThicknessProfile& target);

}  // namespace segtransfer
