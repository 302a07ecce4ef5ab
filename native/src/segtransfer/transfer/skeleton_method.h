#pragma once
//! \file skeleton_method.h
//! The `skeleton` method: analyse both meshes (thesis ch. 3), extract and match their skeletons
//! (ch. 4), carry the source's part of every skeleton node to its matched target node, and label
//! the target's surface from the nodes that own its vertices. Boundaries sit where the matched
//! nodes change part, at the same fraction along corresponding links (the link-ratio idea of 5.3);
//! the chapter-5 boundary refinement (cutting regions, cylindrical parameterisation, snakes) is
//! assembled on top of this as its blocks land (docs/stages/transfer.md).

#include "segtransfer/analysis/surface_functions.h"
#include "segtransfer/core/mesh.h"
#include "segtransfer/core/progress.h"
#include "segtransfer/core/report.h"
#include "segtransfer/correspond/correspond.h"
#include "segtransfer/skeleton/skeleton.h"

#include <nlohmann/json.hpp>

#include <vector>

namespace segtransfer {

struct SkeletonTransferOptions {
    int smoothing_rounds = 3;  //!< majority-filter passes over triangle neighbours after labelling (0 = none)
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(SkeletonTransferOptions, smoothing_rounds)

//! One side of the method, computed once per mesh (the source is reused for every target).
struct AnalysedMesh {
    SurfaceFunctions functions;
    Skeleton skeleton;
};

//! Analysis + skeleton of one mesh.
AnalysedMesh analyse_mesh(const Mesh& mesh, const AnalysisOptions& analysis,
                          const SkeletonOptions& skeleton, const Progress& progress, Report& report);

//! Per-target-triangle labels from the source's per-triangle labels through the skeleton
//! correspondence. Report data "skeleton_transfer": matched fraction, nodes propagated.
std::vector<int> transfer_by_skeleton(const Mesh& source, const AnalysedMesh& source_analysis,
                                      const std::vector<int>& source_node_labels,
                                      const Mesh& target, const AnalysedMesh& target_analysis,
                                      const CorrespondOptions& correspond,
                                      const SkeletonTransferOptions& options,
                                      const Progress& progress, Report& report);

}  // namespace segtransfer
