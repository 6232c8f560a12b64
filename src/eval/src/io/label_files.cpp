#include "utto/eval/io/label_files.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "utto/core/error.hpp"
#include "utto/eval/confusion.hpp"
#include "utto/io/atomic_file.hpp"
#include "utto/io/ply.hpp"

namespace utto::eval::io {
namespace {

std::string ReadText(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw core::FileError(path, "open", "cannot open file for reading");
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

std::string Trim(std::string_view s) {
    const auto b = s.find_first_not_of(" \t\r\n");
    if (b == std::string_view::npos) return "";
    const auto e = s.find_last_not_of(" \t\r\n");
    return std::string(s.substr(b, e - b + 1));
}

std::vector<std::string> SplitTabs(const std::string& line) {
    std::vector<std::string> out;
    size_t start = 0;
    while (true) {
        const size_t tab = line.find('\t', start);
        out.push_back(Trim(std::string_view(line).substr(
            start, tab == std::string::npos ? std::string::npos : tab - start)));
        if (tab == std::string::npos) break;
        start = tab + 1;
    }
    return out;
}

bool ParseInt(const std::string& s, int* v) {
    const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), *v);
    return ec == std::errc() && p == s.data() + s.size() && !s.empty();
}

// A fixed colour for an id that has none (a 32-bit integer hash, bright enough to see).
std::array<uint8_t, 3> HashColor(int id) {
    uint32_t h = static_cast<uint32_t>(id) * 2654435761u;
    h ^= h >> 15;
    h *= 2246822519u;
    h ^= h >> 13;
    return {static_cast<uint8_t>(64 + (h & 0xBF)), static_cast<uint8_t>(64 + ((h >> 8) & 0xBF)),
            static_cast<uint8_t>(64 + ((h >> 16) & 0xBF))};
}

}  // namespace

std::vector<int32_t> ReadLabelText(const std::string& path) {
    const std::string text = ReadText(path);
    std::vector<int32_t> labels;
    labels.reserve(text.size() / 2);
    size_t pos = 0;
    int64_t line = 0;
    int64_t blank_line = 0;
    while (pos < text.size()) {
        size_t end = text.find('\n', pos);
        if (end == std::string::npos) end = text.size();
        ++line;
        size_t b = pos, e = end;
        while (b < e && (text[b] == ' ' || text[b] == '\t')) ++b;
        while (e > b && (text[e - 1] == ' ' || text[e - 1] == '\t' || text[e - 1] == '\r')) --e;
        pos = end + 1;
        if (b == e) {  // blank lines may only trail the ids
            if (blank_line == 0) blank_line = line;
            continue;
        }
        if (blank_line > 0) {
            throw core::FileError(path, "line " + std::to_string(blank_line),
                                  "empty line (expected one integer id per line)");
        }
        int32_t v = 0;
        const auto [p, ec] = std::from_chars(text.data() + b, text.data() + e, v);
        if (ec != std::errc() || p != text.data() + e) {
            throw core::FileError(path, "line " + std::to_string(line),
                                  "expected one integer id, got '" + text.substr(b, e - b) + "'");
        }
        labels.push_back(v);
    }
    if (labels.empty())
        throw core::FileError(path, "labels",
                              "the file is empty (expected one integer id per line)");
    return labels;
}

void WriteLabelText(const std::string& path, std::span<const int32_t> labels) {
    std::string buf;
    buf.reserve(labels.size() * 4);
    char tmp[16];
    for (const int32_t v : labels) {
        const auto r = std::to_chars(tmp, tmp + sizeof(tmp), v);
        buf.append(tmp, r.ptr);
        buf += '\n';
    }
    utto::io::WriteTextAtomic(path, buf);
}

LabelledVertices ReadLabelPly(const std::string& path, const std::string& property) {
    core::Scene scene = utto::io::ReadPly(path);
    if (scene.NumVertices() == 0)
        throw core::FileError(path, "element vertex", "the PLY has no vertices");
    const auto it = scene.scalars.find(property);
    if (it == scene.scalars.end()) {
        throw core::FileError(path, "vertex property " + property,
                              "missing (expected one integer id per vertex)");
    }
    LabelledVertices out;
    out.source = path;
    out.labels.resize(it->second.size());
    for (size_t i = 0; i < it->second.size(); ++i) {
        const double v = it->second[i];
        if (std::floor(v) != v || v < -2147483648.0 || v > 2147483647.0) {
            throw core::FileError(path, "vertex " + std::to_string(i) + " " + property,
                                  "expected an integer id, got " + std::to_string(v));
        }
        out.labels[i] = static_cast<int32_t>(v);
    }
    out.positions = std::move(scene.positions);
    return out;
}

LabelledVertices ReadLabels(const std::string& path) {
    if (std::filesystem::path(path).extension() == ".txt") {
        LabelledVertices out;
        out.source = path;
        out.labels = ReadLabelText(path);
        out.text = true;
        return out;
    }
    return ReadLabelPly(path);
}

void CheckIds(const LabelledVertices& v, const LabelSet& set, bool allow_no_prediction) {
    const int64_t bad = FindInvalidId(v.labels, set, allow_no_prediction);
    if (bad < 0) return;
    const std::string where =
        v.text ? "line " + std::to_string(bad + 1) : "vertex " + std::to_string(bad) + " label";
    throw core::FileError(v.source, where,
                          "id " + std::to_string(v.labels[static_cast<size_t>(bad)]) +
                              " is outside the id space of " + set.name + " (0.." +
                              std::to_string(set.max_id) +
                              (allow_no_prediction ? ", or -1 for no prediction)" : ")"));
}

LabelSet ReadLabelSetFile(const std::string& path) {
    const std::string text = ReadText(path);
    LabelSet set;
    set.name = path;
    int max_id = -1;
    bool have_colors = true;
    std::istringstream in(text);
    std::string line;
    int line_no = 0;
    size_t c_id = 0, c_name = 1, c_r = 2, c_g = 3, c_b = 4;
    bool header_done = false;
    while (std::getline(in, line)) {
        ++line_no;
        const std::string where = "line " + std::to_string(line_no);
        const std::string t = Trim(line);
        if (t.empty()) continue;
        if (t[0] == '#') {
            const std::string body = Trim(std::string_view(t).substr(1));
            if (body.rfind("space:", 0) == 0) {
                const std::string s = Trim(std::string_view(body).substr(6));
                if (s == "nyu40")
                    set.space = IdSpace::kNyu40;
                else if (s == "scannet200")
                    set.space = IdSpace::kScanNet200;
                else if (s == "custom")
                    set.space = IdSpace::kCustom;
                else
                    throw core::FileError(path, where + " space",
                                          "expected nyu40, scannet200 or custom, got '" + s + "'");
            } else if (body.rfind("max_id:", 0) == 0) {
                if (!ParseInt(Trim(std::string_view(body).substr(7)), &max_id) || max_id < 1) {
                    throw core::FileError(path, where + " max_id", "expected a positive integer");
                }
            }
            continue;
        }
        const auto cols = SplitTabs(line);
        int id = 0;
        if (!header_done && !ParseInt(cols[0], &id)) {
            // A header row: find the columns by name.
            auto find = [&](std::initializer_list<const char*> names, size_t* dst, bool required) {
                for (size_t i = 0; i < cols.size(); ++i) {
                    for (const char* n : names) {
                        if (cols[i] == n) {
                            *dst = i;
                            return true;
                        }
                    }
                }
                if (required)
                    throw core::FileError(path, where + " header",
                                          "needs an 'id' and a 'name' column");
                return false;
            };
            find({"id", "nyu40id"}, &c_id, true);
            find({"name", "category"}, &c_name, true);
            have_colors =
                find({"r"}, &c_r, false) && find({"g"}, &c_g, false) && find({"b"}, &c_b, false);
            header_done = true;
            continue;
        }
        header_done = true;
        if (c_id >= cols.size() || !ParseInt(cols[c_id], &id)) {
            throw core::FileError(path, where + " id",
                                  "expected an integer id in column " + std::to_string(c_id + 1));
        }
        if (c_name >= cols.size() || cols[c_name].empty())
            throw core::FileError(path, where + " name", "missing class name");
        set.ids.push_back(id);
        set.names.push_back(cols[c_name]);
        std::array<uint8_t, 3> rgb = HashColor(id);
        const bool has =
            have_colors && std::max({c_r, c_g, c_b}) < cols.size() && !cols[c_r].empty();
        if (has) {
            const size_t idx[3] = {c_r, c_g, c_b};
            for (int k = 0; k < 3; ++k) {
                int v = 0;
                if (!ParseInt(cols[idx[k]], &v) || v < 0 || v > 255) {
                    throw core::FileError(path, where + " colour",
                                          "expected r g b integers in 0..255");
                }
                rgb[static_cast<size_t>(k)] = static_cast<uint8_t>(v);
            }
        }
        set.colors.push_back(rgb);
    }
    if (set.ids.empty())
        throw core::FileError(path, "classes", "the label-set file lists no class");
    if (max_id < 0) {
        max_id = set.space == IdSpace::kNyu40 ? 40 : set.space == IdSpace::kScanNet200 ? 1357 : 0;
        for (const int id : set.ids) max_id = std::max(max_id, id);
    }
    // Dense per-id tables (LabelSet::IndexTable) are allocated from max_id.
    constexpr int kMaxLabelId = 65535;
    if (max_id > kMaxLabelId) {
        throw core::FileError(path, "max_id",
                              std::to_string(max_id) + " is above " + std::to_string(kMaxLabelId) +
                                  " (the largest id the evaluation supports)");
    }
    set.max_id = max_id;
    try {
        set.Validate();
    } catch (const core::Error& e) {
        throw core::FileError(path, "classes", e.what());
    }
    return set;
}

LabelSet ResolveLabelSet(const std::string& name_or_path) {
    if (IsBuiltinLabelSet(name_or_path)) return BuiltinLabelSet(name_or_path);
    if (std::filesystem::is_regular_file(name_or_path)) return ReadLabelSetFile(name_or_path);
    return BuiltinLabelSet(name_or_path);  // throws the ConfigError that lists the built-in sets
}

}  // namespace utto::eval::io
