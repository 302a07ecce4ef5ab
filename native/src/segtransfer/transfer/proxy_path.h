#pragma once
//! \file proxy_path.h
//! Where the pipeline meets the proxy stage: the skeleton method analyses a stand-in for input
//! that is not one closed manifold piece and brings its labels back; the nearest method labels
//! the input itself and only gives small pieces the part of the body around them.

#include "segtransfer/core/mesh.h"
#include "segtransfer/core/progress.h"
#include "segtransfer/core/report.h"
#include "segtransfer/proxy/proxy.h"

#include <vector>

namespace segtransfer {

//! An input and the mesh the skeleton method works on: the input itself or its proxy.
struct ProxiedMesh {
    const Mesh* input = nullptr;  //!< not owned; must outlive this
    Proxy proxy;

    //! The mesh to analyse: the proxy when one was made, else the input.
    const Mesh& working() const { return proxy.used ? proxy.mesh : *input; }
};

//! Decides and builds the proxy of `input` (see make_proxy; report data "proxy").
ProxiedMesh make_proxied(const Mesh& input, const ProxyOptions& options, const Progress& progress,
                         Report& report);

//! Per-working-triangle labels from per-input-triangle ones.
std::vector<int> working_labels(const ProxiedMesh& m, const std::vector<int>& input_triangle_labels);

//! Per-input-triangle labels from per-working-triangle ones.
std::vector<int> input_labels(const ProxiedMesh& m, const std::vector<int>& working_triangle_labels);

//! For methods that label the input itself (`nearest`): the small pieces of `input` (eyes,
//! buttons; ProxyOptions::small_piece_share) take the part of the body surface nearest to them,
//! in place. Nothing happens with proxy.mode "never" or without small pieces. Report data
//! "small_pieces" (count, triangles) and warning `small_pieces_relabelled` when some changed.
void relabel_small_pieces_of_input(const Mesh& input, const ProxyOptions& options,
                                   std::vector<int>& input_triangle_labels, Report& report);

}  // namespace segtransfer
