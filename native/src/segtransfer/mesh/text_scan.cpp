#include "segtransfer/mesh/text_scan.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>

namespace segtransfer::detail {

std::string read_file_bytes(const std::string& path) {
    std::error_code ec;
    if (std::filesystem::is_directory(path, ec)) io_fail(path, "is a folder, not a file");
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> file(std::fopen(path.c_str(), "rb"),
                                                          &std::fclose);
    if (!file) io_fail(path, std::string("cannot open (") + std::strerror(errno) + ")");
    std::string data;
    const auto size = std::filesystem::file_size(path, ec);
    if (!ec) data.reserve(static_cast<std::size_t>(size));
    char chunk[1 << 16];
    std::size_t got;
    while ((got = std::fread(chunk, 1, sizeof chunk, file.get())) > 0) data.append(chunk, got);
    if (std::ferror(file.get())) io_fail(path, std::string("read failed (") + std::strerror(errno) + ")");
    return data;
}

void io_fail(const std::string& path, const std::string& message) {
    throw IoError(path + ": " + message);
}

void io_fail_line(const std::string& path, long line, const std::string& message) {
    throw IoError(path + " line " + std::to_string(line) + ": " + message);
}

void require_text(const std::string& path, std::string_view data, const char* format) {
    for (std::size_t i = 0; i < data.size(); ++i) {
        const unsigned char c = static_cast<unsigned char>(data[i]);
        if (c < 0x20 && !is_space(static_cast<char>(c))) {
            char hex[8];
            std::snprintf(hex, sizeof hex, "0x%02x", c);
            io_fail(path, std::string("not a text ") + format + " file (binary byte " + hex +
                              " at offset " + std::to_string(i) + ")");
        }
    }
}

std::string quote(std::string_view token) {
    std::string out = "'";
    const std::size_t n = std::min<std::size_t>(token.size(), 24);
    for (std::size_t i = 0; i < n; ++i) {
        const unsigned char c = static_cast<unsigned char>(token[i]);
        out += (c >= 0x20 && c < 0x7f) ? static_cast<char>(c) : '?';
    }
    if (token.size() > n) out += "...";
    return out + "'";
}

std::string lower_extension(const std::string& path) {
    std::string ext = std::filesystem::path(path).extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return ext;
}

}  // namespace segtransfer::detail
