// The PLY reader on arbitrary bytes, then intake of whatever it read.
#include "fuzz_common.h"

#include "segtransfer/mesh/intake.h"
#include "segtransfer/mesh/io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace segtransfer;
    const std::string path = fuzz::write_input(data, size, "input.ply");
    fuzz::expect_clean([&] {
        const PolygonSoup soup = read_mesh_file(path);
        Report report;
        IntakeOptions options;
        options.allow_non_manifold = size % 2 == 0;
        options.drop_zero_area = size % 3 == 0;
        (void)intake_polygons(soup, options, report);
    });
    return 0;
}
