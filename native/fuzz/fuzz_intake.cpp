// Mesh intake from arrays (what Blender and the Python module hand over): arbitrary positions,
// sizes and indices, all intake options; then the label mappings on the result.
#include "fuzz_common.h"
#include "fuzz_soup.h"

#include "segtransfer/mesh/intake.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace segtransfer;
    FuzzedDataProvider in(data, size);
    IntakeOptions options;
    options.allow_non_manifold = in.ConsumeBool();
    options.drop_zero_area = in.ConsumeBool();
    const PolygonSoup soup = fuzz::draw_soup(in, 40, 60, true);
    fuzz::expect_clean([&] {
        Report report;
        const Mesh mesh = intake_polygons(soup, options, report);
        if (mesh.triangles.size() != mesh.triangle_polygon.size())
            fuzz::finding("intake", "triangle_polygon has the wrong length");
        for (const auto& t : mesh.triangles)
            for (int v : t)
                if (v < 0 || v >= mesh.vertex_count()) fuzz::finding("intake", "triangle index out of range");
        std::vector<int> polygon_labels(mesh.polygon_count);
        for (int& v : polygon_labels) v = in.ConsumeIntegralInRange<int>(-1, 3);
        const auto tri = triangle_labels_from_polygons(mesh, polygon_labels);
        const auto back = polygon_labels_from_triangles(mesh, tri);
        for (int p = 0; p < mesh.polygon_count; ++p)
            if (back[p] != polygon_labels[p] && back[p] != kUnassigned)
                fuzz::finding("intake", "polygon -> triangle -> polygon labels changed");
        validate_labels(mesh, Labels{polygon_labels, {}});
    });
    return 0;
}
