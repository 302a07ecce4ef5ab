#pragma once
// Shared by the harnesses: what counts as a finding. segtransfer's own errors for bad input
// (InputError, IoError) are the expected outcome; an InternalError (a broken invariant),
// any other exception, a crash, a sanitizer report, a hang or a huge allocation is a finding.

#include "segtransfer/core/errors.h"

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <string>

namespace segtransfer::fuzz {

//! A file in the temporary folder holding `size` bytes; one per process and extension.
inline std::string write_input(const uint8_t* data, size_t size, const std::string& name) {
    static const std::string dir = [] {
        const char* shm = "/dev/shm";
        return std::string(access(shm, W_OK) == 0 ? shm : "/tmp");
    }();
    const std::string path = dir + "/segtransfer_fuzz_" + std::to_string(getpid()) + "_" + name;
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    return path;
}

[[noreturn]] inline void finding(const char* what, const char* message) {
    std::fprintf(stderr, "segtransfer fuzz finding: %s: %s\n", what, message);
    std::abort();
}

//! Runs `f`; bad-input errors are fine, anything else aborts (libFuzzer saves the input).
template <class F>
void expect_clean(F&& f) {
    try {
        f();
    } catch (const InputError&) {
    } catch (const IoError&) {
    } catch (const InternalError& e) {
        finding("InternalError (ST_ASSERT)", e.what());
    } catch (const std::exception& e) {
        finding("unexpected exception", e.what());
    }
}

}  // namespace segtransfer::fuzz
