#include "utto/pipelines/results_index.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "utto/io/atomic_file.hpp"
#include "utto/io/provenance.hpp"
#include "utto/pipelines/split_results.hpp"

namespace utto::pipelines {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> Subdirs(const fs::path& dir) {
    std::vector<fs::path> out;
    if (!fs::is_directory(dir)) return out;
    for (const auto& e : fs::directory_iterator(dir)) {
        if (e.is_directory() && e.path().filename().string().find_first_of("_.") != 0)
            out.push_back(e.path());
    }
    std::sort(out.begin(), out.end());
    return out;
}

std::string Html(const std::string& s) {
    std::string out;
    for (const char c : s) {
        switch (c) {
            case '&':
                out += "&amp;";
                break;
            case '<':
                out += "&lt;";
                break;
            case '>':
                out += "&gt;";
                break;
            case '"':
                out += "&quot;";
                break;
            default:
                out += c;
        }
    }
    return out;
}

std::string Percent(const nlohmann::json& doc, const char* key) {
    return doc.contains(key) && doc[key].is_number()
               ? fmt::format("{:.1f}", 100.0 * doc[key].get<double>())
               : "";
}

}  // namespace

void WriteResultsIndex(const std::string& index_path, const std::vector<std::string>& run_dirs) {
    const fs::path base = fs::absolute(index_path).parent_path();
    std::string rows;
    int pages = 0, jobs = 0;
    for (const auto& run : run_dirs) {
        for (const auto& method : Subdirs(run)) {
            for (const auto& set : Subdirs(method)) {
                for (const auto& scene : Subdirs(set)) {
                    if (!fs::is_regular_file(scene / kDoneMarker)) continue;
                    const nlohmann::json m = io::ReadJson((scene / "metrics.json").string());
                    const bool has_page = fs::is_regular_file(scene / kScenePageName);
                    const fs::path target = has_page ? scene / kScenePageName : scene;
                    const std::string href =
                        fs::relative(fs::absolute(target), base).generic_string();
                    rows += fmt::format(
                        "<tr><td>{}</td><td>{}</td><td><a "
                        "href=\"{}\">{}</a></td><td>{}</td><td>{}</td></tr>\n",
                        Html(method.filename().string()), Html(set.filename().string()), Html(href),
                        Html(scene.filename().string()), Percent(m, "miou"), Percent(m, "macc"));
                    ++jobs;
                    pages += has_page ? 1 : 0;
                }
            }
        }
    }
    std::string note = fmt::format("{} finished scene jobs, {} with a page.", jobs, pages);
    if (pages < jobs)
        note +=
            " A job without one links its folder; <code>utto view FOLDER --out "
            "FOLDER/view.html</code> writes its page.";
    const std::string html = fmt::format(
        "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>utto "
        "results</title>\n"
        "<style>body{{font:14px system-ui,sans-serif;margin:2em}}table{{border-collapse:collapse}}"
        "td,th{{padding:3px 10px;border-bottom:1px solid "
        "#ddd;text-align:left}}td:nth-child(n+4){{text-align:right}}</style>\n"
        "</head><body>\n<h1>utto results</h1>\n<p>{}</p>\n<table>\n"
        "<tr><th>method</th><th>label set</th><th>scene</th><th>mIoU %</th><th>mAcc "
        "%</th></tr>\n{}</table>\n</body></html>\n",
        note, rows);
    io::WriteTextAtomic(index_path, html);
}

}  // namespace utto::pipelines
