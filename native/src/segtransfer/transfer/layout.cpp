#include "segtransfer/transfer/layout.h"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>

namespace segtransfer {

LayoutProfile part_layout(const Mesh& mesh, const MeshEdges& edges,
                          const std::vector<int>& triangle_labels) {
    LayoutProfile profile;
    const size_t nt = std::min(mesh.triangles.size(), triangle_labels.size());
    std::vector<int> parts;
    double labelled_area = 0;
    std::vector<double> areas(nt);
    for (size_t t = 0; t < nt; ++t) {
        if (triangle_labels[t] < 0) continue;
        areas[t] = triangle_area(mesh, static_cast<int>(t));
        labelled_area += areas[t];
        parts.push_back(triangle_labels[t]);
    }
    std::sort(parts.begin(), parts.end());
    parts.erase(std::unique(parts.begin(), parts.end()), parts.end());
    if (parts.size() < 2 || !(labelled_area > 0)) return profile;
    const int np = static_cast<int>(parts.size());
    // each labelled triangle's part as an index into `parts`, found once
    std::vector<int> slot(nt, -1);
    for (size_t t = 0; t < nt; ++t)
        if (triangle_labels[t] >= 0)
            slot[t] = static_cast<int>(std::lower_bound(parts.begin(), parts.end(),
                                                        triangle_labels[t]) - parts.begin());
    // mean[i][j]: area-weighted mean distance of part j's triangles from part i's vertices
    std::vector<std::vector<double>> mean(np, std::vector<double>(np, -1.0));
    tbb::parallel_for(0, np, [&](int i) {
        std::vector<char> sources(mesh.vertex_count(), 0);
        for (size_t t = 0; t < nt; ++t)
            if (slot[t] == i)
                for (int v : mesh.triangles[t]) sources[v] = 1;
        const std::vector<double> dist = edge_distances_from(mesh, edges, sources);
        std::vector<double> sum(np, 0.0), area(np, 0.0);
        for (size_t t = 0; t < nt; ++t) {
            if (slot[t] < 0) continue;
            const auto& f = mesh.triangles[t];
            const double d = (dist[f[0]] + dist[f[1]] + dist[f[2]]) / 3.0;
            if (!std::isfinite(d)) continue;
            sum[slot[t]] += areas[t] * d;
            area[slot[t]] += areas[t];
        }
        for (int j = 0; j < np; ++j)
            if (area[j] > 0) mean[i][j] = sum[j] / area[j];
    });
    const double unit = std::sqrt(labelled_area);
    for (int i = 0; i < np; ++i)
        for (int j = i + 1; j < np; ++j)
            if (mean[i][j] >= 0 && mean[j][i] >= 0)
                profile[{parts[i], parts[j]}] = 0.5 * (mean[i][j] + mean[j][i]) / unit;
    return profile;
}

double layout_distance(const LayoutProfile& source, const AreaShares& source_shares,
                       const LayoutProfile& target) {
    // the pairs both have, with their weights
    std::vector<double> s, t, w;
    for (const auto& [pair, value] : source) {
        const auto it = target.find(pair);
        const auto a = source_shares.find(pair.first), b = source_shares.find(pair.second);
        if (it == target.end() || a == source_shares.end() || b == source_shares.end()) continue;
        s.push_back(value);
        t.push_back(it->second);
        w.push_back(std::sqrt(a->second * b->second));
    }
    double weights = 0, ms = 0, mt = 0;
    for (size_t i = 0; i < w.size(); ++i) weights += w[i], ms += w[i] * s[i], mt += w[i] * t[i];
    if (w.size() < 3 || !(weights > 0)) return 0.0;
    ms /= weights;
    mt /= weights;
    double cov = 0, vs = 0, vt = 0;
    for (size_t i = 0; i < w.size(); ++i) {
        cov += w[i] * (s[i] - ms) * (t[i] - mt);
        vs += w[i] * (s[i] - ms) * (s[i] - ms);
        vt += w[i] * (t[i] - mt) * (t[i] - mt);
    }
    if (!(vs > 0) || !(vt > 0)) return 0.0;
    return 1.0 - cov / std::sqrt(vs * vt);
}

BorderProfile part_borders(const Mesh& mesh, const MeshEdges& edges,
                           const std::vector<int>& triangle_labels) {
    BorderProfile profile;
    const int nt = static_cast<int>(std::min(mesh.triangles.size(), triangle_labels.size()));
    double total = 0.0;
    for (int e = 0; e < edges.edge_count(); ++e) {
        const int b = edges.face_offsets[e], end = edges.face_offsets[e + 1];
        for (int i = b; i < end; ++i)
            for (int j = i + 1; j < end; ++j) {
                const int fi = edges.faces[i], fj = edges.faces[j];
                if (fi >= nt || fj >= nt) continue;
                const int a = triangle_labels[fi], c = triangle_labels[fj];
                if (a < 0 || c < 0 || a == c) continue;
                profile[{std::min(a, c), std::max(a, c)}] += edges.lengths[e];
                total += edges.lengths[e];
            }
    }
    if (total > 0.0)
        for (auto& [pair, length] : profile) length /= total;
    return profile;
}

double foreign_border_share(const BorderProfile& source, const BorderProfile& target,
                            double min_share) {
    double foreign = 0.0;
    for (const auto& [pair, share] : target) {
        const auto it = source.find(pair);
        if (it == source.end() || it->second < min_share) foreign += share;
    }
    return foreign;
}

}  // namespace segtransfer
