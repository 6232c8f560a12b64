#include "utto/io/npy.hpp"

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

#include "utto/core/error.hpp"
#include "utto/core/memory.hpp"
#include "utto/io/atomic_file.hpp"

namespace utto::io {
namespace {

size_t ItemSize(NpyType t) {
    switch (t) {
        case NpyType::kInt8:
        case NpyType::kUInt8:
            return 1;
        case NpyType::kFloat16:
        case NpyType::kInt16:
        case NpyType::kUInt16:
            return 2;
        case NpyType::kFloat32:
        case NpyType::kInt32:
        case NpyType::kUInt32:
            return 4;
        case NpyType::kFloat64:
        case NpyType::kInt64:
        case NpyType::kUInt64:
            return 8;
    }
    return 0;
}

/// Value of key `key` in the header dictionary text, e.g. "'<f4'" or "(3, 4)".
std::string DictValue(const std::string& path, const std::string& dict, const std::string& key) {
    const std::string quoted1 = "'" + key + "'", quoted2 = "\"" + key + "\"";
    size_t k = dict.find(quoted1);
    size_t klen = quoted1.size();
    if (k == std::string::npos) {
        k = dict.find(quoted2);
        klen = quoted2.size();
    }
    if (k == std::string::npos) throw core::FileError(path, "header", "missing key '" + key + "'");
    size_t colon = dict.find(':', k + klen);
    if (colon == std::string::npos)
        throw core::FileError(path, "header", "malformed entry for '" + key + "'");
    size_t start = colon + 1;
    while (start < dict.size() && dict[start] == ' ') ++start;
    size_t end = start;
    if (start < dict.size() && dict[start] == '(') {
        end = dict.find(')', start);
        if (end == std::string::npos)
            throw core::FileError(path, "header", "unterminated shape tuple");
        ++end;
    } else if (start < dict.size() && (dict[start] == '\'' || dict[start] == '"')) {
        end = dict.find(dict[start], start + 1);
        if (end == std::string::npos)
            throw core::FileError(path, "header", "unterminated string for '" + key + "'");
        ++end;
    } else {
        while (end < dict.size() && dict[end] != ',' && dict[end] != '}') ++end;
    }
    std::string v = dict.substr(start, end - start);
    while (!v.empty() && v.back() == ' ') v.pop_back();
    return v;
}

NpyHeader ParseHeaderBytes(const std::string& path, const std::string& head, size_t file_size) {
    if (head.size() < 10 || std::memcmp(head.data(), "\x93NUMPY", 6) != 0) {
        throw core::FileError(path, "magic", "not a .npy file (missing \\x93NUMPY)");
    }
    const auto major = static_cast<unsigned char>(head[6]);
    size_t hlen = 0, hstart = 0;
    if (major == 1) {
        hlen = static_cast<unsigned char>(head[8]) |
               (static_cast<size_t>(static_cast<unsigned char>(head[9])) << 8);
        hstart = 10;
    } else if (major == 2 || major == 3) {
        if (head.size() < 12) throw core::FileError(path, "header", "file ends inside the header");
        for (int i = 0; i < 4; ++i)
            hlen |=
                static_cast<size_t>(static_cast<unsigned char>(head[8 + static_cast<size_t>(i)]))
                << (8 * i);
        hstart = 12;
    } else {
        throw core::FileError(
            path, "version",
            "unsupported format version " + std::to_string(major) + " (expected 1, 2 or 3)");
    }
    if (hstart + hlen > head.size())
        throw core::FileError(path, "header", "file ends inside the header");
    const std::string dict = head.substr(hstart, hlen);
    NpyHeader h;
    h.data_offset = hstart + hlen;

    std::string descr = DictValue(path, dict, "descr");
    if (descr.size() < 4) throw core::FileError(path, "descr", "malformed dtype " + descr);
    descr = descr.substr(1, descr.size() - 2);
    const char order = descr[0];
    const std::string code = descr.substr(1);
    static const std::pair<const char*, NpyType> kCodes[] = {
        {"f2", NpyType::kFloat16}, {"f4", NpyType::kFloat32}, {"f8", NpyType::kFloat64},
        {"i1", NpyType::kInt8},    {"i2", NpyType::kInt16},   {"i4", NpyType::kInt32},
        {"i8", NpyType::kInt64},   {"u1", NpyType::kUInt8},   {"u2", NpyType::kUInt16},
        {"u4", NpyType::kUInt32},  {"u8", NpyType::kUInt64}};
    bool known = false;
    for (const auto& [c, t] : kCodes) {
        if (code == c) {
            h.type = t;
            known = true;
        }
    }
    if (!known || (order != '<' && order != '>' && order != '|' && order != '=')) {
        throw core::FileError(
            path, "descr",
            "unsupported dtype '" + descr + "' (expected float16/32/64, int8..64 or uint8..64)");
    }
    h.big_endian = order == '>';

    const std::string fortran = DictValue(path, dict, "fortran_order");
    if (fortran == "True")
        throw core::FileError(path, "fortran_order",
                              "Fortran-order arrays are not supported (expected C order)");
    if (fortran != "False")
        throw core::FileError(path, "fortran_order",
                              "expected True or False, got '" + fortran + "'");

    const std::string shape = DictValue(path, dict, "shape");
    if (shape.size() < 2 || shape.front() != '(' || shape.back() != ')') {
        throw core::FileError(path, "shape", "expected a tuple, got '" + shape + "'");
    }
    std::string inner = shape.substr(1, shape.size() - 2);
    std::stringstream ss(inner);
    std::string item;
    while (std::getline(ss, item, ',')) {
        item.erase(std::remove(item.begin(), item.end(), ' '), item.end());
        if (item.empty()) continue;
        int64_t dim = 0;
        const auto [end, ec] = std::from_chars(item.data(), item.data() + item.size(), dim);
        if (ec != std::errc() || end != item.data() + item.size() || dim < 0) {
            throw core::FileError(path, "shape", "malformed shape " + shape);
        }
        h.shape.push_back(dim);
    }
    // The element count, bounded by the file size before it is multiplied out.
    const size_t item_size = ItemSize(h.type);
    const bool empty = std::find(h.shape.begin(), h.shape.end(), 0) != h.shape.end();
    size_t elements = 1;
    for (const int64_t dim : h.shape) {
        if (empty) break;
        if (static_cast<uint64_t>(dim) > file_size / item_size / elements) {
            throw core::FileError(path, "data",
                                  "file is truncated: shape " + shape + " needs more than the " +
                                      std::to_string(file_size) + " bytes of the file");
        }
        elements *= static_cast<size_t>(dim);
    }
    const size_t need = h.data_offset + (empty ? 0 : elements) * item_size;
    if (file_size < need) {
        throw core::FileError(path, "data",
                              "file is truncated: shape " + shape + " needs " +
                                  std::to_string(need) + " bytes, file has " +
                                  std::to_string(file_size));
    }
    return h;
}

std::string ReadPrefix(const std::string& path, size_t n, size_t* file_size) {
    std::ifstream in(path, std::ios::binary | std::ios::ate);
    if (!in) throw core::FileError(path, "open", "cannot open file for reading");
    *file_size = static_cast<size_t>(in.tellg());
    in.seekg(0);
    std::string buf(std::min(n, *file_size), '\0');
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    return buf;
}

float HalfToFloat(uint16_t h) {
    const uint32_t sign = (h & 0x8000u) << 16;
    uint32_t exp = (h >> 10) & 0x1Fu;
    uint32_t mant = h & 0x3FFu;
    uint32_t bits;
    if (exp == 0) {
        if (mant == 0) {
            bits = sign;
        } else {  // subnormal: normalise
            exp = 127 - 15 + 1;
            while ((mant & 0x400u) == 0) {
                mant <<= 1;
                --exp;
            }
            mant &= 0x3FFu;
            bits = sign | (exp << 23) | (mant << 13);
        }
    } else if (exp == 31) {
        bits = sign | 0x7F800000u | (mant << 13);
    } else {
        bits = sign | ((exp + 127 - 15) << 23) | (mant << 13);
    }
    return std::bit_cast<float>(bits);
}

/// Reads the data section and calls `sink(index, value)` for every element, converted to double.
template <typename Sink>
void ForEachValue(const std::string& path, const NpyHeader& h, Sink&& sink) {
    std::ifstream in(path, std::ios::binary);
    in.seekg(static_cast<std::streamoff>(h.data_offset));
    const size_t item = ItemSize(h.type);
    const int64_t n = h.NumElements();
    std::vector<char> buf(static_cast<size_t>(n) * item);
    in.read(buf.data(), static_cast<std::streamsize>(buf.size()));
    if (!in) throw core::FileError(path, "data", "read failed");
    const bool swap = h.big_endian != (std::endian::native == std::endian::big) && item > 1;
    for (int64_t i = 0; i < n; ++i) {
        char b[8];
        std::memcpy(b, buf.data() + static_cast<size_t>(i) * item, item);
        if (swap) std::reverse(b, b + item);
        double v = 0;
        switch (h.type) {
            case NpyType::kFloat16: {
                uint16_t x;
                std::memcpy(&x, b, 2);
                v = HalfToFloat(x);
                break;
            }
            case NpyType::kFloat32: {
                float x;
                std::memcpy(&x, b, 4);
                v = x;
                break;
            }
            case NpyType::kFloat64: {
                double x;
                std::memcpy(&x, b, 8);
                v = x;
                break;
            }
            case NpyType::kInt8: {
                int8_t x;
                std::memcpy(&x, b, 1);
                v = x;
                break;
            }
            case NpyType::kInt16: {
                int16_t x;
                std::memcpy(&x, b, 2);
                v = x;
                break;
            }
            case NpyType::kInt32: {
                int32_t x;
                std::memcpy(&x, b, 4);
                v = x;
                break;
            }
            case NpyType::kInt64: {
                int64_t x;
                std::memcpy(&x, b, 8);
                v = static_cast<double>(x);
                break;
            }
            case NpyType::kUInt8: {
                uint8_t x;
                std::memcpy(&x, b, 1);
                v = x;
                break;
            }
            case NpyType::kUInt16: {
                uint16_t x;
                std::memcpy(&x, b, 2);
                v = x;
                break;
            }
            case NpyType::kUInt32: {
                uint32_t x;
                std::memcpy(&x, b, 4);
                v = x;
                break;
            }
            case NpyType::kUInt64: {
                uint64_t x;
                std::memcpy(&x, b, 8);
                v = static_cast<double>(x);
                break;
            }
        }
        sink(i, v);
    }
}

void WriteRaw(const std::string& path, const char* descr, const void* data, size_t bytes,
              const std::vector<int64_t>& shape) {
    std::string shape_s = "(";
    for (size_t i = 0; i < shape.size(); ++i) {
        shape_s += std::to_string(shape[i]);
        if (shape.size() == 1)
            shape_s += ",";
        else if (i + 1 < shape.size())
            shape_s += ", ";
    }
    shape_s += ")";
    std::string dict = std::string("{'descr': '") + descr +
                       "', 'fortran_order': False, 'shape': " + shape_s + ", }";
    const size_t unpadded = 10 + dict.size() + 1;
    dict.append((64 - unpadded % 64) % 64, ' ');
    dict += '\n';
    std::string head = "\x93NUMPY";
    head += '\x01';
    head += '\x00';
    head += static_cast<char>(dict.size() & 0xFF);
    head += static_cast<char>((dict.size() >> 8) & 0xFF);
    head += dict;
    WriteFileAtomic(path, [&](std::ostream& out) {
        out.write(head.data(), static_cast<std::streamsize>(head.size()));
        out.write(static_cast<const char*>(data), static_cast<std::streamsize>(bytes));
    });
}

int64_t Product(const std::vector<int64_t>& shape) {
    int64_t n = 1;
    for (int64_t s : shape) n *= s;
    return n;
}

}  // namespace

int64_t NpyHeader::NumElements() const { return Product(shape); }

NpyHeader ReadNpyHeader(const std::string& path) {
    size_t file_size = 0;
    std::string prefix = ReadPrefix(path, 12, &file_size);
    size_t want = 12;
    if (prefix.size() >= 10 && std::memcmp(prefix.data(), "\x93NUMPY", 6) == 0) {
        const auto major = static_cast<unsigned char>(prefix[6]);
        if (major == 1) {
            want = 10 + (static_cast<unsigned char>(prefix[8]) |
                         (static_cast<size_t>(static_cast<unsigned char>(prefix[9])) << 8));
        } else if (prefix.size() >= 12) {
            size_t hlen = 0;
            for (int i = 0; i < 4; ++i)
                hlen |= static_cast<size_t>(
                            static_cast<unsigned char>(prefix[8 + static_cast<size_t>(i)]))
                        << (8 * i);
            want = 12 + hlen;
        }
    }
    if (want > (1u << 24))
        throw core::FileError(path, "header", "header length is implausibly large");
    prefix = ReadPrefix(path, want, &file_size);
    return ParseHeaderBytes(path, prefix, file_size);
}

std::vector<float> ReadNpyAsFloat(const std::string& path, std::vector<int64_t>* shape) {
    const NpyHeader h = ReadNpyHeader(path);
    std::vector<float> out(static_cast<size_t>(h.NumElements()));
    if (h.type == NpyType::kFloat32 && !h.big_endian) {
        std::ifstream in(path, std::ios::binary);
        in.seekg(static_cast<std::streamoff>(h.data_offset));
        in.read(reinterpret_cast<char*>(out.data()),
                static_cast<std::streamsize>(out.size() * sizeof(float)));
        if (!in) throw core::FileError(path, "data", "read failed");
    } else {
        ForEachValue(path, h, [&](int64_t i, double v) {
            out[static_cast<size_t>(i)] = static_cast<float>(v);
        });
    }
    if (shape) *shape = h.shape;
    return out;
}

std::vector<int64_t> ReadNpyAsInt(const std::string& path, std::vector<int64_t>* shape) {
    const NpyHeader h = ReadNpyHeader(path);
    std::vector<int64_t> out(static_cast<size_t>(h.NumElements()));
    ForEachValue(path, h, [&](int64_t i, double v) {
        if (std::floor(v) != v || std::abs(v) >= 9.2e18) {
            throw core::FileError(path, "element " + std::to_string(i),
                                  "expected an integer value, got " + std::to_string(v));
        }
        out[static_cast<size_t>(i)] = static_cast<int64_t>(v);
    });
    if (shape) *shape = h.shape;
    return out;
}

core::MatrixXfR ReadNpyMatrix(const std::string& path, const std::string& field) {
    const NpyHeader h = ReadNpyHeader(path);
    if (h.shape.size() != 2) {
        throw core::FileError(
            path, field,
            "expected a 2-D array, got " + std::to_string(h.shape.size()) + " dimensions");
    }
    core::MatrixXfR m(h.shape[0], h.shape[1]);
    core::AdviseHugePages(m);
    if (h.type == NpyType::kFloat32 &&
        !h.big_endian) {  // the common case: straight into the matrix
        std::ifstream in(path, std::ios::binary);
        in.seekg(static_cast<std::streamoff>(h.data_offset));
        in.read(reinterpret_cast<char*>(m.data()),
                static_cast<std::streamsize>(m.size() * static_cast<Eigen::Index>(sizeof(float))));
        if (!in) throw core::FileError(path, "data", "read failed");
    } else {
        ForEachValue(path, h, [&](int64_t i, double v) { m.data()[i] = static_cast<float>(v); });
    }
    return m;
}

void WriteNpy(const std::string& path, const float* data, const std::vector<int64_t>& shape) {
    static_assert(std::endian::native == std::endian::little,
                  "NPY writer assumes a little-endian host");
    WriteRaw(path, "<f4", data, static_cast<size_t>(Product(shape)) * sizeof(float), shape);
}

void WriteNpy(const std::string& path, const int32_t* data, const std::vector<int64_t>& shape) {
    WriteRaw(path, "<i4", data, static_cast<size_t>(Product(shape)) * sizeof(int32_t), shape);
}

void WriteNpy(const std::string& path, const core::MatrixXfR& m) {
    WriteNpy(path, m.data(), {m.rows(), m.cols()});
}

}  // namespace utto::io
