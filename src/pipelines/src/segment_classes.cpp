// --classes of `utto segment`: a built-in label set, a class-list file or an inline list.
#include <cmath>
#include <filesystem>

#include "utto/core/error.hpp"
#include "utto/io/class_list.hpp"
#include "utto/pipelines/segment.hpp"

namespace utto::pipelines {
namespace {

std::string Trim(const std::string& s) {
    const size_t a = s.find_first_not_of(" \t\r\n"), b = s.find_last_not_of(" \t\r\n");
    return a == std::string::npos ? std::string() : s.substr(a, b - a + 1);
}

/// Well-separated deterministic colours: hues stepped by the golden angle.
std::array<uint8_t, 3> PaletteColor(int i) {
    const double h = std::fmod(0.61803398875 * i, 1.0) * 6.0, s = 0.65, v = 0.9;
    const int sector = static_cast<int>(h);
    const double f = h - sector, p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
    double r = v, g = t, b = p;
    switch (sector) {
        case 1:
            r = q;
            g = v;
            b = p;
            break;
        case 2:
            r = p;
            g = v;
            b = t;
            break;
        case 3:
            r = p;
            g = q;
            b = v;
            break;
        case 4:
            r = t;
            g = p;
            b = v;
            break;
        case 5:
            r = v;
            g = p;
            b = q;
            break;
        default:
            break;
    }
    return {static_cast<uint8_t>(r * 255), static_cast<uint8_t>(g * 255),
            static_cast<uint8_t>(b * 255)};
}

eval::LabelSet CustomSet(const std::string& name, const io::ClassList& list) {
    eval::LabelSet set;
    set.name = name;
    set.space = eval::IdSpace::kCustom;
    set.names = list.names;
    set.ids = list.ids;
    for (size_t i = 0; i < list.names.size(); ++i) {
        set.colors.push_back(PaletteColor(static_cast<int>(i)));
        set.max_id = std::max(set.max_id, list.ids[i]);
    }
    return set;
}

}  // namespace

eval::LabelSet ResolveSegmentClasses(const std::string& spec) {
    const std::string s = Trim(spec);
    if (s.find(',') != std::string::npos) {
        io::ClassList list;
        size_t start = 0;
        while (start <= s.size()) {
            const size_t comma = std::min(s.find(',', start), s.size());
            const std::string name = Trim(s.substr(start, comma - start));
            if (!name.empty()) {
                for (const auto& n : list.names) {
                    if (n == name)
                        throw core::ConfigError("--classes: '" + name + "' is listed twice");
                }
                list.ids.push_back(static_cast<int>(list.names.size()));
                list.names.push_back(name);
            }
            start = comma + 1;
        }
        if (list.names.empty())
            throw core::ConfigError("--classes '" + spec + "': empty class list");
        return CustomSet("inline", list);
    }
    if (s.empty()) throw core::ConfigError("--classes: empty class list");
    if (eval::IsBuiltinLabelSet(s)) return eval::BuiltinLabelSet(s);
    if (std::filesystem::is_regular_file(s)) return CustomSet(s, io::ReadClassList(s));
    std::string known;
    for (const auto& n : eval::BuiltinLabelSetNames()) known += (known.empty() ? "" : ", ") + n;
    throw core::ConfigError("--classes '" + s + "': unknown label set (built-in: " + known +
                            "), not a file, and not a comma-separated list of names");
}

}  // namespace utto::pipelines
