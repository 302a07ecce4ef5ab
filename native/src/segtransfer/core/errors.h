#pragma once
//! \file errors.h
//! Exception types of segtransfer and the release-mode assert for internal invariants.

#include <stdexcept>
#include <string>

namespace segtransfer {

//! Base of every error segtransfer raises on purpose.
class Error : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

//! Bad user data: names the problem and the element (face 17, vertex 3, line 9 of a file).
class InputError : public Error {
public:
    using Error::Error;
};

//! A file could not be read or written: names the file and, where it applies, the line.
class IoError : public Error {
public:
    using Error::Error;
};

//! The caller asked to stop (cancel token); nothing partial was returned.
class CancelledError : public Error {
public:
    using Error::Error;
};

//! An internal invariant was broken: a bug in segtransfer, never bad user data.
class InternalError : public Error {
public:
    using Error::Error;
};

namespace detail {
[[noreturn]] void assert_failed(const char* condition, const char* file, int line,
                                const std::string& message);
}  // namespace detail

}  // namespace segtransfer

//! Internal invariant check that stays on in release builds and throws InternalError
//! (never aborts, so the Python host survives). User data must never reach it.
#define ST_ASSERT(cond, msg)                                                       \
    do {                                                                           \
        if (!(cond)) ::segtransfer::detail::assert_failed(#cond, __FILE__, __LINE__, (msg)); \
    } while (0)
