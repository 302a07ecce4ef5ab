#pragma once
//! \file progress.h
//! Progress reporting and cooperative cancellation for long stages.

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

namespace segtransfer {

//! Shared flag a caller sets to ask running work to stop. Thread-safe.
class CancelToken {
public:
    void cancel() { cancelled_.store(true); }
    bool cancelled() const { return cancelled_.load(); }

private:
    std::atomic<bool> cancelled_{false};
};

//! Callback signature: fraction of the whole job done in [0, 1] and a short stage text.
using ProgressCallback = std::function<void(double fraction, const std::string& what)>;

//! Passed down the stages. `check()` throws CancelledError when cancellation was requested;
//! stages call it often (at least every few milliseconds of work).
class Progress {
public:
    Progress() = default;
    Progress(ProgressCallback callback, std::shared_ptr<CancelToken> cancel)
        : callback_(std::move(callback)), cancel_(std::move(cancel)) {}

    void report(double fraction, const std::string& what) const;
    void check() const;
    bool cancelled() const { return cancel_ && cancel_->cancelled(); }
    const std::shared_ptr<CancelToken>& cancel_token() const { return cancel_; }

private:
    ProgressCallback callback_;
    std::shared_ptr<CancelToken> cancel_;
};

//! The progress of `parts` sub-tasks that run at once, reported to `parent` as their mean (each
//! part's fraction and the mean never decrease). Parts report from any thread; the parent's
//! callback is called by one at a time.
class MeanProgress {
public:
    MeanProgress(const Progress& parent, int parts) : parent_(parent), fractions_(parts, 0.0) {}

    void report(int part, double fraction, const std::string& what);
    //! A Progress that reports as `part`, with the parent's cancellation.
    Progress part(int part);

private:
    const Progress& parent_;
    std::vector<double> fractions_;
    double reported_ = 0.0;
    std::mutex mutex_;
};

}  // namespace segtransfer
