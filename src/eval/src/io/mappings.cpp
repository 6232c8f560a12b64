#include "utto/eval/io/mappings.hpp"

#include <charconv>
#include <fstream>
#include <sstream>

#include "utto/core/error.hpp"

namespace utto::eval::io {
namespace {

std::vector<std::string> SplitTabs(const std::string& line) {
    std::vector<std::string> out;
    size_t start = 0;
    while (true) {
        const size_t tab = line.find('\t', start);
        out.push_back(
            line.substr(start, tab == std::string::npos ? std::string::npos : tab - start));
        if (tab == std::string::npos) break;
        start = tab + 1;
    }
    return out;
}

int ParseIdCell(const std::string& cell, const std::string& path, int line,
                const std::string& column) {
    if (cell.empty()) return 0;
    int v = 0;
    const auto [p, ec] = std::from_chars(cell.data(), cell.data() + cell.size(), v);
    if (ec != std::errc() || p != cell.data() + cell.size() || v < 0) {
        throw core::FileError(path, "line " + std::to_string(line) + " " + column,
                              "expected a non-negative integer, got '" + cell + "'");
    }
    return v;
}

}  // namespace

size_t TsvTable::Column(const std::string& name, const std::string& path) const {
    for (size_t i = 0; i < header.size(); ++i) {
        if (header[i] == name) return i;
    }
    throw core::FileError(path, "header", "no column '" + name + "'");
}

TsvTable ReadTsv(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw core::FileError(path, "open", "cannot open table for reading");
    TsvTable t;
    std::string line;
    while (std::getline(in, line)) {
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.empty()) continue;
        if (t.header.empty()) {
            t.header = SplitTabs(line);
            continue;
        }
        t.rows.push_back(SplitTabs(line));
    }
    if (t.header.empty() || t.rows.empty())
        throw core::FileError(path, "rows", "the table is empty");
    return t;
}

std::unordered_map<std::string, int> ReadScanNetLabelMap(const std::string& path,
                                                         const std::string& column) {
    const TsvTable t = ReadTsv(path);
    const size_t raw = t.Column("raw_category", path);
    const size_t col = t.Column(column, path);
    std::unordered_map<std::string, int> map;
    for (size_t r = 0; r < t.rows.size(); ++r) {
        const auto& row = t.rows[r];
        if (raw >= row.size()) continue;
        const int id =
            col < row.size() ? ParseIdCell(row[col], path, static_cast<int>(r) + 2, column) : 0;
        map.emplace(row[raw], id);
    }
    return map;
}

std::vector<int> ReadMatterportCategoryMap(const std::string& path) {
    const TsvTable t = ReadTsv(path);
    const size_t index = t.Column("index", path);
    const size_t nyu = t.Column("nyu40id", path);
    std::vector<int> map(1, 0);
    for (size_t r = 0; r < t.rows.size(); ++r) {
        const auto& row = t.rows[r];
        const int line = static_cast<int>(r) + 2;
        const int k = index < row.size() ? ParseIdCell(row[index], path, line, "index") : 0;
        // Matterport's categories are numbered 1..1659; the map is dense in the index.
        constexpr int kMaxIndex = 65535;
        if (k < 1 || k > kMaxIndex)
            throw core::FileError(path, "line " + std::to_string(line) + " index",
                                  "expected an index in 1.." + std::to_string(kMaxIndex));
        if (static_cast<size_t>(k) >= map.size()) map.resize(static_cast<size_t>(k) + 1, 0);
        map[static_cast<size_t>(k)] =
            nyu < row.size() ? ParseIdCell(row[nyu], path, line, "nyu40id") : 0;
    }
    return map;
}

}  // namespace utto::eval::io
