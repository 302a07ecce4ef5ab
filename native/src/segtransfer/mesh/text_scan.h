#pragma once
//! \file text_scan.h
//! Internal helpers of the file readers: whole-file reads, line and token scanning over a buffer,
//! locale-independent number parsing (std::from_chars), IoError messages with file and line.

#include "segtransfer/core/errors.h"

#include <charconv>
#include <cstddef>
#include <string>
#include <string_view>

namespace segtransfer::detail {

//! Reads the whole file; IoError "<path>: cannot open (...)" when it is missing or unreadable.
std::string read_file_bytes(const std::string& path);

[[noreturn]] void io_fail(const std::string& path, const std::string& message);
[[noreturn]] void io_fail_line(const std::string& path, long line, const std::string& message);

//! Throws when the buffer holds bytes no text file has (NUL and other control characters).
void require_text(const std::string& path, std::string_view data, const char* format);

//! A token quoted for a message: at most 24 characters, unprintable bytes as '?'.
std::string quote(std::string_view token);

//! Lowercase extension with the dot (".off"), or "" when there is none.
std::string lower_extension(const std::string& path);

inline bool is_space(char c) {
    return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v';
}

//! Lines of a buffer; '\n', "\r\n" and lone '\r' end a line; numbers start at 1.
class LineScanner {
public:
    explicit LineScanner(std::string_view text) : text_(text) {}
    bool next(std::string_view& line) {
        if (pos_ >= text_.size()) return false;
        std::size_t end = pos_;
        while (end < text_.size() && text_[end] != '\n' && text_[end] != '\r') ++end;
        line = text_.substr(pos_, end - pos_);
        if (end < text_.size() && text_[end] == '\r') {
            ++end;
            if (end < text_.size() && text_[end] == '\n') ++end;
        } else if (end < text_.size()) {
            ++end;
        }
        pos_ = end;
        ++number_;
        return true;
    }
    long number() const { return number_; }
    std::size_t remaining() const { return text_.size() - pos_; }
    std::size_t position() const { return pos_; }

private:
    std::string_view text_;
    std::size_t pos_ = 0;
    long number_ = 0;
};

//! Whitespace-separated tokens of one line.
class Tokens {
public:
    explicit Tokens(std::string_view line) : line_(line) {}
    bool next(std::string_view& token) {
        while (pos_ < line_.size() && is_space(line_[pos_])) ++pos_;
        if (pos_ >= line_.size()) return false;
        const std::size_t start = pos_;
        while (pos_ < line_.size() && !is_space(line_[pos_])) ++pos_;
        token = line_.substr(start, pos_ - start);
        return true;
    }
    int count_rest() const {
        Tokens copy = *this;
        std::string_view t;
        int n = 0;
        while (copy.next(t)) ++n;
        return n;
    }

private:
    std::string_view line_;
    std::size_t pos_ = 0;
};

//! The line without a '#' comment.
inline std::string_view strip_comment(std::string_view line) {
    const std::size_t hash = line.find('#');
    return hash == std::string_view::npos ? line : line.substr(0, hash);
}

inline bool is_blank(std::string_view line) {
    for (char c : line)
        if (!is_space(c)) return false;
    return true;
}

//! Whole token as a double (leading '+' allowed, "nan"/"inf" accepted); false otherwise.
inline bool parse_double(std::string_view token, double& out) {
    const char* first = token.data();
    const char* last = first + token.size();
    if (first != last && *first == '+') ++first;
    const auto [ptr, ec] = std::from_chars(first, last, out);
    return ec == std::errc() && ptr == last;
}

//! Whole token as a long long (leading '+' allowed); false otherwise.
inline bool parse_integer(std::string_view token, long long& out) {
    const char* first = token.data();
    const char* last = first + token.size();
    if (first != last && *first == '+') ++first;
    const auto [ptr, ec] = std::from_chars(first, last, out);
    return ec == std::errc() && ptr == last;
}

}  // namespace segtransfer::detail
