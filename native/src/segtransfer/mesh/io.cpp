// Mesh files. Small strict readers of our own rather than OpenMesh's: OpenMesh drops
// non-manifold faces while reading and reports no line numbers, but intake must see the raw
// polygon soup to name a non-manifold edge, and a user must be told which line is wrong.
#include "segtransfer/mesh/io.h"

#include "segtransfer/mesh/text_scan.h"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string_view>

namespace segtransfer {

using detail::io_fail;
using detail::io_fail_line;
using detail::is_blank;
using detail::LineScanner;
using detail::parse_double;
using detail::parse_integer;
using detail::quote;
using detail::strip_comment;
using detail::Tokens;

namespace {

std::string str(long long v) { return std::to_string(v); }

// ---------------------------------------------------------------------------------------- OFF

// Reads the next line that has content once '#' comments are removed.
bool next_content_line(LineScanner& lines, std::string_view& line) {
    while (lines.next(line)) {
        line = strip_comment(line);
        if (!is_blank(line)) return true;
    }
    return false;
}

void read_coordinates(const std::string& path, long line_number, Tokens& tokens, Vec3& out) {
    std::string_view token;
    for (int k = 0; k < 3; ++k) {
        if (!tokens.next(token))
            io_fail_line(path, line_number,
                         "expected 3 coordinates, got " + std::to_string(k));
        if (!parse_double(token, out[k]))
            io_fail_line(path, line_number, "coordinate " + quote(token) + " is not a number");
    }
}

int read_index_token(const std::string& path, long line_number, std::string_view token,
                     const char* what) {
    long long value;
    if (!parse_integer(token, value))
        io_fail_line(path, line_number, std::string(what) + " " + quote(token) + " is not an integer");
    if (value < INT32_MIN || value > INT32_MAX)
        io_fail_line(path, line_number, std::string(what) + " " + quote(token) + " is out of range");
    return static_cast<int>(value);
}

PolygonSoup read_off(const std::string& path, const std::string& data) {
    detail::require_text(path, data, "OFF");
    LineScanner lines(data);
    std::string_view line;
    if (!next_content_line(lines, line)) io_fail(path, "empty file (no OFF header)");
    Tokens header(line);
    std::string_view first;
    header.next(first);
    long long counts[3] = {0, 0, 0};
    int have = 0;
    if (first.size() >= 3 && first.substr(first.size() - 3) == "OFF") {
        // [ST][C][N]OFF: texture coordinates, colours and normals follow the coordinates and
        // are skipped. 4OFF / nOFF (other dimensions) are not meshes we can use.
        const std::string_view prefix = first.substr(0, first.size() - 3);
        for (char c : prefix)
            if (std::strchr("STCN", c) == nullptr)
                io_fail_line(path, lines.number(),
                             "unsupported OFF variant " + quote(first) + " (need 3D OFF)");
    } else {
        long long dummy;
        if (!parse_integer(first, dummy))
            io_fail_line(path, lines.number(), "expected the OFF header, got " + quote(first));
        header = Tokens(line);  // a file without the keyword: the counts start here
    }
    std::string_view token;
    long count_line = lines.number();
    while (have < 2) {
        while (have < 3 && header.next(token)) {
            if (token == "BINARY")
                io_fail_line(path, lines.number(), "binary OFF is not supported");
            if (!parse_integer(token, counts[have]) || counts[have] < 0)
                io_fail_line(path, lines.number(),
                             "expected vertex and face counts, got " + quote(token));
            ++have;
        }
        if (have >= 2) break;
        if (!next_content_line(lines, line))
            io_fail(path, "file ends before the vertex and face counts");
        header = Tokens(line);
        count_line = lines.number();
    }
    const long long nv = counts[0], nf = counts[1];
    if (nv > INT32_MAX / 4 || nf > INT32_MAX / 4)
        io_fail_line(path, count_line,
                     "header says " + str(nv) + " vertices and " + str(nf) +
                         " faces, more than segtransfer reads");
    // A vertex line takes at least 6 bytes ("0 0 0\n"), a face line 8: memory is reserved for
    // no more than what the rest of the file can hold, so a garbage count allocates nothing
    // and ends in "file ends after ...".
    const std::size_t rest = lines.remaining();
    PolygonSoup soup;
    soup.positions.reserve(std::min<std::size_t>(static_cast<std::size_t>(nv), rest / 6 + 1));
    for (long long v = 0; v < nv; ++v) {
        if (!next_content_line(lines, line))
            io_fail(path, "file ends after " + str(v) + " of " + str(nv) + " vertices");
        Tokens tokens(line);
        Vec3 p;
        read_coordinates(path, lines.number(), tokens, p);
        soup.positions.push_back(p);
    }
    soup.sizes.reserve(std::min<std::size_t>(static_cast<std::size_t>(nf), rest / 8 + 1));
    soup.indices.reserve(soup.sizes.capacity() * 3);
    for (long long f = 0; f < nf; ++f) {
        if (!next_content_line(lines, line))
            io_fail(path, "file ends after " + str(f) + " of " + str(nf) + " faces");
        Tokens tokens(line);
        tokens.next(token);
        const int n = read_index_token(path, lines.number(), token, "corner count");
        if (n < 3)
            io_fail_line(path, lines.number(),
                         "face " + str(f) + " has " + str(n) + " corners (needs at least 3)");
        for (int k = 0; k < n; ++k) {
            if (!tokens.next(token))
                io_fail_line(path, lines.number(),
                             "face " + str(f) + " lists " + str(n) + " corners but the line has " +
                                 str(k) + " indices");
            const int index = read_index_token(path, lines.number(), token, "vertex index");
            if (index < 0 || index >= nv)
                io_fail_line(path, lines.number(),
                             "face " + str(f) + " has vertex index " + str(index) +
                                 " out of range (file has " + str(nv) + " vertices)");
            soup.indices.push_back(index);
        }
        soup.sizes.push_back(n);
    }
    return soup;
}

// ---------------------------------------------------------------------------------------- OBJ

PolygonSoup read_obj(const std::string& path, const std::string& data) {
    detail::require_text(path, data, "OBJ");
    LineScanner lines(data);
    std::string_view line, token;
    PolygonSoup soup;
    long first_unknown_line = 0;
    std::string first_unknown;
    // Faces may name vertices defined further down; those are checked once all are read.
    std::vector<std::pair<int, long>> forward;  // (face, line) with a not-yet-defined vertex
    while (lines.next(line)) {
        line = strip_comment(line);
        Tokens tokens(line);
        if (!tokens.next(token)) continue;
        if (token == "v") {
            Vec3 p;
            read_coordinates(path, lines.number(), tokens, p);
            soup.positions.push_back(p);
        } else if (token == "f" || token == "fo") {
            const int face = static_cast<int>(soup.sizes.size());
            const long long defined = static_cast<long long>(soup.positions.size());
            int n = 0;
            bool has_forward = false;
            while (tokens.next(token)) {
                const std::string_view vertex = token.substr(0, token.find('/'));
                long long index;
                if (!parse_integer(vertex, index))
                    io_fail_line(path, lines.number(),
                                 "face corner " + quote(token) + " does not start with a vertex index");
                if (index == 0)
                    io_fail_line(path, lines.number(),
                                 "vertex index 0 is invalid (OBJ indices start at 1)");
                if (index < 0) {
                    index += defined;
                    if (index < 0)
                        io_fail_line(path, lines.number(),
                                     "relative vertex index " + std::string(vertex) +
                                         " points before the first vertex (" + str(defined) +
                                         " vertices so far)");
                } else {
                    index -= 1;
                    if (index >= INT32_MAX)
                        io_fail_line(path, lines.number(),
                                     "vertex index " + std::string(vertex) + " is out of range");
                    has_forward = has_forward || index >= defined;
                }
                soup.indices.push_back(static_cast<int>(index));
                ++n;
            }
            if (n < 3)
                io_fail_line(path, lines.number(),
                             "face has " + str(n) + " corners (needs at least 3)");
            soup.sizes.push_back(n);
            if (has_forward) forward.push_back({face, lines.number()});
        } else if (first_unknown_line == 0) {
            // Other records (vt, vn, g, o, s, usemtl, mtllib, l, p, ...) carry nothing we use.
            static constexpr std::string_view known[] = {
                "vt", "vn", "vp", "l", "p", "o", "g", "s", "usemtl", "mtllib", "cstype", "deg",
                "curv", "curv2", "surf", "parm", "trim", "hole", "end", "mg", "lod", "bevel",
                "c_interp", "d_interp", "usemap", "maplib", "shadow_obj", "trace_obj", "ctech",
                "stech", "bmat", "step", "call", "csh", "con", "sp", "scrv"};
            if (std::find(std::begin(known), std::end(known), token) == std::end(known)) {
                first_unknown_line = lines.number();
                first_unknown = quote(token);
            }
        }
    }
    if (!forward.empty()) {
        const int nv = static_cast<int>(soup.positions.size());
        std::vector<int> face_start(soup.sizes.size() + 1, 0);
        for (std::size_t f = 0; f < soup.sizes.size(); ++f)
            face_start[f + 1] = face_start[f] + soup.sizes[f];
        for (const auto& [face, line_number] : forward)
            for (int k = face_start[face]; k < face_start[face + 1]; ++k)
                if (soup.indices[k] >= nv)
                    io_fail_line(path, line_number,
                                 "vertex index " + str(soup.indices[k] + 1) +
                                     " out of range (file has " + str(nv) + " vertices)");
    }
    if (soup.sizes.empty() && first_unknown_line != 0)
        io_fail_line(path, first_unknown_line,
                     "unrecognised record " + first_unknown +
                         " and no faces in the file (is it an OBJ file?)");
    return soup;
}

// ---------------------------------------------------------------------------------------- PLY

enum class PlyType { int8, uint8, int16, uint16, int32, uint32, float32, float64 };

bool ply_type(std::string_view name, PlyType& type) {
    static const std::pair<std::string_view, PlyType> table[] = {
        {"char", PlyType::int8},     {"int8", PlyType::int8},       {"uchar", PlyType::uint8},
        {"uint8", PlyType::uint8},   {"short", PlyType::int16},     {"int16", PlyType::int16},
        {"ushort", PlyType::uint16}, {"uint16", PlyType::uint16},   {"int", PlyType::int32},
        {"int32", PlyType::int32},   {"uint", PlyType::uint32},     {"uint32", PlyType::uint32},
        {"float", PlyType::float32}, {"float32", PlyType::float32}, {"double", PlyType::float64},
        {"float64", PlyType::float64}};
    for (const auto& [n, t] : table)
        if (n == name) {
            type = t;
            return true;
        }
    return false;
}

int ply_size(PlyType type) {
    switch (type) {
        case PlyType::int8:
        case PlyType::uint8: return 1;
        case PlyType::int16:
        case PlyType::uint16: return 2;
        case PlyType::int32:
        case PlyType::uint32:
        case PlyType::float32: return 4;
        case PlyType::float64: return 8;
    }
    return 1;
}

bool ply_is_integer(PlyType type) { return type != PlyType::float32 && type != PlyType::float64; }

struct PlyProperty {
    std::string name;
    PlyType type = PlyType::float32;  // the value type (the item type for lists)
    bool is_list = false;
    PlyType count_type = PlyType::uint8;
};

struct PlyElement {
    std::string name;
    long long count = 0;
    std::vector<PlyProperty> properties;
    long line = 0;
};

// Reads binary values in the file's byte order; every read is bounds-checked.
class BinaryCursor {
public:
    BinaryCursor(const unsigned char* begin, const unsigned char* end, bool swap)
        : p_(begin), end_(end), swap_(swap) {}
    std::size_t remaining() const { return static_cast<std::size_t>(end_ - p_); }
    bool read(PlyType type, double& out) {
        const int n = ply_size(type);
        if (remaining() < static_cast<std::size_t>(n)) return false;
        unsigned char b[8];
        std::memcpy(b, p_, n);
        if (swap_) std::reverse(b, b + n);
        p_ += n;
        switch (type) {
            case PlyType::int8: out = static_cast<std::int8_t>(b[0]); break;
            case PlyType::uint8: out = b[0]; break;
            case PlyType::int16: out = load<std::int16_t>(b); break;
            case PlyType::uint16: out = load<std::uint16_t>(b); break;
            case PlyType::int32: out = load<std::int32_t>(b); break;
            case PlyType::uint32: out = load<std::uint32_t>(b); break;
            case PlyType::float32: out = load<float>(b); break;
            case PlyType::float64: out = load<double>(b); break;
        }
        return true;
    }
    bool skip(std::size_t bytes) {
        if (remaining() < bytes) return false;
        p_ += bytes;
        return true;
    }

private:
    template <class T>
    static T load(const unsigned char* b) {
        T v;
        std::memcpy(&v, b, sizeof v);
        return v;
    }
    const unsigned char* p_;
    const unsigned char* end_;
    bool swap_;
};

bool host_is_little_endian() {
    const std::uint16_t one = 1;
    unsigned char b;
    std::memcpy(&b, &one, 1);
    return b == 1;
}

PolygonSoup read_ply(const std::string& path, const std::string& data) {
    LineScanner lines(data);
    std::string_view line, token;
    if (!lines.next(line) || line != "ply") io_fail(path, "not a PLY file (first line is not 'ply')");
    enum class Format { none, ascii, little, big } format = Format::none;
    std::vector<PlyElement> elements;
    bool ended = false;
    while (!ended && lines.next(line)) {
        detail::require_text(path, line, "PLY header");
        Tokens tokens(line);
        if (!tokens.next(token)) continue;
        const long ln = lines.number();
        if (token == "comment" || token == "obj_info") continue;
        if (token == "end_header") {
            ended = true;
        } else if (token == "format") {
            tokens.next(token);
            if (token == "ascii") format = Format::ascii;
            else if (token == "binary_little_endian") format = Format::little;
            else if (token == "binary_big_endian") format = Format::big;
            else io_fail_line(path, ln, "unknown PLY format " + quote(token));
        } else if (token == "element") {
            PlyElement e;
            e.line = ln;
            if (!tokens.next(token)) io_fail_line(path, ln, "element without a name");
            e.name = std::string(token);
            if (!tokens.next(token) || !parse_integer(token, e.count) || e.count < 0)
                io_fail_line(path, ln, "element " + quote(e.name) + " needs a count");
            elements.push_back(std::move(e));
        } else if (token == "property") {
            if (elements.empty()) io_fail_line(path, ln, "property before any element");
            PlyProperty prop;
            if (!tokens.next(token)) io_fail_line(path, ln, "property without a type");
            if (token == "list") {
                prop.is_list = true;
                if (!tokens.next(token) || !ply_type(token, prop.count_type) ||
                    !ply_is_integer(prop.count_type))
                    io_fail_line(path, ln, "bad list count type " + quote(token));
                if (!tokens.next(token) || !ply_type(token, prop.type))
                    io_fail_line(path, ln, "unknown property type " + quote(token));
            } else if (!ply_type(token, prop.type)) {
                io_fail_line(path, ln, "unknown property type " + quote(token));
            }
            if (!tokens.next(token)) io_fail_line(path, ln, "property without a name");
            prop.name = std::string(token);
            elements.back().properties.push_back(std::move(prop));
        } else {
            io_fail_line(path, ln, "unknown header line starting with " + quote(token));
        }
    }
    if (!ended) io_fail(path, "header has no end_header line");
    if (format == Format::none) io_fail(path, "header has no format line");
    const long header_lines = lines.number();

    // Where the vertex coordinates and the face corners are.
    long long nv = 0;
    bool have_vertex = false;
    for (const PlyElement& e : elements) {
        if (e.name == "vertex") {
            if (have_vertex) io_fail_line(path, e.line, "a second vertex element");
            have_vertex = true;
            nv = e.count;
            for (const char* axis : {"x", "y", "z"})
                if (std::none_of(e.properties.begin(), e.properties.end(),
                                 [&](const PlyProperty& p) { return p.name == axis && !p.is_list; }))
                    io_fail_line(path, e.line, std::string("vertex element has no '") + axis +
                                                   "' property");
        } else if (e.name == "face" && e.count > 0 &&
                   std::none_of(e.properties.begin(), e.properties.end(), [](const PlyProperty& p) {
                       return p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index");
                   })) {
            io_fail_line(path, e.line, "face element has no vertex_indices list");
        }
    }
    if (nv > INT32_MAX / 4) io_fail(path, "header says " + str(nv) + " vertices (too many)");

    const std::size_t body_start = lines.position();
    const std::size_t body_size = data.size() - body_start;
    // Memory is reserved for no more elements than the remaining bytes can hold (at least one
    // byte per value), so a garbage count allocates nothing and ends in "data ends early".
    auto capped = [&](long long count) {
        return std::min<std::size_t>(static_cast<std::size_t>(count), body_size + 1);
    };
    PolygonSoup soup;
    soup.positions.reserve(capped(nv));
    auto is_corner_list = [](const PlyElement& e, const PlyProperty& p) {
        return e.name == "face" && p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index");
    };
    auto add_corner = [&](double value, long long f, long ln) {
        if (!(value >= 0 && value < static_cast<double>(nv)) || value != std::floor(value)) {
            // no cast before the range is known: converting 3e22 or NaN to an integer is undefined
            const bool whole = std::abs(value) < 9e18 && value == std::floor(value);
            const std::string message = "face " + str(f) + " has vertex index " +
                                        (whole ? str(static_cast<long long>(value)) : std::to_string(value)) +
                                        " out of range (file has " + str(nv) + " vertices)";
            if (ln > 0) io_fail_line(path, ln, message);
            io_fail(path, message);
        }
        soup.indices.push_back(static_cast<int>(value));
    };
    auto check_corner_count = [&](long long n, long long f, long ln) {
        if (n < 3) {
            const std::string message =
                "face " + str(f) + " has " + str(n) + " corners (needs at least 3)";
            if (ln > 0) io_fail_line(path, ln, message);
            io_fail(path, message);
        }
    };

    if (format == Format::ascii) {
        detail::require_text(path, std::string_view(data).substr(body_start), "PLY");
        LineScanner body(std::string_view(data).substr(body_start));
        for (const PlyElement& e : elements) {
            if (e.name == "face") soup.sizes.reserve(capped(e.count));
            for (long long i = 0; i < e.count; ++i) {
                if (!next_content_line(body, line))
                    io_fail(path, "file ends after " + str(i) + " of " + str(e.count) + " " +
                                      e.name + " lines");
                const long ln = header_lines + body.number();
                if (e.name == "vertex") soup.positions.emplace_back(0, 0, 0);
                Tokens tokens(line);
                const int available = tokens.count_rest();
                int used = 0;
                auto value = [&](int expected, double& out) {
                    if (!tokens.next(token))
                        io_fail_line(path, ln, "expected " + str(expected) + " values, got " +
                                                   str(available));
                    ++used;
                    if (!parse_double(token, out))
                        io_fail_line(path, ln, "value " + quote(token) + " is not a number");
                };
                int expected = static_cast<int>(e.properties.size());
                for (const PlyProperty& p : e.properties) {
                    double x;
                    value(expected, x);
                    if (!p.is_list) {
                        if (e.name == "vertex" && p.name.size() == 1 && p.name[0] >= 'x' &&
                            p.name[0] <= 'z')
                            soup.positions.back()[p.name[0] - 'x'] = x;
                        continue;
                    }
                    // range first: casting 3e22 or NaN to an integer is undefined (fuzz_ply)
                    if (!(x >= 0 && x <= available) || x != std::floor(x))
                        io_fail_line(path, ln, "list count " + quote(token) + " is not valid here");
                    const long long n = static_cast<long long>(x);
                    expected += static_cast<int>(n);
                    const bool corners = is_corner_list(e, p);
                    if (corners) check_corner_count(n, i, ln);
                    for (long long k = 0; k < n; ++k) {
                        value(expected, x);
                        if (corners) add_corner(x, i, ln);
                    }
                    if (corners) soup.sizes.push_back(static_cast<int>(n));
                }
            }
        }
        return soup;
    }

    const bool swap = (format == Format::little) != host_is_little_endian();
    BinaryCursor cursor(reinterpret_cast<const unsigned char*>(data.data()) + body_start,
                        reinterpret_cast<const unsigned char*>(data.data()) + data.size(), swap);
    for (const PlyElement& e : elements) {
        if (e.name == "face") {
            soup.sizes.reserve(capped(e.count));
            soup.indices.reserve(capped(e.count) * 3);
        }
        // An element without properties takes no bytes: nothing to read, however large its
        // count (looping over a count of 1e18 would never end).
        if (e.properties.empty()) continue;
        auto ends_early = [&](long long i) {
            io_fail(path, "binary data ends early (" + e.name + " " + str(i) + " of " +
                              str(e.count) + ")");
        };
        for (long long i = 0; i < e.count; ++i) {
            if (e.name == "vertex") soup.positions.emplace_back(0, 0, 0);
            for (const PlyProperty& p : e.properties) {
                double x = 0;
                if (!cursor.read(p.is_list ? p.count_type : p.type, x)) ends_early(i);
                if (!p.is_list) {
                    if (e.name == "vertex" && p.name.size() == 1 && p.name[0] >= 'x' &&
                        p.name[0] <= 'z')
                        soup.positions.back()[p.name[0] - 'x'] = x;
                    continue;
                }
                if (x < 0) io_fail(path, e.name + " " + str(i) + " has a negative list count");
                const long long n = static_cast<long long>(x);  // an integer type (header)
                const std::size_t bytes = static_cast<std::size_t>(n) * ply_size(p.type);
                if (bytes > cursor.remaining()) ends_early(i);
                if (!is_corner_list(e, p)) {
                    cursor.skip(bytes);
                    continue;
                }
                check_corner_count(n, i, 0);
                for (long long k = 0; k < n; ++k) {
                    cursor.read(p.type, x);
                    add_corner(x, i, 0);
                }
                soup.sizes.push_back(static_cast<int>(n));
            }
        }
    }
    return soup;
}

// ------------------------------------------------------------------------------------ writing

void append_number(std::string& out, double x) {
    char buffer[32];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, x);
    out.append(buffer, result.ptr);
}

void append_number(std::string& out, long long x) {
    char buffer[24];
    const auto result = std::to_chars(buffer, buffer + sizeof buffer, x);
    out.append(buffer, result.ptr);
}

void check_soup_for_writing(const std::string& path, const PolygonSoup& soup) {
    std::size_t total = 0;
    for (int n : soup.sizes) {
        if (n < 0) throw IoError(path + ": cannot write a face with a negative size");
        total += static_cast<std::size_t>(n);
    }
    if (total != soup.indices.size())
        throw IoError(path + ": cannot write: face sizes add up to " + std::to_string(total) +
                      " corners but there are " + std::to_string(soup.indices.size()) + " indices");
}

void append_positions(std::string& out, const PolygonSoup& soup, const char* prefix) {
    for (const Vec3& p : soup.positions) {
        out += prefix;
        append_number(out, p.x());
        out += ' ';
        append_number(out, p.y());
        out += ' ';
        append_number(out, p.z());
        out += '\n';
    }
}

void append_faces(std::string& out, const PolygonSoup& soup, const char* prefix, bool with_count,
                  int base) {
    std::size_t at = 0;
    for (int n : soup.sizes) {
        out += prefix;
        if (with_count) append_number(out, static_cast<long long>(n));
        for (int k = 0; k < n; ++k) {
            if (with_count || k > 0) out += ' ';
            append_number(out, static_cast<long long>(soup.indices[at++]) + base);
        }
        out += '\n';
    }
}

}  // namespace

PolygonSoup read_mesh_file(const std::string& path) {
    const std::string ext = detail::lower_extension(path);
    if (ext != ".off" && ext != ".obj" && ext != ".ply")
        io_fail(path, "unsupported mesh format '" + ext + "' (use .off, .obj or .ply)");
    const std::string data = detail::read_file_bytes(path);
    if (ext == ".off") return read_off(path, data);
    if (ext == ".obj") return read_obj(path, data);
    return read_ply(path, data);
}

void write_mesh_file(const std::string& path, const PolygonSoup& soup) {
    const std::string ext = detail::lower_extension(path);
    check_soup_for_writing(path, soup);
    std::string out;
    out.reserve(soup.positions.size() * 40 + soup.indices.size() * 8 + 256);
    if (ext == ".off") {
        out += "OFF\n";
        out += std::to_string(soup.positions.size()) + " " + std::to_string(soup.sizes.size()) +
               " 0\n";
        append_positions(out, soup, "");
        append_faces(out, soup, "", true, 0);
    } else if (ext == ".obj") {
        out += "# segtransfer\n";
        append_positions(out, soup, "v ");
        append_faces(out, soup, "f ", false, 1);
    } else if (ext == ".ply") {
        const int max_size = soup.sizes.empty() ? 3 : *std::max_element(soup.sizes.begin(), soup.sizes.end());
        out += "ply\nformat ascii 1.0\ncomment segtransfer\n";
        out += "element vertex " + std::to_string(soup.positions.size()) + "\n";
        out += "property double x\nproperty double y\nproperty double z\n";
        out += "element face " + std::to_string(soup.sizes.size()) + "\n";
        out += max_size <= 255 ? "property list uchar int vertex_indices\n"
                               : "property list int int vertex_indices\n";
        out += "end_header\n";
        append_positions(out, soup, "");
        append_faces(out, soup, "", true, 0);
    } else {
        io_fail(path, "unsupported mesh format '" + ext + "' (use .off, .obj or .ply)");
    }
    write_text_file_atomic(path, out);
}

}  // namespace segtransfer
