#pragma once
//! \file layout.h
//! Where a labelling's parts lie relative to each other along the surface: per pair of parts,
//! how far apart they are along mesh edges, in units of the surface's size. Part areas and
//! thicknesses cannot tell a hand's index finger from its little finger when the two are
//! swapped with the ring and middle fingers (a mirrored order); the distances from the thumb can.
//! The measure does not change with the pose (distances along the surface) or the scale. The
//! realization choice weighs it with skeleton_transfer.layout_weight (off by default: it did not
//! measure better on the benchmark, docs/stages/transfer.md, "Layout").

#include "segtransfer/core/mesh.h"
#include "segtransfer/eval/metrics.h"
#include "segtransfer/transfer/auto_method.h"

#include <map>
#include <utility>
#include <vector>

namespace segtransfer {

//! (part a, part b), a < b -> the mean of: the area-weighted mean distance along mesh edges of
//! b's triangles (mean of their corners) from the nearest vertex of a's, and the same of a's
//! from b's; over the square root of the labelled area. Pairs with no path between them (separate
//! pieces) are left out, as are unlabelled (-1) triangles.
using LayoutProfile = std::map<std::pair<int, int>, double>;
LayoutProfile part_layout(const Mesh& mesh, const MeshEdges& edges,
                          const std::vector<int>& triangle_labels);

//! 1 - the weighted (Pearson) correlation of the two profiles over the pairs both have, each
//! pair weighted by the square root of the product of its parts' source area shares (a pair of
//! fingers counts, if less than a finger and the palm): 0 when the target's parts lie apart in
//! proportion to the source's, whatever the overall proportions (a giraffe's neck is longer than
//! a cow's), up to 2 when in the opposite order. 0 with fewer than three such pairs or no spread.
double layout_distance(const LayoutProfile& source, const AreaShares& source_shares,
                       const LayoutProfile& target);

//! (part a, part b), a < b -> the length of the border between them (mesh edges with a
//! triangle of each) over the whole border length between labelled parts. Unlabelled (-1)
//! triangles border nothing; edges of more than two triangles count each pair once.
using BorderProfile = std::map<std::pair<int, int>, double>;
BorderProfile part_borders(const Mesh& mesh, const MeshEdges& edges,
                           const std::vector<int>& triangle_labels);

//! The share of the target's border length between pairs of parts that do not touch on the
//! source: pairs whose share of the source's border is below `min_share` (a hand beside a thigh
//! when the source's hand touches only its forearm). 0 when the target has no borders.
double foreign_border_share(const BorderProfile& source, const BorderProfile& target,
                            double min_share);

}  // namespace segtransfer
