#pragma once
//! \file proxy.h
//! The watertight proxy (DESIGN.md, "Inputs that are not benchmark meshes"): the analysis,
//! skeleton and correspondence assume one closed manifold piece; an input that is not (open
//! boundaries, several pieces, non-manifold edges or vertices, seams of duplicated vertices)
//! gets a stand-in that is, and labels move between the two by nearest surface point.
//!
//! Four paths, chosen per input and named in the report:
//! - "input":  the input is one closed manifold piece; no proxy.
//! - "welded": welding duplicated positions and leaving out the small pieces gives one closed
//!             manifold piece; that welded mesh is the proxy (exact, triangle for triangle).
//! - "repaired": otherwise, when the welded body is nearly clean: fin triangles (on an edge of
//!             three or more triangles, with an open edge of their own) dropped and holes
//!             closed by centroid fans covering at most `repair_hole_share` of the area give one
//!             closed manifold piece; that is the proxy (input triangles copied, fans added).
//! - "volume": otherwise OpenVDB turns the kept pieces (their holes closed by fans) into a
//!             signed distance grid, every wall at least `min_thickness` thick, and back into a
//!             mesh; the largest piece of that mesh is the proxy.

#include "segtransfer/core/mesh.h"
#include "segtransfer/core/progress.h"
#include "segtransfer/core/report.h"

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

namespace segtransfer {

struct ProxyOptions {
    std::string mode = "auto";  //!< "auto": a proxy only for input that is not one closed manifold piece; "volume": always the OpenVDB proxy (tests, benchmarks); "never": always the input as it is
    double voxel_ratio = 0.005;  //!< finest voxel edge / bounding-box diagonal of the kept pieces (1/200); the voxel grows for `max_triangles` and the memory cap
    int min_triangles = 10000;   //!< the volume proxy aims at about as many triangles as the kept pieces have, but at least this many (a low-poly input still gets a usable proxy) ...
    int max_triangles = 20000;   //!< ... and at most this many (a dense input gets a coarser voxel: the conversion, the label mappings and the skeleton analysis all grow with it); 0: no aim, the voxel is `voxel_ratio` x diagonal
    double memory_mb = 256.0;    //!< budget of the distance grid in MiB (its leaves and their parents, what grows with the resolution; OpenVDB's fixed ~2 MiB tree top and its temporaries during the conversion come on top); the voxel grows until the grid fits, InputError if it cannot
    double min_thickness = 1.5;  //!< thinnest wall of the volume proxy, in voxels: an open sheet becomes a shell this thick; every surface moves outward by half of it
    double small_piece_share = 0.02;  //!< a piece (connected after welding) with less than this share of the total area is left out of the proxy and takes the part of the nearest labelled body surface (eyes, teeth, buttons); the largest piece is always kept
    double weld_tolerance = 1e-7;  //!< vertices whose positions round to the same cell of this size x bounding-box diagonal are one vertex (the seams of exported meshes)
    double min_body_share = 0.5;   //!< small pieces are only set apart when the other pieces (the body) hold at least this share of the area; otherwise (an object of many small pieces) every piece is kept
    bool repair = true;            //!< "auto": try the "repaired" path (fins dropped, holes fanned) before the volume; it keeps the input's own triangles, which the analysis needs (the voxel surface moves the skeleton)
    double repair_hole_share = 0.1;  //!< the "repaired" path closes holes by fans only when all fans together cover at most this share of the body's area (a base or neckline); larger openings (a sheet, a shell cut in half) take the volume
    int dense_triangles = 200000;   //!< "auto": an input (or its welded body) with more triangles than this takes the volume proxy even when it is one closed manifold piece, since the skeleton analysis grows faster than linearly (a 1M-face target: 210 s on its own surface); the benchmark's meshes (56k at most, 140k after the density defect) stay on their own, since the 20k voxel proxy costs accuracy (Armadillo density targets 0.743 -> 0.474); 0: never
};
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(ProxyOptions, mode, voxel_ratio, min_triangles,
                                                max_triangles, memory_mb, min_thickness,
                                                small_piece_share, weld_tolerance, min_body_share,
                                                repair, repair_hole_share, dense_triangles)

//! A proxy and what is needed to move labels between it and the input it was made from.
struct Proxy {
    bool used = false;          //!< false: work on the input itself (path "input"); `mesh` is empty
    std::string path = "input";  //!< "input", "welded", "repaired" or "volume" (see the file comment)
    std::string reason;         //!< why this path, a sentence naming what was found
    Mesh mesh;                  //!< the proxy: one closed manifold piece (when used)

    std::vector<int> input_piece;  //!< per input triangle: its piece (connected after welding)
    std::vector<char> piece_small;  //!< per piece: 1 = left out of the proxy (small piece)
    std::vector<double> piece_area;  //!< per piece: surface area
    std::vector<int> proxy_from_input;  //!< "welded" and "repaired": per proxy triangle, the input triangle it is (-1: a fan closing a hole)
    int welded_vertices = 0;    //!< input vertices merged into another by welding
    int holes_closed = 0;       //!< "repaired", "volume": boundary loops closed by fans (before the conversion)
    int fins_removed = 0;       //!< "repaired": fin triangles dropped
    double voxel_size = 0.0;    //!< "volume": voxel edge used, in input units
    bool memory_capped = false;  //!< "volume": the voxel was enlarged to fit `memory_mb`
    int target_triangles = 0;   //!< "volume": the proxy triangle count aimed at (0: none, `max_triangles` = 0)
    double grid_mb = 0.0;       //!< "volume": memory of the distance grid, MiB
    int pieces_dropped = 0;     //!< "volume": further pieces of the extracted surface left out

    //! Number of pieces that are small (left out, relabelled from the body).
    int small_piece_count() const;
};

//! Decides the path and builds the proxy. Report: data "proxy" (path, reason, sizes, voxel),
//! seconds "proxy", warning `proxy_volume` when the volume path approximates the surface,
//! `proxy_pieces_dropped` when the extracted surface had several pieces and
//! `proxy_not_manifold` if it could not be made closed and manifold. Throws InputError for bad
//! options, a mesh without triangles or a memory budget too small for any voxel;
//! CancelledError when cancelled.
Proxy make_proxy(const Mesh& input, const ProxyOptions& options, const Progress& progress,
                 Report& report);

//! `input` with the vertices that options.weld_tolerance makes one merged, its triangles as they
//! are and in their order (a degenerate one included): the connectivity of a mesh whose seams
//! were split on export, for what counts connected regions per triangle (the piece repair).
Mesh welded_mesh(const Mesh& input, const ProxyOptions& options);

//! The pieces of the input after welding and which of them are small, without deciding or
//! building anything (`used` false, path "input"). For methods that label the input itself and
//! only need relabel_small_pieces(). Throws InputError for bad options or no triangles.
Proxy find_pieces(const Mesh& input, const ProxyOptions& options);

//! The input without the small pieces of `pieces` (from find_pieces or make_proxy on `input`):
//! their triangles and the vertices only they use are left out; `kept` receives, per triangle of
//! the result, its input triangle. For the rigid alignment, whose frame and samples an eye or a
//! button should not move. Returns false (and leaves `body` and `kept` empty) when there is no
//! small piece: use the input itself.
bool body_without_small_pieces(const Proxy& pieces, const Mesh& input, Mesh& body,
                               std::vector<int>& kept);

//! Per-proxy-triangle labels from per-input-triangle ones: each proxy triangle takes the label
//! of the nearest labelled input triangle of a kept piece (exact copies on the welded path).
//! Without a proxy the labels come back unchanged.
std::vector<int> proxy_labels_from_input(const Proxy& proxy, const Mesh& input,
                                         const std::vector<int>& input_triangle_labels);

//! Per-input-triangle labels from per-proxy-triangle ones: a triangle of a kept piece takes
//! the label of the nearest labelled proxy triangle (exact copies on the welded path); every
//! small piece takes, as a whole, the part that most of its area is nearest to on the body.
std::vector<int> input_labels_from_proxy(const Proxy& proxy, const Mesh& input,
                                         const std::vector<int>& proxy_triangle_labels);

//! Gives every small piece of `proxy` the part of the nearest labelled body surface of the
//! input (area-weighted vote of its triangles), in place; the body keeps its labels. Used where
//! a method labels the input itself (the `nearest` method). No-op without small pieces.
void relabel_small_pieces(const Proxy& proxy, const Mesh& input, std::vector<int>& input_triangle_labels);

}  // namespace segtransfer
