// The .seg reader on arbitrary bytes; the first byte chooses the mesh's face count.
#include "fuzz_common.h"

#include "segtransfer/mesh/io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace segtransfer;
    if (size < 1) return 0;
    const int face_count = data[0] == 255 ? -1 : data[0];
    const std::string path = fuzz::write_input(data + 1, size - 1, "input.seg");
    fuzz::expect_clean([&] {
        const Labels labels = read_labels_file(path, face_count);
        if (static_cast<int>(labels.ids.size()) != face_count)
            fuzz::finding(".seg", "read a label count different from the face count");
        write_seg(path + ".out.seg", labels.ids);
    });
    return 0;
}
