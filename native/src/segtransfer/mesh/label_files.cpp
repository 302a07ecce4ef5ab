// Label files (.seg, _labels.txt) and the atomic text write every writer goes through.
#include "segtransfer/mesh/io.h"

#include "segtransfer/mesh/text_scan.h"

#include <unistd.h>

#include <atomic>
#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <unordered_map>

namespace segtransfer {

using detail::io_fail;
using detail::io_fail_line;
using detail::is_blank;
using detail::LineScanner;
using detail::parse_integer;
using detail::quote;
using detail::Tokens;

namespace {

bool ends_with(const std::string& s, const std::string& suffix) {
    if (s.size() < suffix.size()) return false;
    for (std::size_t i = 0; i < suffix.size(); ++i)
        if (std::tolower(static_cast<unsigned char>(s[s.size() - suffix.size() + i])) != suffix[i])
            return false;
    return true;
}

void check_face_count(const std::string& path, int face_count) {
    if (face_count < 0)
        throw IoError(path + ": face count " + std::to_string(face_count) + " is negative");
}

std::string trim(std::string_view s) {
    std::size_t b = 0, e = s.size();
    while (b < e && detail::is_space(s[b])) ++b;
    while (e > b && detail::is_space(s[e - 1])) --e;
    return std::string(s.substr(b, e - b));
}

}  // namespace

Labels read_seg(const std::string& path, int face_count) {
    check_face_count(path, face_count);
    const std::string data = detail::read_file_bytes(path);
    detail::require_text(path, data, ".seg");
    LineScanner lines(data);
    std::string_view line, token;
    Labels labels;
    labels.ids.reserve(std::min<std::size_t>(static_cast<std::size_t>(face_count), data.size() / 2 + 1));
    long first_blank = 0;
    while (lines.next(line)) {
        Tokens tokens(line);
        if (!tokens.next(token)) {
            if (first_blank == 0) first_blank = lines.number();  // fine if only more follow
            continue;
        }
        if (first_blank != 0)
            io_fail_line(path, first_blank,
                         "blank line inside the file (line i holds the segment of face i)");
        long long value;
        if (!parse_integer(token, value))
            io_fail_line(path, lines.number(), "segment " + quote(token) + " is not an integer");
        if (value < kUnassigned || value > INT32_MAX)
            io_fail_line(path, lines.number(),
                         "segment " + std::to_string(value) + " is out of range (must be >= -1)");
        if (tokens.next(token))
            io_fail_line(path, lines.number(), "expected one segment number, got more (" + quote(token) + ")");
        if (static_cast<long long>(labels.ids.size()) >= face_count)
            io_fail(path, "has more lines than the mesh has faces (" + std::to_string(face_count) + ")");
        labels.ids.push_back(static_cast<int>(value));
    }
    if (static_cast<int>(labels.ids.size()) != face_count)
        io_fail(path, "has " + std::to_string(labels.ids.size()) + " lines but the mesh has " +
                          std::to_string(face_count) + " faces (one line per face)");
    return labels;
}

Labels read_labels_txt(const std::string& path, int face_count) {
    check_face_count(path, face_count);
    const std::string data = detail::read_file_bytes(path);
    detail::require_text(path, data, "_labels.txt");
    LineScanner lines(data);
    std::string_view line, token;
    Labels labels;
    labels.ids.assign(static_cast<std::size_t>(face_count), kUnassigned);
    std::vector<long> listed_on(static_cast<std::size_t>(face_count), 0);
    std::unordered_map<std::string, int> id_of;
    // Pairs of lines: a part name, then its faces (1-based). Blank lines between pairs are
    // tolerated; the faces line always follows its name (it may be blank: an empty part). A
    // file ending right after a name is truncated (write_labels_txt always writes the faces
    // line), not an empty part: an error naming the line.
    while (lines.next(line)) {
        if (is_blank(line)) continue;
        const long name_line = lines.number();
        const std::string name = trim(line);
        long long number;
        {
            Tokens tokens(line);
            tokens.next(token);
            if (parse_integer(token, number))
                io_fail_line(path, name_line, "expected a part name, got face numbers");
        }
        auto [it, added] = id_of.emplace(name, static_cast<int>(labels.names.size()));
        if (added) labels.names.push_back(name);
        const int id = it->second;
        if (!lines.next(line))
            io_fail_line(path, name_line,
                         "the file ends after part name " + quote(name) +
                             " without its line of face numbers (truncated? an empty part needs "
                             "an empty line after its name)");
        Tokens tokens(line);
        while (tokens.next(token)) {
            if (!parse_integer(token, number))
                io_fail_line(path, lines.number(), "face number " + quote(token) + " is not an integer");
            if (number < 1 || number > face_count)
                io_fail_line(path, lines.number(),
                             "face " + std::to_string(number) + " out of range (mesh has " +
                                 std::to_string(face_count) + " faces, numbered from 1)");
            const std::size_t f = static_cast<std::size_t>(number - 1);
            if (listed_on[f] != 0)
                io_fail_line(path, lines.number(),
                             "face " + std::to_string(number) + " is listed twice (already in part '" +
                                 labels.names[labels.ids[f]] + "' on line " +
                                 std::to_string(listed_on[f]) + ")");
            listed_on[f] = lines.number();
            labels.ids[f] = id;
        }
    }
    return labels;
}

Labels read_labels_file(const std::string& path, int face_count) {
    if (ends_with(path, ".seg")) return read_seg(path, face_count);
    if (ends_with(path, ".txt")) return read_labels_txt(path, face_count);
    io_fail(path, "unknown label file type (use .seg or _labels.txt)");
}

void write_seg(const std::string& path, const std::vector<int>& labels) {
    std::string out;
    out.reserve(labels.size() * 3);
    char buffer[16];
    for (int v : labels) {
        out.append(buffer, std::to_chars(buffer, buffer + sizeof buffer, v).ptr);
        out += '\n';
    }
    write_text_file_atomic(path, out);
}

void write_labels_txt(const std::string& path, const Labels& labels) {
    // Faces grouped by label through a sort, not a vector per label value: values may be sparse
    // (one face with label 2000000000 must not allocate 2e9 lists).
    std::vector<std::pair<int, int>> keyed;  // (label, 1-based face)
    keyed.reserve(labels.ids.size());
    for (std::size_t f = 0; f < labels.ids.size(); ++f)
        if (labels.ids[f] >= 0) keyed.push_back({labels.ids[f], static_cast<int>(f) + 1});
    std::sort(keyed.begin(), keyed.end());
    std::string out;
    char buffer[16];
    for (std::size_t s = 0; s < keyed.size();) {
        const int v = keyed[s].first;
        std::vector<int> faces;
        for (; s < keyed.size() && keyed[s].first == v; ++s) faces.push_back(keyed[s].second);
        // Unnamed parts get "part_<v>"; a name must not look like a face list.
        std::string name = v < static_cast<int>(labels.names.size()) ? labels.names[v] : "";
        if (name.empty()) name = "part_" + std::to_string(v);
        if (name.find_first_of("\r\n") != std::string::npos)
            io_fail(path, "part name " + quote(name) + " contains a line break");
        out += name;
        out += '\n';
        for (std::size_t k = 0; k < faces.size(); ++k) {
            if (k) out += ' ';
            out.append(buffer, std::to_chars(buffer, buffer + sizeof buffer, faces[k]).ptr);
        }
        out += '\n';
    }
    write_text_file_atomic(path, out);
}

void write_text_file_atomic(const std::string& path, const std::string& text) {
    namespace fs = std::filesystem;
    static std::atomic<unsigned> counter{0};
    const fs::path target(path);
    const fs::path temp = target.parent_path() /
                          ("." + target.filename().string() + ".tmp" + std::to_string(::getpid()) +
                           "_" + std::to_string(counter++));
    std::FILE* file = std::fopen(temp.c_str(), "wb");
    if (!file) io_fail(path, std::string("cannot write (") + std::strerror(errno) + ")");
    const bool written = std::fwrite(text.data(), 1, text.size(), file) == text.size();
    const int write_errno = errno;
    const bool closed = std::fclose(file) == 0;
    if (!written || !closed) {
        std::remove(temp.c_str());
        io_fail(path, std::string("write failed (") + std::strerror(written ? errno : write_errno) + ")");
    }
    std::error_code ec;
    fs::rename(temp, target, ec);
    if (ec) {
        std::remove(temp.c_str());
        io_fail(path, "cannot replace the file (" + ec.message() + ")");
    }
}

}  // namespace segtransfer
