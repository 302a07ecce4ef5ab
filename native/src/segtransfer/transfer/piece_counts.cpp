// Part piece counts and their repair (piece_counts.h).

#include "segtransfer/transfer/piece_counts.h"

#include <algorithm>
#include <cstdlib>
#include <numeric>
#include <set>

namespace segtransfer {
namespace {

// The pieces of a labelling: each triangle's piece, each piece's part and area.
struct Pieces {
    std::vector<int> of_triangle;
    std::vector<int> part;
    std::vector<double> area;
};

Pieces pieces_of(const Mesh& mesh, const MeshEdges& edges, const std::vector<double>& areas,
                 const std::vector<int>& labels) {
    Pieces p;
    p.of_triangle = connected_segments(mesh, edges, labels);
    const int n = p.of_triangle.empty()
                      ? 0
                      : *std::max_element(p.of_triangle.begin(), p.of_triangle.end()) + 1;
    p.part.assign(n, -1);
    p.area.assign(n, 0.0);
    for (size_t t = 0; t < labels.size(); ++t) {
        p.part[p.of_triangle[t]] = labels[t];
        p.area[p.of_triangle[t]] += areas[t];
    }
    return p;
}

bool counted(const Pieces& p, int s, double min_area) {
    return p.part[s] >= 0 && p.area[s] >= min_area;
}

std::map<int, int> counts_of(const Pieces& p, double min_area) {
    std::map<int, int> counts;
    for (size_t s = 0; s < p.part.size(); ++s)
        if (counted(p, static_cast<int>(s), min_area)) ++counts[p.part[s]];
    return counts;
}

int count_of(const std::map<int, int>& counts, int part) {
    const auto it = counts.find(part);
    return it == counts.end() ? 0 : it->second;
}

// Sum over the parts of either of |count - source count|.
int mismatch(const std::map<int, int>& counts, const std::map<int, int>& source) {
    std::set<int> parts;
    for (const auto& [part, n] : counts) parts.insert(part);
    for (const auto& [part, n] : source) parts.insert(part);
    int m = 0;
    for (int part : parts) m += std::abs(count_of(counts, part) - count_of(source, part));
    return m;
}

double total_of(const std::vector<double>& areas) {
    return std::accumulate(areas.begin(), areas.end(), 0.0);
}

// Labels that tell regions apart too: one value per (part, region); -1 stays -1.
std::vector<int> refined(const std::vector<int>& labels, const std::vector<int>& regions) {
    if (regions.size() != labels.size()) return labels;  // none given
    const int n = 1 + std::max(0, *std::max_element(regions.begin(), regions.end()) + 1);
    std::vector<int> out(labels.size());
    for (size_t t = 0; t < labels.size(); ++t)
        out[t] = labels[t] < 0 ? -1 : labels[t] * n + (regions[t] + 1);
    return out;
}

}  // namespace

std::map<int, int> part_piece_counts(const Mesh& mesh, const MeshEdges& edges,
                                     const std::vector<int>& triangle_labels, double min_share) {
    const std::vector<double> areas = triangle_areas(mesh);
    return counts_of(pieces_of(mesh, edges, areas, triangle_labels), min_share * total_of(areas));
}

std::vector<int> triangle_links(const Mesh& mesh, const Skeleton& skeleton) {
    std::vector<int> node_link(skeleton.node_count(), -1);
    for (size_t l = 0; l < skeleton.links.size(); ++l)
        for (int node : skeleton.links[l].nodes)
            if (!skeleton.is_junction(node)) node_link[node] = static_cast<int>(l);
    std::vector<int> out(mesh.triangle_count(), -1);
    for (int t = 0; t < mesh.triangle_count(); ++t) {
        int link[3];
        for (int k = 0; k < 3; ++k) {
            const int v = mesh.triangles[t][k];
            const int node = skeleton.collapsed_into(v);
            link[k] = node >= 0 ? node_link[node] : -1;
        }
        out[t] = link[1] == link[2] ? link[1] : link[0];
    }
    return out;
}

std::vector<PieceMove> repair_piece_counts(
    const Mesh& mesh, const MeshEdges& edges, std::vector<int>& triangle_labels,
    const std::vector<int>& triangle_regions, const std::map<int, int>& source_counts,
    const AreaShares& source_shares,
    const LabelFarness& distance, const PieceRepairOptions& options) {
    const std::vector<double> areas = triangle_areas(mesh);
    const double total = total_of(areas);
    const double min_area = options.min_share * total;
    std::vector<PieceMove> moves;
    if (!(total > 0)) return moves;  // no area: nothing to measure
    double current = distance(triangle_labels);
    for (int round = 0; round < options.max_rounds; ++round) {
        const std::map<int, int> counts =
            counts_of(pieces_of(mesh, edges, areas, triangle_labels), min_area);
        const int before = mismatch(counts, source_counts);
        // The candidate pieces (of one part and one region) of at least min_share, each with
        // its triangles and its part.
        const Pieces pieces =
            pieces_of(mesh, edges, areas, refined(triangle_labels, triangle_regions));
        std::vector<std::vector<int>> members(pieces.part.size());
        for (size_t t = 0; t < triangle_labels.size(); ++t)
            members[pieces.of_triangle[t]].push_back(static_cast<int>(t));
        std::vector<int> candidates;
        for (size_t c = 0; c < pieces.part.size(); ++c)
            if (counted(pieces, static_cast<int>(c), min_area)) candidates.push_back(static_cast<int>(c));
        const auto part_of = [&](int c) { return triangle_labels[members[c].front()]; };
        // Part areas (shares of the whole) now, and how far a part's would be from the
        // source's after gaining `gain` (negative: losing).
        const AreaShares shares = part_area_shares(areas, triangle_labels);
        const auto off = [&](int part, double gain) {
            const auto now = shares.find(part);
            const auto source = source_shares.find(part);
            return std::abs((now == shares.end() ? 0.0 : now->second) + gain -
                            (source == source_shares.end() ? 0.0 : source->second));
        };
        PieceMove best;
        std::vector<int> best_labels;
        std::vector<int> trial;
        // A trial labelling is kept as the best so far when its counts are allowed
        // (`need_fewer`: nearer the source's than now; else no farther) and it lowers the
        // distance by min_gain, more than any before.
        const auto consider = [&](bool need_fewer, const PieceMove& move) {
            const int m = mismatch(counts_of(pieces_of(mesh, edges, areas, trial), min_area),
                                   source_counts);
            if (need_fewer ? m >= before : m > before) return;
            const double d = distance(trial);
            if (d > current - options.min_gain || (!best_labels.empty() && d >= best.after)) return;
            best = move;
            best.before = current;
            best.after = d;
            best_labels = trial;
        };
        // Moves: a piece to a part with fewer pieces than the source's.
        for (const auto& [to, n] : source_counts) {
            if (to < 0 || count_of(counts, to) >= n) continue;
            for (int c : candidates) {
                const int from = part_of(c);
                const double x = pieces.area[c] / total;
                // Both parts' areas must get nearer the source's: the piece is what the one
                // has too much of and the other too little.
                if (from == to || off(from, -x) >= off(from, 0.0) || off(to, x) >= off(to, 0.0))
                    continue;
                trial = triangle_labels;
                for (int t : members[c]) trial[t] = to;
                consider(true, {from, to, x, 0.0, 0.0, false});
            }
        }
        // Swaps: two pieces of different parts exchange them.
        if (options.swaps)
            for (size_t i = 0; i < candidates.size(); ++i)
                for (size_t j = i + 1; j < candidates.size(); ++j) {
                    const int a = candidates[i], b = candidates[j];
                    const int pa = part_of(a), pb = part_of(b);
                    const double xa = pieces.area[a] / total, xb = pieces.area[b] / total;
                    // Neither part's area may get farther from the source's.
                    if (pa == pb || off(pa, xb - xa) > off(pa, 0.0) + 1e-12 ||
                        off(pb, xa - xb) > off(pb, 0.0) + 1e-12)
                        continue;
                    trial = triangle_labels;
                    for (int t : members[a]) trial[t] = pb;
                    for (int t : members[b]) trial[t] = pa;
                    consider(false, {pa, pb, xa + xb, 0.0, 0.0, true});
                }
        if (best_labels.empty()) break;
        triangle_labels = std::move(best_labels);
        current = best.after;
        moves.push_back(best);
    }
    return moves;
}

}  // namespace segtransfer
