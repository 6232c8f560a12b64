#include "utto/io/class_list.hpp"

#include <charconv>
#include <fstream>
#include <set>
#include <sstream>

#include "utto/core/error.hpp"

namespace utto::io {
namespace {
std::string Trim(const std::string& s) {
    const auto b = s.find_first_not_of(" \t\r\n");
    if (b == std::string::npos) return "";
    const auto e = s.find_last_not_of(" \t\r\n");
    return s.substr(b, e - b + 1);
}
}  // namespace

ClassList ParseClassList(const std::string& text, const std::string& source) {
    ClassList out;
    std::istringstream in(text);
    std::string line;
    int line_no = 0;
    int with_id = 0;
    std::set<std::string> seen_names;
    std::set<int> seen_ids;
    while (std::getline(in, line)) {
        ++line_no;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        const std::string trimmed = Trim(line);
        if (trimmed.empty() || trimmed[0] == '#') continue;
        const std::string where = "line " + std::to_string(line_no);
        const auto tab = line.find('\t');
        std::string name = Trim(tab == std::string::npos ? line : line.substr(0, tab));
        if (name.empty()) throw core::FileError(source, where, "empty class name");
        if (!seen_names.insert(name).second)
            throw core::FileError(source, where, "duplicate class name '" + name + "'");
        out.names.push_back(name);
        if (tab != std::string::npos) {
            const std::string id_s = Trim(line.substr(tab + 1));
            int id = 0;
            const auto [p, ec] = std::from_chars(id_s.data(), id_s.data() + id_s.size(), id);
            if (ec != std::errc() || p != id_s.data() + id_s.size()) {
                throw core::FileError(source, where,
                                      "expected an integer id after the tab, got '" + id_s + "'");
            }
            if (!seen_ids.insert(id).second)
                throw core::FileError(source, where, "duplicate class id " + id_s);
            out.ids.push_back(id);
            ++with_id;
        }
    }
    if (out.names.empty())
        throw core::FileError(source, "classes",
                              "the class list is empty (expected one name per line)");
    if (with_id != 0 && with_id != static_cast<int>(out.names.size())) {
        throw core::FileError(source, "ids",
                              "either every class has a tab-separated id or none does");
    }
    if (with_id == 0) {
        for (size_t i = 0; i < out.names.size(); ++i) out.ids.push_back(static_cast<int>(i));
    }
    return out;
}

ClassList ReadClassList(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw core::FileError(path, "open", "cannot open class list for reading");
    std::ostringstream ss;
    ss << in.rdbuf();
    return ParseClassList(ss.str(), path);
}

}  // namespace utto::io
