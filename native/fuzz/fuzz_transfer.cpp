// The whole transfer on small random meshes, by every method the build knows (auto, nearest,
// skeleton: drawn from the bytes): a source with labels and three targets, small sample counts
// and a short correspondence time bound so one input runs in milliseconds. Intake refusals are
// fine; a target failing with error_kind "internal" is a finding.
#include "fuzz_common.h"
#include "fuzz_soup.h"

#include "segtransfer/mesh/intake.h"
#include "segtransfer/transfer/pipeline.h"

#include <memory>

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace segtransfer;
    FuzzedDataProvider in(data, size);
    TransferOptions options;
    options.jobs = 1;
    const std::vector<std::string> methods = transfer_methods();
    options.method = methods[in.ConsumeIntegralInRange<std::size_t>(0, methods.size() - 1)];
    options.correspond.max_seconds = 0.2;
    // The volume proxy of a tiny soup would otherwise be a full-size mesh (thousands of
    // triangles analysed per input): keep it as small as the options allow.
    options.proxy.min_triangles = 100;
    options.proxy.max_triangles = in.ConsumeIntegralInRange<int>(100, 1500);
    options.intake.allow_non_manifold = true;
    options.intake.drop_zero_area = in.ConsumeBool();
    options.align.samples = in.ConsumeIntegralInRange<int>(1, 120);
    options.align.coarse_samples = in.ConsumeIntegralInRange<int>(1, 60);
    options.align.icp_iterations = in.ConsumeIntegralInRange<int>(0, 8);
    options.align.refine_candidates = in.ConsumeIntegralInRange<int>(0, 25);
    const bool bad = in.ConsumeBool();
    const PolygonSoup source_soup = fuzz::draw_soup(in, 24, 30, bad);
    const PolygonSoup target_soup = fuzz::draw_soup(in, 24, 30, bad);
    const PolygonSoup other_soup = fuzz::draw_soup(in, 12, 12, bad);
    fuzz::expect_clean([&] {
        Report report;
        const Mesh source = intake_polygons(source_soup, options.intake, report);
        const Mesh target = intake_polygons(target_soup, options.intake, report);
        Labels labels;
        for (int p = 0; p < source.polygon_count; ++p)
            labels.ids.push_back(in.ConsumeIntegralInRange<int>(-1, 4));
        if (in.ConsumeBool()) labels.names = {"a", "b", "c", "d", "e"};
        std::vector<const Mesh*> targets = {&target, &source};
        std::unique_ptr<Mesh> other;
        try {
            other = std::make_unique<Mesh>(intake_polygons(other_soup, options.intake, report));
            targets.push_back(other.get());
        } catch (const InputError&) {
        }
        const auto results = transfer_labels(source, labels, targets, options, {}, report);
        for (std::size_t i = 0; i < results.size(); ++i) {
            const auto& r = results[i];
            if (r.error_kind == "internal") fuzz::finding("transfer", r.error.c_str());
            if (r.ok && static_cast<int>(r.labels.size()) != targets[i]->polygon_count)
                fuzz::finding("transfer", "labels of the wrong length");
        }
        (void)transfer_report_json(report, results, {"t", "s", "o"}, labels);
    });
    return 0;
}
