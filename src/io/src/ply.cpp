#include "utto/io/ply.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "utto/core/error.hpp"
#include "utto/io/atomic_file.hpp"

namespace utto::io {
namespace {

enum class Type { kInt8, kUInt8, kInt16, kUInt16, kInt32, kUInt32, kFloat32, kFloat64 };

struct Property {
    std::string name;
    Type type = Type::kFloat32;
    bool is_list = false;
    Type count_type = Type::kUInt8;
};

struct Element {
    std::string name;
    int64_t count = 0;
    std::vector<Property> properties;
};

enum class Encoding { kAscii, kLittle, kBig };

size_t SizeOf(Type t) {
    switch (t) {
        case Type::kInt8:
        case Type::kUInt8:
            return 1;
        case Type::kInt16:
        case Type::kUInt16:
            return 2;
        case Type::kInt32:
        case Type::kUInt32:
        case Type::kFloat32:
            return 4;
        case Type::kFloat64:
            return 8;
    }
    return 0;
}

bool ParseType(const std::string& s, Type* t) {
    static const std::pair<const char*, Type> kNames[] = {
        {"char", Type::kInt8},      {"int8", Type::kInt8},       {"uchar", Type::kUInt8},
        {"uint8", Type::kUInt8},    {"short", Type::kInt16},     {"int16", Type::kInt16},
        {"ushort", Type::kUInt16},  {"uint16", Type::kUInt16},   {"int", Type::kInt32},
        {"int32", Type::kInt32},    {"uint", Type::kUInt32},     {"uint32", Type::kUInt32},
        {"float", Type::kFloat32},  {"float32", Type::kFloat32}, {"double", Type::kFloat64},
        {"float64", Type::kFloat64}};
    for (const auto& [name, type] : kNames) {
        if (s == name) {
            *t = type;
            return true;
        }
    }
    return false;
}

/// Sequential reader over the body of a PLY file, binary or ASCII.
class BodyReader {
  public:
    BodyReader(const std::string& path, std::string data, size_t offset, Encoding enc)
        : path_(path), data_(std::move(data)), pos_(offset), enc_(enc) {}

    /// Reads one value of element `element`, row `row` (both used only for error messages).
    double Read(Type t, const char* element, int64_t row) {
        if (enc_ == Encoding::kAscii) return ReadAscii(element, row);
        const size_t n = SizeOf(t);
        if (pos_ + n > data_.size()) {
            throw core::FileError(path_, Where(element, row),
                                  "file ends early (truncated binary body, " +
                                      std::to_string(data_.size()) + " bytes)");
        }
        unsigned char b[8];
        std::memcpy(b, data_.data() + pos_, n);
        pos_ += n;
        const bool swap = (enc_ == Encoding::kBig) == (std::endian::native == std::endian::little);
        if (swap) std::reverse(b, b + n);
        switch (t) {
            case Type::kInt8:
                return static_cast<int8_t>(b[0]);
            case Type::kUInt8:
                return b[0];
            case Type::kInt16: {
                int16_t v;
                std::memcpy(&v, b, 2);
                return v;
            }
            case Type::kUInt16: {
                uint16_t v;
                std::memcpy(&v, b, 2);
                return v;
            }
            case Type::kInt32: {
                int32_t v;
                std::memcpy(&v, b, 4);
                return v;
            }
            case Type::kUInt32: {
                uint32_t v;
                std::memcpy(&v, b, 4);
                return v;
            }
            case Type::kFloat32: {
                float v;
                std::memcpy(&v, b, 4);
                return v;
            }
            case Type::kFloat64: {
                double v;
                std::memcpy(&v, b, 8);
                return v;
            }
        }
        return 0.0;
    }

    /// Reads a list length: an integer that the rest of the body can hold.
    int64_t ReadCount(Type t, const char* element, int64_t row) {
        const double count = Read(t, element, row);
        if (!(count >= 0) || count != std::floor(count) ||
            count > static_cast<double>(data_.size() - pos_)) {
            throw core::FileError(
                path_, Where(element, row),
                "list length " + std::to_string(count) + " is not a count that fits in the file");
        }
        return static_cast<int64_t>(count);
    }

    [[nodiscard]] bool AtEnd() {
        if (enc_ == Encoding::kAscii) SkipSpace();
        return pos_ >= data_.size();
    }

  private:
    void SkipSpace() {
        while (pos_ < data_.size() && std::isspace(static_cast<unsigned char>(data_[pos_]))) ++pos_;
    }

    static std::string Where(const char* element, int64_t row) {
        return std::string(element) + " " + std::to_string(row);
    }

    double ReadAscii(const char* element, int64_t row) {
        SkipSpace();
        if (pos_ >= data_.size())
            throw core::FileError(path_, Where(element, row),
                                  "file ends early (missing ASCII values)");
        size_t end = pos_;
        while (end < data_.size() && !std::isspace(static_cast<unsigned char>(data_[end]))) ++end;
        double v = 0.0;
        const auto [ptr, ec] = std::from_chars(data_.data() + pos_, data_.data() + end, v);
        if (ec != std::errc() || ptr != data_.data() + end) {
            throw core::FileError(
                path_, Where(element, row),
                "expected a number, got '" + data_.substr(pos_, end - pos_) + "'");
        }
        pos_ = end;
        return v;
    }

    const std::string& path_;
    std::string data_;
    size_t pos_;
    Encoding enc_;
};

std::string ReadWholeFile(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw core::FileError(path, "open", "cannot open file for reading");
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

int FindProperty(const Element& e, const std::string& name) {
    for (size_t i = 0; i < e.properties.size(); ++i) {
        if (e.properties[i].name == name && !e.properties[i].is_list) return static_cast<int>(i);
    }
    return -1;
}

struct Header {
    Encoding encoding = Encoding::kAscii;
    std::vector<Element> elements;
    size_t body_offset = 0;
};

Header ParseHeader(const std::string& path, const std::string& data) {
    Header h;
    size_t pos = 0;
    int line_no = 0;
    bool have_format = false;
    auto next_line = [&](std::string* line) {
        if (pos >= data.size()) return false;
        size_t end = data.find('\n', pos);
        if (end == std::string::npos) end = data.size();
        *line = data.substr(pos, end - pos);
        if (!line->empty() && line->back() == '\r') line->pop_back();
        pos = std::min(end + 1, data.size());
        ++line_no;
        return true;
    };
    std::string line;
    if (!next_line(&line) || line != "ply")
        throw core::FileError(path, "header", "not a PLY file (first line must be 'ply')");
    while (true) {
        if (!next_line(&line)) throw core::FileError(path, "header", "no 'end_header' line");
        std::istringstream ls(line);
        std::string word;
        ls >> word;
        const std::string where = "header line " + std::to_string(line_no);
        if (word.empty() || word == "comment" || word == "obj_info") continue;
        if (word == "end_header") break;
        if (word == "format") {
            std::string fmt, version;
            ls >> fmt >> version;
            if (fmt == "ascii")
                h.encoding = Encoding::kAscii;
            else if (fmt == "binary_little_endian")
                h.encoding = Encoding::kLittle;
            else if (fmt == "binary_big_endian")
                h.encoding = Encoding::kBig;
            else
                throw core::FileError(path, where, "unknown format '" + fmt + "'");
            have_format = true;
        } else if (word == "element") {
            Element e;
            std::string count;
            ls >> e.name >> count;
            try {
                size_t used = 0;
                e.count = std::stoll(count, &used);
                if (used != count.size() || e.count < 0) throw std::invalid_argument("count");
            } catch (const std::exception&) {
                throw core::FileError(
                    path, where,
                    "element '" + e.name + "' needs a non-negative count, got '" + count + "'");
            }
            h.elements.push_back(std::move(e));
        } else if (word == "property") {
            if (h.elements.empty())
                throw core::FileError(path, where, "property before any element");
            Property p;
            std::string type;
            ls >> type;
            if (type == "list") {
                std::string ct, it;
                ls >> ct >> it >> p.name;
                p.is_list = true;
                if (!ParseType(ct, &p.count_type) || !ParseType(it, &p.type)) {
                    throw core::FileError(path, where,
                                          "unknown list types '" + ct + " " + it + "'");
                }
            } else {
                ls >> p.name;
                if (!ParseType(type, &p.type))
                    throw core::FileError(path, where, "unknown property type '" + type + "'");
            }
            if (p.name.empty()) throw core::FileError(path, where, "property without a name");
            h.elements.back().properties.push_back(p);
        } else {
            throw core::FileError(path, where, "unexpected keyword '" + word + "'");
        }
    }
    if (!have_format) throw core::FileError(path, "header", "no 'format' line");
    h.body_offset = pos;
    // Each row takes at least one byte per property (ASCII) or its scalars' and list lengths'
    // sizes (binary): a count the body cannot hold is rejected before anything is allocated.
    const auto body_bytes = static_cast<double>(data.size() - pos);
    int vertex_elements = 0, face_elements = 0;
    for (const Element& e : h.elements) {
        vertex_elements += e.name == "vertex";
        face_elements += e.name == "face";
        size_t row_bytes = 0;
        for (const Property& p : e.properties) {
            row_bytes +=
                h.encoding == Encoding::kAscii ? 1 : SizeOf(p.is_list ? p.count_type : p.type);
        }
        if (e.count > 0 &&
            (row_bytes == 0 ||
             static_cast<double>(e.count) * static_cast<double>(row_bytes) > body_bytes)) {
            throw core::FileError(path, "element " + e.name,
                                  "truncated: declares " + std::to_string(e.count) +
                                      " rows but the body holds " +
                                      std::to_string(data.size() - pos) + " bytes");
        }
    }
    if (vertex_elements > 1 || face_elements > 1)
        throw core::FileError(path, "header", "more than one vertex or face element");
    return h;
}

bool IsColorName(const std::string& n) {
    return n == "red" || n == "green" || n == "blue" || n == "alpha" || n == "r" || n == "g" ||
           n == "b" || n == "diffuse_red" || n == "diffuse_green" || n == "diffuse_blue";
}

void ReadVertices(const std::string& path, const Element& e, BodyReader& body,
                  const PlyReadOptions& opt, core::Scene* s) {
    const int ix = FindProperty(e, "x"), iy = FindProperty(e, "y"), iz = FindProperty(e, "z");
    if (ix < 0 || iy < 0 || iz < 0)
        throw core::FileError(path, "element vertex", "needs scalar properties x, y and z");
    const int inx = FindProperty(e, "nx"), iny = FindProperty(e, "ny"), inz = FindProperty(e, "nz");
    const bool normals = inx >= 0 && iny >= 0 && inz >= 0;
    if (!normals && (inx >= 0 || iny >= 0 || inz >= 0)) {
        throw core::FileError(path, "element vertex", "normals need all of nx, ny and nz");
    }
    int icolor[3] = {FindProperty(e, "red"), FindProperty(e, "green"), FindProperty(e, "blue")};
    const bool colors = opt.keep_colors && icolor[0] >= 0 && icolor[1] >= 0 && icolor[2] >= 0;

    const int64_t n = e.count;
    s->positions.resize(n, 3);
    if (normals) s->normals.resize(n, 3);
    if (colors) s->colors.resize(n, 3);
    std::vector<int> scalar_props;
    std::vector<std::vector<double>*> scalar_dst;
    for (size_t i = 0; i < e.properties.size(); ++i) {
        const auto& p = e.properties[i];
        const auto idx = static_cast<int>(i);
        if (p.is_list || idx == ix || idx == iy || idx == iz || idx == inx || idx == iny ||
            idx == inz)
            continue;
        if (IsColorName(p.name)) continue;
        scalar_props.push_back(idx);
        auto& dst = s->scalars[p.name];
        dst.assign(static_cast<size_t>(n), 0.0);
        scalar_dst.push_back(&dst);
    }
    std::vector<double> row(e.properties.size());
    for (int64_t v = 0; v < n; ++v) {
        for (size_t i = 0; i < e.properties.size(); ++i) {
            const auto& p = e.properties[i];
            if (p.is_list) {
                const int64_t count = body.ReadCount(p.count_type, "vertex", v);
                for (int64_t k = 0; k < count; ++k) body.Read(p.type, "vertex", v);
                continue;
            }
            row[i] = body.Read(p.type, "vertex", v);
        }
        for (int c = 0; c < 3; ++c) {
            const double value = row[static_cast<size_t>(c == 0 ? ix : c == 1 ? iy : iz)];
            if (!std::isfinite(value)) {
                throw core::FileError(path, "vertex " + std::to_string(v),
                                      "coordinate is not finite");
            }
            s->positions(v, c) = static_cast<float>(value);
        }
        if (normals) {
            for (int c = 0; c < 3; ++c) {
                s->normals(v, c) = static_cast<float>(row[static_cast<size_t>(c == 0   ? inx
                                                                              : c == 1 ? iny
                                                                                       : inz)]);
            }
        }
        if (colors) {
            for (int c = 0; c < 3; ++c) {
                const double value = row[static_cast<size_t>(icolor[c])];
                const bool is_float =
                    e.properties[static_cast<size_t>(icolor[c])].type == Type::kFloat32 ||
                    e.properties[static_cast<size_t>(icolor[c])].type == Type::kFloat64;
                const double scaled = is_float ? value * 255.0 : value;
                s->colors(v, c) =
                    std::isnan(scaled) ? 0 : static_cast<uint8_t>(std::clamp(scaled, 0.0, 255.0));
            }
        }
        for (size_t k = 0; k < scalar_props.size(); ++k) {
            (*scalar_dst[k])[static_cast<size_t>(v)] = row[static_cast<size_t>(scalar_props[k])];
        }
    }
}

/// A vertex index read as a double, for a message: as an integer when it is one that int64 holds
/// (casting any other double to an integer is undefined), else as the double it is.
std::string IndexText(double idx) {
    if (idx == std::floor(idx) && std::abs(idx) < 9.2e18)
        return std::to_string(static_cast<int64_t>(idx));
    std::ostringstream s;
    s << idx;
    return s.str();
}

void ReadFaces(const std::string& path, const Element& e, BodyReader& body, core::Scene* s) {
    int list_idx = -1;
    for (size_t i = 0; i < e.properties.size(); ++i) {
        const auto& p = e.properties[i];
        if (p.is_list && (p.name == "vertex_indices" || p.name == "vertex_index"))
            list_idx = static_cast<int>(i);
    }
    if (list_idx < 0)
        throw core::FileError(path, "element face", "needs a list property vertex_indices");
    std::vector<int32_t> tris;
    tris.reserve(static_cast<size_t>(e.count) * 3);
    std::map<std::string, std::vector<double>> face_scalars;
    std::vector<double> values(e.properties.size());
    const int64_t nv = s->NumVertices();
    std::vector<int64_t> poly;
    for (int64_t f = 0; f < e.count; ++f) {
        int64_t fan = 0;
        for (size_t i = 0; i < e.properties.size(); ++i) {
            const auto& p = e.properties[i];
            if (!p.is_list) {
                values[i] = body.Read(p.type, "face", f);
                continue;
            }
            const int64_t count = body.ReadCount(p.count_type, "face", f);
            if (static_cast<int>(i) != list_idx) {
                for (int64_t k = 0; k < count; ++k) body.Read(p.type, "face", f);
                continue;
            }
            poly.resize(static_cast<size_t>(count));
            for (int64_t k = 0; k < count; ++k) {
                const double idx = body.Read(p.type, "face", f);
                if (!(idx >= 0 && idx < static_cast<double>(nv))) {
                    throw core::FileError(path, "face " + std::to_string(f),
                                          "vertex index " + IndexText(idx) + " outside [0, " +
                                              std::to_string(nv) + ")");
                }
                poly[static_cast<size_t>(k)] = static_cast<int64_t>(idx);
            }
            if (count < 3)
                throw core::FileError(
                    path, "face " + std::to_string(f),
                    "a face needs at least 3 vertices, got " + std::to_string(count));
            for (int64_t k = 1; k + 1 < count; ++k) {
                tris.push_back(static_cast<int32_t>(poly[0]));
                tris.push_back(static_cast<int32_t>(poly[static_cast<size_t>(k)]));
                tris.push_back(static_cast<int32_t>(poly[static_cast<size_t>(k + 1)]));
                ++fan;
            }
        }
        for (size_t i = 0; i < e.properties.size(); ++i) {
            if (e.properties[i].is_list) continue;
            auto& dst = face_scalars[e.properties[i].name];
            for (int64_t k = 0; k < fan; ++k) dst.push_back(values[i]);
        }
    }
    s->faces.resize(static_cast<int64_t>(tris.size() / 3), 3);
    std::copy(tris.begin(), tris.end(), s->faces.data());
    s->face_scalars = std::move(face_scalars);
}

}  // namespace

core::Scene ReadPly(const std::string& path, const PlyReadOptions& options) {
    std::string data = ReadWholeFile(path);
    const Header h = ParseHeader(path, data);
    BodyReader body(path, std::move(data), h.body_offset, h.encoding);
    core::Scene scene;
    bool have_vertices = false;
    for (const Element& e : h.elements) {
        if (e.name == "vertex") {
            ReadVertices(path, e, body, options, &scene);
            have_vertices = true;
        } else if (e.name == "face") {
            if (!have_vertices)
                throw core::FileError(path, "element face", "must come after element vertex");
            ReadFaces(path, e, body, &scene);
        } else {
            for (int64_t r = 0; r < e.count; ++r) {
                for (const auto& p : e.properties) {
                    if (p.is_list) {
                        const int64_t count = body.ReadCount(p.count_type, e.name.c_str(), r);
                        for (int64_t k = 0; k < count; ++k) body.Read(p.type, e.name.c_str(), r);
                    } else {
                        body.Read(p.type, e.name.c_str(), r);
                    }
                }
            }
        }
    }
    if (!have_vertices) throw core::FileError(path, "header", "no 'element vertex'");
    if (h.encoding == Encoding::kAscii && !body.AtEnd()) {
        throw core::FileError(path, "body", "more ASCII values than the header declares");
    }
    return scene;
}

namespace {

bool IsIntegerScalar(const std::string& name, const std::vector<double>& values,
                     const PlyWriteOptions& opt) {
    if (std::find(opt.integer_scalars.begin(), opt.integer_scalars.end(), name) ==
        opt.integer_scalars.end())
        return false;
    return std::all_of(values.begin(), values.end(), [](double v) {
        return std::floor(v) == v && v >= -2147483648.0 && v <= 2147483647.0;
    });
}

template <typename T>
void Put(std::string& buf, T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if constexpr (std::endian::native == std::endian::big) std::reverse(b, b + sizeof(T));
    buf.append(b, sizeof(T));
}

}  // namespace

void WritePly(const std::string& path, const core::Scene& s, const PlyWriteOptions& opt) {
    const int64_t n = s.NumVertices();
    for (const auto& [name, values] : s.scalars) {
        if (static_cast<int64_t>(values.size()) != n) {
            throw core::Error("WritePly " + path + ": scalar '" + name + "' has " +
                              std::to_string(values.size()) + " values for " + std::to_string(n) +
                              " vertices");
        }
    }
    const bool normals = s.HasNormals();
    const bool colors = s.HasColors();
    struct ScalarOut {
        const std::string* name;
        const std::vector<double>* values;
        bool integer;
    };
    std::vector<ScalarOut> scalars, fscalars;
    for (const auto& [name, values] : s.scalars)
        scalars.push_back({&name, &values, IsIntegerScalar(name, values, opt)});
    for (const auto& [name, values] : s.face_scalars) {
        if (static_cast<int64_t>(values.size()) == s.faces.rows())
            fscalars.push_back({&name, &values, IsIntegerScalar(name, values, opt)});
    }

    std::ostringstream hs;
    hs << "ply\nformat " << (opt.format == PlyFormat::kAscii ? "ascii" : "binary_little_endian")
       << " 1.0\n";
    hs << "comment written by utto\n";
    hs << "element vertex " << n << "\nproperty float x\nproperty float y\nproperty float z\n";
    if (normals) hs << "property float nx\nproperty float ny\nproperty float nz\n";
    if (colors) hs << "property uchar red\nproperty uchar green\nproperty uchar blue\n";
    for (const auto& sc : scalars)
        hs << "property " << (sc.integer ? "int " : "float ") << *sc.name << "\n";
    if (s.HasFaces()) {
        hs << "element face " << s.faces.rows() << "\nproperty list uchar int vertex_indices\n";
        for (const auto& sc : fscalars)
            hs << "property " << (sc.integer ? "int " : "float ") << *sc.name << "\n";
    }
    hs << "end_header\n";

    WriteFileAtomic(path, [&](std::ostream& out) {
        const std::string header = hs.str();
        out.write(header.data(), static_cast<std::streamsize>(header.size()));
        std::string buf;
        const int64_t kChunk = 65536;
        auto flush = [&]() {
            out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
            buf.clear();
        };
        if (opt.format == PlyFormat::kAscii) {
            char tmp[64];
            auto num = [&](double v, bool integer) {
                auto r = integer ? std::to_chars(tmp, tmp + 64, static_cast<int64_t>(v))
                                 : std::to_chars(tmp, tmp + 64, static_cast<float>(v));
                buf.append(tmp, r.ptr);
            };
            for (int64_t v = 0; v < n; ++v) {
                for (int c = 0; c < 3; ++c) {
                    num(s.positions(v, c), false);
                    buf += ' ';
                }
                if (normals)
                    for (int c = 0; c < 3; ++c) {
                        num(s.normals(v, c), false);
                        buf += ' ';
                    }
                if (colors)
                    for (int c = 0; c < 3; ++c) {
                        num(s.colors(v, c), true);
                        buf += ' ';
                    }
                for (const auto& sc : scalars) {
                    num((*sc.values)[static_cast<size_t>(v)], sc.integer);
                    buf += ' ';
                }
                buf.back() = '\n';
                if (v % kChunk == 0) flush();
            }
            for (int64_t f = 0; f < s.faces.rows(); ++f) {
                buf += "3";
                for (int c = 0; c < 3; ++c) {
                    buf += ' ';
                    num(s.faces(f, c), true);
                }
                for (const auto& sc : fscalars) {
                    buf += ' ';
                    num((*sc.values)[static_cast<size_t>(f)], sc.integer);
                }
                buf += '\n';
                if (f % kChunk == 0) flush();
            }
        } else {
            for (int64_t v = 0; v < n; ++v) {
                for (int c = 0; c < 3; ++c) Put(buf, s.positions(v, c));
                if (normals)
                    for (int c = 0; c < 3; ++c) Put(buf, s.normals(v, c));
                if (colors)
                    for (int c = 0; c < 3; ++c) Put(buf, s.colors(v, c));
                for (const auto& sc : scalars) {
                    const double x = (*sc.values)[static_cast<size_t>(v)];
                    if (sc.integer)
                        Put(buf, static_cast<int32_t>(x));
                    else
                        Put(buf, static_cast<float>(x));
                }
                if (v % kChunk == 0) flush();
            }
            for (int64_t f = 0; f < s.faces.rows(); ++f) {
                Put(buf, static_cast<uint8_t>(3));
                for (int c = 0; c < 3; ++c) Put(buf, s.faces(f, c));
                for (const auto& sc : fscalars) {
                    const double x = (*sc.values)[static_cast<size_t>(f)];
                    if (sc.integer)
                        Put(buf, static_cast<int32_t>(x));
                    else
                        Put(buf, static_cast<float>(x));
                }
                if (f % kChunk == 0) flush();
            }
        }
        flush();
    });
}

}  // namespace utto::io
