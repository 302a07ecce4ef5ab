#include "segtransfer/core/progress.h"

#include "segtransfer/core/errors.h"

#include <algorithm>

namespace segtransfer {

void Progress::report(double fraction, const std::string& what) const {
    if (callback_) callback_(fraction, what);
}

void MeanProgress::report(int part, double fraction, const std::string& what) {
    std::lock_guard<std::mutex> lock(mutex_);
    fractions_[part] = std::max(fractions_[part], std::min(1.0, fraction));
    double sum = 0.0;
    for (double f : fractions_) sum += f;
    reported_ = std::max(reported_, sum / std::max<size_t>(1, fractions_.size()));
    parent_.report(reported_, what);
}

Progress MeanProgress::part(int part) {
    return Progress([this, part](double f, const std::string& what) { report(part, f, what); },
                    parent_.cancel_token());
}

void Progress::check() const {
    if (cancelled()) throw CancelledError("cancelled by the caller");
}

}  // namespace segtransfer
