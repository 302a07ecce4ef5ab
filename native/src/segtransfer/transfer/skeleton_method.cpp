#include "segtransfer/transfer/skeleton_method.h"

#include "segtransfer/core/errors.h"
#include "segtransfer/core/labels.h"
#include "segtransfer/mesh/intake.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <map>
#include <set>
#include <string>

namespace segtransfer {

namespace {

// Unlabelled target nodes take the label of the nearest labelled node along the skeleton
// (breadth-first by hops; ties go to the first reached, which is deterministic).
int propagate_node_labels(const Skeleton& skeleton, std::vector<int>& labels) {
    std::deque<int> queue;
    for (int n = 0; n < skeleton.node_count(); ++n)
        if (labels[n] >= 0) queue.push_back(n);
    int filled = 0;
    while (!queue.empty()) {
        const int n = queue.front();
        queue.pop_front();
        for (int m : skeleton.node_neighbors[n]) {
            if (labels[m] >= 0) continue;
            labels[m] = labels[n];
            ++filled;
            queue.push_back(m);
        }
    }
    return filled;
}

// Majority of the three corner labels; where all differ, the first corner's.
std::vector<int> triangle_labels_from_vertices(const Mesh& mesh, const std::vector<int>& vertex) {
    std::vector<int> out(mesh.triangles.size(), kUnassigned);
    for (int t = 0; t < mesh.triangle_count(); ++t) {
        const auto& f = mesh.triangles[t];
        const int a = vertex[f[0]], b = vertex[f[1]], c = vertex[f[2]];
        out[t] = (b == c) ? b : a;
    }
    return out;
}

// Passes of an area-weighted majority filter over edge-adjacent triangles: removes the jagged
// single-triangle teeth that node ownership leaves along part borders.
void smooth_labels(const Mesh& mesh, const MeshTopology& topo, std::vector<int>& labels, int rounds) {
    const auto areas = triangle_areas(mesh);
    for (int round = 0; round < rounds; ++round) {
        std::vector<int> next = labels;
        int changed = 0;
        for (int t = 0; t < mesh.triangle_count(); ++t) {
            std::map<int, double> votes;
            votes[labels[t]] += areas[t];
            for (int k = 0; k < 3; ++k) {
                const int u = topo.triangle_neighbors[t][k];
                if (u >= 0) votes[labels[u]] += areas[u];
            }
            int best = labels[t];
            double best_area = votes[best];
            for (const auto& [label, area] : votes)
                if (area > best_area) {
                    best = label;
                    best_area = area;
                }
            if (best != labels[t]) {
                next[t] = best;
                ++changed;
            }
        }
        labels.swap(next);
        if (changed == 0) break;
    }
}

}  // namespace

namespace {

// Which link pair of the correspondence each source link belongs to (-1: unmatched).
std::vector<int> link_pair_of_source_links(const Skeleton& s, const Correspondence& c) {
    std::vector<int> out(s.links.size(), -1);
    for (int k = 0; k < static_cast<int>(c.link_pairs.size()); ++k)
        for (int l : c.link_pairs[k].source_links)
            if (l >= 0 && l < static_cast<int>(out.size()) && out[l] < 0) out[l] = k;
    return out;
}

// A copy of the skeleton whose links are the node chains of the matched paths (one per link
// pair, in path order), so the volumetric analysis runs along a whole matched path.
Skeleton path_skeleton(const Skeleton& s, const std::vector<std::vector<int>>& chains) {
    Skeleton out = s;
    out.links.clear();
    for (const auto& chain : chains) out.links.push_back(SkeletonLink{chain});
    return out;
}

// Other matched paths leaving the start nodes of path pair k (oriented away from them).
std::vector<std::pair<SkeletonPath, SkeletonPath>> other_paths(
    const Skeleton& ss, const Skeleton& ts, const std::vector<SkeletonPath>& sp,
    const std::vector<SkeletonPath>& tp, int k) {
    std::vector<std::pair<SkeletonPath, SkeletonPath>> out;
    const int s0 = sp[k].nodes.front(), t0 = tp[k].nodes.front();
    auto away = [](const SkeletonPath& p, int node, bool& ok) {
        ok = true;
        if (p.nodes.front() == node) return p.nodes;
        if (p.nodes.back() == node) return std::vector<int>(p.nodes.rbegin(), p.nodes.rend());
        ok = false;
        return std::vector<int>{};
    };
    for (size_t j = 0; j < sp.size(); ++j) {
        if (static_cast<int>(j) == k || sp[j].nodes.size() < 2 || tp[j].nodes.size() < 2) continue;
        bool oks = false, okt = false;
        const auto a = away(sp[j], s0, oks);
        const auto b = away(tp[j], t0, okt);
        if (!oks || !okt) continue;
        out.push_back({make_skeleton_path(ss, a), make_skeleton_path(ts, b)});
    }
    return out;
}

double max_value(const std::vector<double>& v) {
    double m = 0.0;
    for (double x : v)
        if (std::isfinite(x)) m = std::max(m, x);
    return m;
}

// Mean position of mesh vertices along a direction.
double mean_along(const Mesh& mesh, const std::vector<int>& vertices, const Vec3& d) {
    double sum = 0.0;
    for (int v : vertices) sum += mesh.positions[v].dot(d);
    return vertices.empty() ? 0.0 : sum / vertices.size();
}

// Parameterises a band with v = 0 on the loop on the -normal side (region a of the boundary,
// whose plane normal points from a to b), so both sides' v grow the same way.
CylinderParam oriented_param(const Mesh& mesh, const std::vector<int>& band, const Vec3& normal,
                             const CylinderOptions& o, Report& report) {
    CylinderParam p = parameterize_cylinder(mesh, band, -1, o, report);
    if (!p.ok) return p;
    if (mean_along(mesh, p.loop0, normal) > mean_along(mesh, p.loop1, normal) && !p.loop1.empty())
        p = parameterize_cylinder(mesh, band, p.loop1.front(), o, report);
    return p;
}

struct MspCache {
    bool done = false;
    std::vector<MspBoundary> source, target;
    std::vector<std::pair<int, int>> matches;
};

// Final labels from the cut: each node-owner region (connected triangles of one label) belongs
// to the piece holding more than `home_share` of its area. A piece that regions of one part
// belong to takes that part; a piece that regions of several parts belong to (a boundary
// between them was not transferred) keeps the node-owner labels of its own regions and gives
// the others' triangles its largest part; a piece no region belongs to takes the area majority.
std::vector<int> label_pieces(const Mesh& mesh, const MeshTopology& topo, const SurfaceCut& cut,
                              const std::vector<int>& owner, double home_share) {
    const int nt = mesh.triangle_count();
    const auto areas = triangle_areas(mesh);
    // Node-owner regions.
    int nr = 0;
    const std::vector<int> region = same_class_pieces(topo, owner, nr);
    std::vector<int> region_label(nr, kUnassigned);
    for (int t = 0; t < nt; ++t) region_label[region[t]] = owner[t];
    std::vector<std::map<int, double>> region_in_piece(nr);
    std::vector<double> region_area(nr, 0.0);
    for (int t = 0; t < nt; ++t) {
        region_in_piece[region[t]][cut.triangle_region[t]] += areas[t];
        region_area[region[t]] += areas[t];
    }
    std::vector<int> home(nr, -1);
    const int np = cut.region_count();
    std::vector<std::map<int, double>> piece_home_labels(np), piece_all_labels(np);
    for (int r = 0; r < nr; ++r) {
        for (const auto& [piece, a] : region_in_piece[r])
            if (a > home_share * region_area[r]) home[r] = piece;
        if (home[r] >= 0) piece_home_labels[home[r]][region_label[r]] += region_area[r];
    }
    for (int t = 0; t < nt; ++t) piece_all_labels[cut.triangle_region[t]][owner[t]] += areas[t];
    auto largest = [](const std::map<int, double>& m) {
        int best = kUnassigned;
        double a = -1.0;
        for (const auto& [label, area] : m)
            if (area > a) a = area, best = label;
        return best;
    };
    std::vector<int> out(nt, kUnassigned);
    for (int t = 0; t < nt; ++t) {
        const int piece = cut.triangle_region[t];
        const auto& homes = piece_home_labels[piece];
        if (homes.empty())
            out[t] = largest(piece_all_labels[piece]);
        else if (homes.size() == 1)
            out[t] = homes.begin()->first;
        else
            out[t] = home[region[t]] == piece ? owner[t] : largest(homes);
    }
    return out;
}

struct RefineInput {
    const Mesh& source;
    const AnalysedMesh& sa;
    const std::vector<int>& source_labels;
    const Mesh& target;
    const AnalysedMesh& ta;
    const Correspondence& c;
};

// The chapter-5 refinement of the node-owner labels `owner` (returned changed where it worked).
std::vector<int> refine_labels(const RefineInput& in, const std::vector<int>& owner,
                               const SkeletonTransferOptions& o, const Progress& progress,
                               Report& report) {
    StageTimer timer(report, "transfer.refine");
    const auto& stopo = in.sa.functions.topology;
    const auto& ttopo = in.ta.functions.topology;
    nlohmann::json per_boundary = nlohmann::json::array();
    const BoundarySet bs =
        extract_boundaries(in.source, stopo, in.source_labels, o.boundaries, report);
    if (bs.boundaries.empty()) {
        report.data()["skeleton_transfer"]["boundaries"] = per_boundary;
        return owner;
    }
    const auto links = associate_boundaries(bs.boundaries, in.sa.skeleton, o.association, report);
    const auto pair_of = link_pair_of_source_links(in.sa.skeleton, in.c);
    std::vector<std::vector<int>> schains, tchains;
    for (const auto& lp : in.c.link_pairs) {
        schains.push_back(lp.source_nodes);
        tchains.push_back(lp.target_nodes);
    }
    const Skeleton sps = path_skeleton(in.sa.skeleton, schains);
    const Skeleton tps = path_skeleton(in.ta.skeleton, tchains);
    std::vector<SkeletonPath> spath, tpath;
    for (size_t k = 0; k < schains.size(); ++k) {
        spath.push_back(make_skeleton_path(sps, schains[k]));
        tpath.push_back(make_skeleton_path(tps, tchains[k]));
    }
    const RayMesh srm(in.source, stopo);
    const RayMesh trm(in.target, ttopo);
    const double smax = max_value(in.sa.functions.agd_raw), tmax = max_value(in.ta.functions.agd_raw);
    const double geodesic_scale = smax > 0.0 && tmax > 0.0 ? tmax / smax : 1.0;
    std::vector<MspCache> msp(schains.size());
    // Target vertices where the node-owner labels change, per pair of labels: a transferred
    // boundary must land near the border the skeleton already put between the same parts.
    std::map<std::pair<int, int>, std::vector<int>> owner_border;
    for (int v = 0; v < in.target.vertex_count(); ++v) {
        std::set<int> around;
        for (int k = ttopo.vertex_triangle_start[v]; k < ttopo.vertex_triangle_start[v + 1]; ++k)
            around.insert(owner[ttopo.vertex_triangles[k]]);
        for (auto a = around.begin(); a != around.end(); ++a)
            for (auto c = std::next(a); c != around.end(); ++c) owner_border[{*a, *c}].push_back(v);
    }
    std::vector<std::vector<int>> loops;
    int transferred = 0;
    for (int i = 0; i < static_cast<int>(bs.boundaries.size()); ++i) {
        progress.check();
        const Boundary& b = bs.boundaries[i];
        const std::string where = "boundary " + std::to_string(i);
        nlohmann::json entry = {{"boundary", i}, {"labels", {b.label_a, b.label_b}}};
        auto skip = [&](const std::string& code, const std::string& why) {
            if (!code.empty()) report.skip(code, why, where);
            entry["transferred"] = false;
            entry["reason"] = why;
            per_boundary.push_back(entry);
        };
        const size_t warnings_before = report.warnings().size();
        auto skip_by_block = [&](const std::string& what) {
            // The block already recorded a skip with its own code; name it in the entry.
            std::string why = what;
            if (report.warnings().size() > warnings_before)
                why += " (" + report.warnings().back().code + ")";
            skip("", why);
        };
        if (b.label_a < 0 || b.label_b < 0) {
            skip("transfer_boundary_unlabelled", "the boundary borders an unlabelled region");
            continue;
        }
        const int link = links[i].point.link;
        const int k = link >= 0 && link < static_cast<int>(pair_of.size()) ? pair_of[link] : -1;
        if (k < 0) {
            skip("transfer_boundary_unmatched_link",
                 "its source link has no counterpart on the target skeleton");
            continue;
        }
        if (spath[k].nodes.size() < 2 || tpath[k].nodes.size() < 2 || !(spath[k].length() > 0.0) ||
            !(tpath[k].length() > 0.0)) {
            skip("transfer_boundary_short_path", "its matched skeleton path has no length");
            continue;
        }
        // 5.3: the link ratio on the target.
        MspCache& m = msp[k];
        if (!m.done && o.volumetric_ratio) {
            m.source = find_msp_boundaries(in.source, stopo, in.sa.functions.msp_gradient, sps, k,
                                           o.volumetric, report);
            m.target = find_msp_boundaries(in.target, ttopo, in.ta.functions.msp_gradient, tps, k,
                                           o.volumetric, report);
            m.matches = match_msp_boundaries(m.source, m.target, o.volumetric);
            m.done = true;
        }
        const double rs = path_ratio_of(sps, spath[k], links[i].point.position);
        const double rt = infer_target_ratio(rs, m.source, m.target, m.matches);
        entry["source_ratio"] = rs;
        entry["target_ratio"] = rt;
        // 5.4: frames, normal, cutting regions.
        const FramePair frames = consistent_frames(sps, spath[k], rs, tps, tpath[k], rt,
                                                   other_paths(sps, tps, spath, tpath, k), o.cutting_region);
        const Vec3 nt = transfer_normal(b.plane.normal, frames);
        const CuttingRegion sr = source_cutting_region(srm, sps, spath[k], frames.source.origin,
                                                       frames.source, b, o.cutting_region, report, where);
        if (!sr.ok) {
            skip_by_block("no source cutting region");
            continue;
        }
        const double rsrc = path_radius(sps, spath[k], rs), rtgt = path_radius(tps, tpath[k], rt);
        const double ray_scale = rsrc > 0.0 && rtgt > 0.0 ? rtgt / rsrc : geodesic_scale;
        const CuttingRegion tr = target_cutting_region(
            trm, tps, tpath[k], frames.target.origin, nt, frames.target, sr, ray_scale,
            sr.expansion * geodesic_scale, o.cutting_region, report, where);
        if (!tr.ok) {
            skip_by_block("no target cutting region");
            continue;
        }
        // 5.5: parameterise both bands, align u (eq. 5.3), map the boundary.
        const CylinderParam ps = oriented_param(in.source, sr.triangles, b.plane.normal, o.cylinder, report);
        if (!ps.ok) {
            skip_by_block("the source cutting region is not a band");
            continue;
        }
        const CylinderParam pt = oriented_param(in.target, tr.triangles, nt, o.cylinder, report);
        if (!pt.ok) {
            skip_by_block("the target cutting region is not a band");
            continue;
        }
        std::vector<Vec3> sl, tl;
        for (int v : ps.loop0) sl.push_back(in.source.positions[v]);
        for (int v : pt.loop0) tl.push_back(in.target.positions[v]);
        const auto av = alignment_values(sl, frames.source, tl, frames.target);
        std::vector<double> su, tu;
        for (int v : ps.loop0) su.push_back(ps.u[ps.local_index(v)]);
        for (int v : pt.loop0) tu.push_back(pt.u[pt.local_index(v)]);
        const double uo = align_u_offset(su, av[0], tu, av[1], o.cylinder);
        auto uv = vertex_uv(ps, b.loop);
        if (uv.size() < 3) {
            skip("transfer_boundary_outside_region", "the boundary is not inside its cutting region");
            continue;
        }
        for (auto& p : uv) p.x() += uo;
        const auto points = map_to_surface(in.target, pt, uv);
        std::vector<Snaxel> snaxels = snaxels_from_points(in.target, points);
        // 5.6: the snake.
        std::vector<int> seeds;
        if (o.use_snakes) {
            const SnakeReference ref = make_snake_reference(in.source, b.loop, in.sa.functions.feature,
                                                            b.plane.centroid, b.plane.normal, nt, o.snakes);
            const SnakeResult r = refine_boundary(in.target, ttopo, in.ta.functions.feature, snaxels,
                                                  ref, 0.0, o.snakes, progress, report);
            seeds = r.nearest_vertices;
            entry["snake"] = {{"iterations", r.iterations}, {"converged", r.converged},
                              {"residual", r.residual}, {"feature_weight", r.feature_weight}};
        } else {
            for (const Snaxel& s : snaxels)
                seeds.push_back(s.b < 0 || s.t < 0.5 ? s.a : s.b);
        }
        if (seeds.size() < 3) {
            skip("transfer_boundary_degenerate", "the mapped boundary has fewer than three points");
            continue;
        }
        auto loop = snap_loop(in.target, ttopo, seeds, i, report);
        if (loop.empty()) {
            skip_by_block("the mapped boundary could not be snapped to mesh edges");
            continue;
        }
        // Plausibility: mean distance of the loop to the node-owner border of the same parts.
        const auto border = owner_border.find({std::min(b.label_a, b.label_b), std::max(b.label_a, b.label_b)});
        const double reach = o.max_border_shift * std::max(rtgt, ttopo.mean_edge_length);
        double shift = std::numeric_limits<double>::infinity();
        if (border != owner_border.end()) {
            double sum = 0.0;
            for (int v : loop) {
                double near = std::numeric_limits<double>::infinity();
                for (int w : border->second)
                    near = std::min(near, (in.target.positions[v] - in.target.positions[w]).squaredNorm());
                sum += std::sqrt(near);
            }
            shift = sum / loop.size();
        }
        entry["border_shift"] = std::isfinite(shift) ? nlohmann::json(shift) : nlohmann::json(nullptr);
        if (!(shift <= reach)) {
            skip("transfer_boundary_implausible",
                 border == owner_border.end()
                     ? "the skeleton gave these two parts no common border on the target"
                     : "the transferred boundary lies " + std::to_string(shift) +
                           " from where the skeleton puts the border of these parts (more than " +
                           std::to_string(reach) + ")");
            continue;
        }
        loops.push_back(std::move(loop));
        entry["transferred"] = true;
        entry["u_offset"] = uo;
        entry["frames_constrained"] = frames.constrained;
        per_boundary.push_back(entry);
        ++transferred;
    }
    report.set_counter("skeleton_transfer.boundaries", static_cast<double>(bs.boundaries.size()));
    report.set_counter("skeleton_transfer.boundaries_transferred", transferred);
    report.data()["skeleton_transfer"]["boundaries"] = per_boundary;
    if (loops.empty()) return owner;
    const SurfaceCut cut = cut_surface(in.target, ttopo, loops, o.labels_out, report);
    return label_pieces(in.target, ttopo, cut, owner, o.home_share);
}

// The target nodes whose matched source node owns a labelled vertex (Skeleton's owned vertices,
// not only those that collapsed into it: a limb's link nodes mostly have none). Labelled: on a
// labelled source triangle, or, without triangle labels, collapsed into a labelled node.
int matched_by_ownership(const Mesh& source, const Skeleton& ss,
                         const std::vector<int>* source_triangle_labels,
                         const std::vector<int>& source_node_labels, const Skeleton& ts,
                         const Correspondence& c) {
    std::vector<char> labelled;
    if (source_triangle_labels) {
        labelled = labelled_vertices(source, *source_triangle_labels);
    } else {
        labelled.assign(source.vertex_count(), 0);
        for (int v = 0; v < source.vertex_count(); ++v) {
            const int n = ss.collapsed_into(v);
            labelled[v] = n >= 0 && n < static_cast<int>(source_node_labels.size()) &&
                          source_node_labels[n] >= 0;
        }
    }
    std::vector<char> stands(ss.node_count(), 0);
    for (int s = 0; s < ss.node_count(); ++s)
        for (int v : ss.vertices_of(s, NodeVertices::owned))
            if (v >= 0 && v < source.vertex_count() && labelled[v]) stands[s] = 1;
    int matched = 0;
    for (int n = 0; n < ts.node_count(); ++n) {
        const int s = c.target_node_match[n];
        if (s >= 0 && s < ss.node_count() && stands[s]) ++matched;
    }
    return matched;
}

std::vector<int> transfer_impl(const Mesh& source, const AnalysedMesh& source_analysis,
                               const std::vector<int>* source_triangle_labels,
                               const std::vector<int>& source_node_labels, const Mesh& target,
                               const AnalysedMesh& target_analysis,
                               const CorrespondOptions& correspond,
                               const SkeletonTransferOptions& options, const Progress& progress,
                               Report& report) {
    if (options.home_share < 0.0 || options.home_share >= 1.0)
        throw InputError("skeleton_transfer.home_share must be in [0, 1)");
    if (!(options.max_border_shift >= 0.0))
        throw InputError("skeleton_transfer.max_border_shift must be >= 0");
    if (source_triangle_labels && static_cast<int>(source_triangle_labels->size()) != source.triangle_count())
        throw InputError("the source has " + std::to_string(source.triangle_count()) +
                         " triangles but " + std::to_string(source_triangle_labels->size()) +
                         " triangle labels were given");
    const Skeleton& ts = target_analysis.skeleton;
    const Correspondence c = match_skeletons(source_analysis.skeleton, source_analysis.functions,
                                             ts, target_analysis.functions, correspond, progress,
                                             report);
    StageTimer timer(report, "transfer");
    std::vector<int> node_labels(ts.nodes.size(), kUnassigned);
    int matched = 0;
    for (int n = 0; n < ts.node_count(); ++n) {
        const int s = c.target_node_match[n];
        if (s >= 0 && s < static_cast<int>(source_node_labels.size())) {
            node_labels[n] = source_node_labels[s];
            if (node_labels[n] >= 0) ++matched;
        }
    }
    if (matched == 0)
        throw InputError("the skeleton correspondence matched no labelled part of the source");
    const int matched_owned = matched_by_ownership(source, source_analysis.skeleton,
                                                   source_triangle_labels, source_node_labels, ts, c);
    // Source parts that no target node took: listed, not forced onto the target.
    std::set<int> source_parts(source_node_labels.begin(), source_node_labels.end());
    if (source_triangle_labels)
        source_parts.insert(source_triangle_labels->begin(), source_triangle_labels->end());
    source_parts.erase(kUnassigned);
    const std::set<int> taken(node_labels.begin(), node_labels.end());
    nlohmann::json missing = nlohmann::json::array();
    for (int part : source_parts)
        if (!taken.count(part)) {
            missing.push_back(part);
            report.warn("skeleton_part_missing",
                        "no target skeleton node corresponds to this source part; it is left off the target",
                        "part " + std::to_string(part));
        }
    const int propagated = propagate_node_labels(ts, node_labels);
    std::vector<int> vertex_labels(target.positions.size(), kUnassigned);
    for (int v = 0; v < target.vertex_count(); ++v) {
        const int n = ts.collapsed_into(v);
        if (n >= 0) vertex_labels[v] = node_labels[n];
    }
    auto labels = triangle_labels_from_vertices(target, vertex_labels);
    smooth_labels(target, target_analysis.functions.topology, labels, options.smoothing_rounds);
    double anchored_residual = std::numeric_limits<double>::quiet_NaN();
    if (options.anchored_labels) {
        std::vector<int> source_labels;
        if (source_triangle_labels) {
            source_labels = *source_triangle_labels;
        } else {  // the source's node labels, through the node owning each triangle's first corner
            const Skeleton& ss = source_analysis.skeleton;
            source_labels.assign(source.triangle_count(), kUnassigned);
            for (int t = 0; t < source.triangle_count(); ++t) {
                const int v = source.triangles[t][0];
                const int n = ss.collapsed_into(v);
                if (n >= 0 && n < static_cast<int>(source_node_labels.size())) source_labels[t] = source_node_labels[n];
            }
        }
        const AnchoredLabels anchored =
            anchored_labels(source, source_analysis.functions.topology, source_analysis.skeleton,
                            source_labels, target, ts, c, options.anchored, report);
        // A part no target node took (listed above as missing) is not brought back here.
        for (int t = 0; t < target.triangle_count(); ++t)
            if (anchored.triangle_labels[t] >= 0 && taken.count(anchored.triangle_labels[t]))
                labels[t] = anchored.triangle_labels[t];
        smooth_labels(target, target_analysis.functions.topology, labels, options.anchored.smoothing_rounds);
        anchored_residual = anchored.residual;
    }
    report.data()["skeleton_transfer"] = {
        {"target_nodes", ts.node_count()},
        {"target_nodes_matched", matched},
        {"target_nodes_matched_owned", matched_owned},
        {"target_nodes_propagated", propagated},
        {"tree_nodes_explored", c.tree_nodes_explored},
        {"stopped_early", c.stopped_early},
        {"log10_leaf_cost", c.log10_leaf_cost},
        {"unmatched_source_links", c.unmatched_source_links.size()},
        {"unmatched_target_links", c.unmatched_target_links.size()},
        {"source_parts_without_counterpart", missing},
        {"refined", false}};
    if (std::isfinite(anchored_residual))
        report.data()["skeleton_transfer"]["anchored_residual"] = anchored_residual;
    if (!options.refine_boundaries) return labels;
    if (!source_triangle_labels) {
        report.warn("skeleton_refine_needs_labels",
                    "boundary refinement needs the source's triangle labels; node-owner labels are used");
        return labels;
    }
    const RefineInput in{source, source_analysis, *source_triangle_labels, target, target_analysis, c};
    labels = refine_labels(in, labels, options, progress, report);
    report.data()["skeleton_transfer"]["refined"] = true;
    return labels;
}

}  // namespace

std::vector<int> transfer_by_skeleton(const Mesh& source, const AnalysedMesh& source_analysis,
                                      const std::vector<int>& source_triangle_labels,
                                      const std::vector<int>& source_node_labels,
                                      const Mesh& target, const AnalysedMesh& target_analysis,
                                      const CorrespondOptions& correspond,
                                      const SkeletonTransferOptions& options,
                                      const Progress& progress, Report& report) {
    return transfer_impl(source, source_analysis, &source_triangle_labels, source_node_labels,
                         target, target_analysis, correspond, options, progress, report);
}

std::vector<int> transfer_by_skeleton(const Mesh& source, const AnalysedMesh& source_analysis,
                                      const std::vector<int>& source_node_labels,
                                      const Mesh& target, const AnalysedMesh& target_analysis,
                                      const CorrespondOptions& correspond,
                                      const SkeletonTransferOptions& options,
                                      const Progress& progress, Report& report) {
    return transfer_impl(source, source_analysis, nullptr, source_node_labels, target,
                         target_analysis, correspond, options, progress, report);
}

}  // namespace segtransfer
