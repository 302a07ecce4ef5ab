#include "segtransfer/core/progress.h"

#include "segtransfer/core/errors.h"

namespace segtransfer {

void Progress::report(double fraction, const std::string& what) const {
    if (callback_) callback_(fraction, what);
}

void Progress::check() const {
    if (cancelled()) throw CancelledError("cancelled by the caller");
}

}  // namespace segtransfer
