#pragma once
// Scoring a skeleton correspondence of two generated shapes against their known parts: is each
// source link matched to the link of the same part, and are left and right ever swapped?

#include "fixtures/shapes.h"
#include "segtransfer/analysis/surface_functions.h"
#include "segtransfer/correspond/correspond.h"
#include "segtransfer/mesh/intake.h"
#include "segtransfer/skeleton/skeleton.h"

#include <map>
#include <sstream>
#include <string>
#include <vector>

namespace segtransfer::test {

//! Issue 11's generated pairs: the source of `body` (8k faces, fine part names) and its target
//! variant v of 4: pose 0.5, pose 1.0, proportion 0.6, 12k faces (each its own seed).
inline fixtures::ShapeParams shapes_source(fixtures::Body body) {
    fixtures::ShapeParams base;
    base.fine_names = true;
    base.target_faces = 8000;
    base.body = body;
    return base;
}
inline fixtures::ShapeParams shapes_variant(const fixtures::ShapeParams& base, int v) {
    fixtures::ShapeParams p = base;
    p.seed = 21 + v;
    if (v == 0) p.pose = 0.5;
    if (v == 1) p.pose = 1.0;
    if (v == 2) p.proportion = 0.6;
    if (v == 3) p.target_faces = 12000;
    return p;
}

//! A generated shape with its analysis and skeleton.
struct Prepared {
    fixtures::Shape shape;
    Mesh mesh;
    SurfaceFunctions functions;
    Skeleton skeleton;
    std::vector<int> node_part;  //!< per skeleton node: index into shape.parts (majority), -1
};

inline Prepared prepare(const fixtures::ShapeParams& params, const SkeletonOptions& skeleton = {}) {
    Prepared p;
    p.shape = fixtures::make_shape(params);
    p.mesh = fixtures::to_mesh(p.shape);
    Report report;
    p.functions = analyse_surface(p.mesh, AnalysisOptions{}, Progress(), report);
    p.skeleton = extract_skeleton(p.mesh, p.functions, skeleton, Progress(), report);
    std::vector<int> triangle_part(p.mesh.triangle_count());
    for (int t = 0; t < p.mesh.triangle_count(); ++t)
        triangle_part[t] = p.shape.face_part[p.mesh.triangle_polygon[t]];
    p.node_part = majority_node_labels(p.skeleton, p.mesh, triangle_part, NodeVertices::owned);
    return p;
}

//! Majority part (by length) of a run of nodes.
inline int path_part(const Prepared& p, const std::vector<int>& nodes) {
    std::map<int, double> w;
    for (size_t i = 0; i + 1 < nodes.size(); ++i) {
        const double len = (p.skeleton.nodes[nodes[i]].position - p.skeleton.nodes[nodes[i + 1]].position).norm();
        w[p.node_part[nodes[i]]] += 0.5 * len;
        w[p.node_part[nodes[i + 1]]] += 0.5 * len;
    }
    if (nodes.size() == 1) w[p.node_part[nodes[0]]] += 1.0;
    int best = -1;
    double bw = -1.0;
    for (const auto& [part, weight] : w)
        if (part >= 0 && weight > bw) best = part, bw = weight;
    return best;
}

//! The part of a shape nearest the torso on the chain from `part` up (the limb it belongs to).
inline int limb_of(const fixtures::Shape& s, int part) {
    while (part >= 0 && s.parts[part].parent >= 0 && s.parts[s.parts[part].parent].parent >= 0)
        part = s.parts[part].parent;
    return part;
}

struct LinkScore {
    int links = 0;    //!< source links with a part
    int right = 0;    //!< matched to a target path of the same part (or the same limb and side)
    int swaps = 0;    //!< matched to the mirror part (left <-> right)
    int unmatched = 0;
    std::string text;  //!< one line per wrong link
};

inline LinkScore score_links(const Prepared& src, const Prepared& tgt, const Correspondence& c) {
    LinkScore out;
    std::ostringstream o;
    for (size_t l = 0; l < src.skeleton.links.size(); ++l) {
        const int sp = path_part(src, src.skeleton.links[l].nodes);
        if (sp < 0) continue;
        ++out.links;
        const auto& sp_part = src.shape.parts[sp];
        if (c.source_link_match[l].empty()) {
            ++out.unmatched;
            o << " link " << l << " (" << sp_part.name << ") unmatched;";
            continue;
        }
        std::vector<int> nodes;
        for (int tl : c.source_link_match[l]) {
            const auto& n = tgt.skeleton.links[tl].nodes;
            nodes.insert(nodes.end(), n.begin(), n.end());
        }
        const int tp = path_part(tgt, nodes);
        const std::string tname = tp >= 0 ? tgt.shape.parts[tp].name : "?";
        const int sl = limb_of(src.shape, sp);
        const int tlimb = tp >= 0 ? limb_of(tgt.shape, tp) : -1;
        const bool same = tname == sp_part.name ||
                          (tlimb >= 0 && src.shape.parts[sl].name == tgt.shape.parts[tlimb].name &&
                           tgt.shape.parts[tp].side == sp_part.side);
        if (same) {
            ++out.right;
            continue;
        }
        const bool swap = tp >= 0 && sp_part.side != fixtures::Side::Center &&
                          tgt.shape.parts[tp].side != fixtures::Side::Center &&
                          tgt.shape.parts[tp].side != sp_part.side;
        out.swaps += swap;
        o << " link " << l << " (" << sp_part.name << ") -> " << tname << (swap ? " SWAP" : "") << ";";
    }
    out.text = o.str();
    return out;
}

}  // namespace segtransfer::test
