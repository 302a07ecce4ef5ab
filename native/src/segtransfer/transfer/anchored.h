#pragma once
//! \file anchored.h
//! Skeleton-anchored labels: every target triangle is carried into the source's space by the
//! local rigid motions of the skeleton nodes that own its corners (the matched source node's
//! position, a rotation fitted to the matched nodes around it, the ratio of the two nodes'
//! radii), and takes the label of the nearest source triangle near the matched node. Unlike the
//! node-owner labels (one label per node), a border can fall inside a node's ring of vertices
//! where the source's border does, and a target node that matched
//! nothing follows the motion of the nearest node that did (docs/stages/transfer.md,
//! "Anchored labels"). A node's vertices here are those that collapsed into it
//! (Skeleton::collapsed_of).

#include "segtransfer/analysis/mesh_topology.h"
#include "segtransfer/core/mesh.h"
#include "segtransfer/core/report.h"
#include "segtransfer/correspond/correspond.h"
#include "segtransfer/skeleton/skeleton.h"

#include <nlohmann/json.hpp>

#include <vector>

namespace segtransfer {

struct AnchoredOptions {
    int fit_hops = 5;            //!< the local rotation is fitted to the matched target nodes at most this many skeleton edges away
    int search_hops = 4;         //!< a carried vertex takes the label of the nearest source vertex owned by the matched source node or a node at most this many edges from it
    double prior_weight = 0.5;   //!< weight of the rotation fitted to all matched nodes in every local fit (keeps the twist of straight limbs, which their nodes do not fix)
    double max_scale = 2.0;      //!< the radius ratio of two matched nodes is clamped to [1 / this, this]
    int smoothing_rounds = 0;    //!< majority-filter passes over triangle neighbours of the anchored labels (0 = none)
    //! when the matched nodes within fit_hops lie nearly on a line (their second principal
    //! spread below this x the first, so the twist about that line is free), the fit takes the
    //! nodes of twice, four times, ... the hops until they do not (0 = never; at most the skeleton)
    double min_fit_spread = 0.0;
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(AnchoredOptions, fit_hops, search_hops,
                                                prior_weight, max_scale, smoothing_rounds,
                                                min_fit_spread)

struct AnchoredLabels {
    std::vector<int> triangle_labels;  //!< per target triangle; -1 where no matched node reaches
    //! Area-weighted mean distance of the carried target triangles to the source surface near
    //! where they land, / the source's RMS radius about its area centroid: the units of
    //! RigidAlignment::chamfer, so the two fits can be compared (a wrong correspondence carries
    //! vertices far from any surface). NaN when no vertex was carried.
    double residual = 0.0;
};

//! Per target triangle: the label of the source triangle its carried centroid lands nearest to
//! (each corner is carried by the motion of its own node; the search looks at the labelled
//! triangles around the nearest source vertex owned by the anchor's source node or a node at
//! most `search_hops` from it; unlabelled source triangles, -1, are skipped). Triangles owned by
//! a skeleton component with no matched node get -1. Throws InputError for bad options.
//! Counters anchored.carried, anchored.extrapolated (triangles whose node matched nothing).
AnchoredLabels anchored_labels(const Mesh& source, const MeshTopology& source_topology,
                              const Skeleton& source_skeleton,
                              const std::vector<int>& source_triangle_labels, const Mesh& target,
                              const Skeleton& target_skeleton,
                              const Correspondence& correspondence, const AnchoredOptions& options,
                              Report& report);

}  // namespace segtransfer
