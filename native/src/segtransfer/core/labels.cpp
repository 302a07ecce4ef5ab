#include "segtransfer/core/labels.h"

#include <algorithm>

namespace segtransfer {

int Labels::part_count() const {
    int max_id = -1;
    for (int v : ids) max_id = std::max(max_id, v);
    return std::max(max_id + 1, static_cast<int>(names.size()));
}

}  // namespace segtransfer
