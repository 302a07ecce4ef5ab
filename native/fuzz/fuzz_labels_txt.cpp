// The _labels.txt reader on arbitrary bytes (first byte: face count), then a write/read round
// trip of what it read.
#include "fuzz_common.h"

#include "segtransfer/mesh/io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    using namespace segtransfer;
    if (size < 1) return 0;
    const int face_count = data[0] == 255 ? -1 : data[0];
    const std::string path = fuzz::write_input(data + 1, size - 1, "input_labels.txt");
    fuzz::expect_clean([&] {
        const Labels labels = read_labels_file(path, face_count);
        if (static_cast<int>(labels.ids.size()) != face_count)
            fuzz::finding("_labels.txt", "read a label count different from the face count");
        for (int v : labels.ids)
            if (v < -1 || v >= static_cast<int>(labels.names.size()))
                fuzz::finding("_labels.txt", "a label value outside the names");
        const std::string out = path + ".out_labels.txt";
        write_labels_txt(out, labels);
        (void)read_labels_file(out, face_count);
    });
    return 0;
}
