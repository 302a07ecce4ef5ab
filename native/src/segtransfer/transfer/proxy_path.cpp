#include "segtransfer/transfer/proxy_path.h"

namespace segtransfer {

ProxiedMesh make_proxied(const Mesh& input, const ProxyOptions& options, const Progress& progress,
                         Report& report) {
    ProxiedMesh m;
    m.input = &input;
    m.proxy = make_proxy(input, options, progress, report);
    return m;
}

std::vector<int> working_labels(const ProxiedMesh& m, const std::vector<int>& input_triangle_labels) {
    return proxy_labels_from_input(m.proxy, *m.input, input_triangle_labels);
}

std::vector<int> input_labels(const ProxiedMesh& m, const std::vector<int>& working_triangle_labels) {
    return input_labels_from_proxy(m.proxy, *m.input, working_triangle_labels);
}

void relabel_small_pieces_of_input(const Mesh& input, const ProxyOptions& options,
                                   std::vector<int>& labels, Report& report) {
    if (options.mode == "never") return;
    StageTimer timer(report, "small_pieces");
    const Proxy pieces = find_pieces(input, options);
    const int count = pieces.small_piece_count();
    if (count == 0) return;
    const std::vector<int> before = labels;
    relabel_small_pieces(pieces, input, labels);
    int triangles = 0, changed = 0;
    for (int t = 0; t < input.triangle_count(); ++t) {
        if (!pieces.piece_small[pieces.input_piece[t]]) continue;
        ++triangles;
        changed += labels[t] != before[t] ? 1 : 0;
    }
    report.data()["small_pieces"] = {{"count", count}, {"triangles", triangles}, {"changed", changed}};
    if (changed > 0)
        report.warn("small_pieces_relabelled",
                    std::to_string(count) + " small separate pieces (" + std::to_string(triangles) +
                        " triangles) take the part of the body surface nearest to them; " +
                        std::to_string(changed) + " triangles changed part");
}

}  // namespace segtransfer
