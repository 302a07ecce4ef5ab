#include "segtransfer/core/errors.h"

#include <sstream>

namespace segtransfer::detail {

void assert_failed(const char* condition, const char* file, int line, const std::string& message) {
    std::ostringstream out;
    out << "internal error: " << message << " (" << condition << " failed at " << file << ":"
        << line << ")";
    throw InternalError(out.str());
}

}  // namespace segtransfer::detail
