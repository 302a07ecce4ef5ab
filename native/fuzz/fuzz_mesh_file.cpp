// One mesh reader (OFF, OBJ or PLY: FUZZ_MESH_EXTENSION, set per harness by CMakeLists.txt) on
// arbitrary bytes, then intake of whatever it read. Built as fuzz_off, fuzz_obj and fuzz_ply.
#include "fuzz_common.h"

#include "segtransfer/mesh/intake.h"
#include "segtransfer/mesh/io.h"

#ifndef FUZZ_MESH_EXTENSION
#error "FUZZ_MESH_EXTENSION (\"off\", \"obj\" or \"ply\") must be defined"
#endif

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace segtransfer;
    const std::string path = fuzz::write_input(data, size, "input." FUZZ_MESH_EXTENSION);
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
