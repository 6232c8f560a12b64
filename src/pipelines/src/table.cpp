#include "utto/pipelines/table.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "utto/core/error.hpp"
#include "utto/eval/metrics.hpp"
#include "utto/io/provenance.hpp"
#include "utto/pipelines/split_results.hpp"

namespace utto::pipelines {
namespace {

// Table 1's column order first, everything else after it in name order.
int ColumnRank(const std::string& title) {
    static const char* kOrder[] = {"ScanNet20", "ScanNet40", "ScanNet200", "Matterport3D"};
    for (int i = 0; i < 4; ++i) {
        if (title == kOrder[i]) return i;
    }
    return 4;
}

std::string Number(double v, int decimals) {
    if (!std::isfinite(v)) return "";
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
    return buf;
}

std::string CsvField(const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string q = "\"";
    for (const char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
    return q + "\"";
}

}  // namespace

void TableOptions::Validate() const { eval::ParseConvention(convention, "table.convention"); }

std::string ColumnTitle(const std::string& dataset, const std::string& label_set) {
    if (dataset == "scannet" && label_set == "scannet20") return "ScanNet20";
    if (dataset == "scannet" && label_set == "scannet40") return "ScanNet40";
    if (dataset == "scannet" && label_set == "scannet200") return "ScanNet200";
    if (dataset == "matterport" && label_set == "matterport21") return "Matterport3D";
    const std::string d = dataset == "synthrooms"   ? "SynthRooms"
                          : dataset == "scannet"    ? "ScanNet"
                          : dataset == "matterport" ? "Matterport3D"
                                                    : dataset;
    return d + "/" + label_set;
}

Table BuildTable(const std::vector<std::string>& out_dirs, const TableOptions& options) {
    options.Validate();
    if (out_dirs.empty()) throw core::ConfigError("utto table: expected at least one run folder");
    const auto aggregates = CollectFinished(out_dirs);
    if (aggregates.empty()) {
        throw core::FileError(out_dirs.front(), "scenes",
                              "no finished scene (no <method>/<label set>/<scene>/DONE)");
    }
    const eval::Convention convention = eval::ParseConvention(options.convention);
    Table t;
    t.convention = options.convention;
    t.run_dirs = out_dirs;
    for (const auto& [key, agg] : aggregates) {
        const std::string column = ColumnTitle(agg.dataset, std::get<2>(key));
        if (std::find(t.methods.begin(), t.methods.end(), agg.method) == t.methods.end())
            t.methods.push_back(agg.method);
        if (std::find(t.columns.begin(), t.columns.end(), column) == t.columns.end())
            t.columns.push_back(column);
        const eval::Metrics m = eval::ComputeMetrics(agg.confusion, agg.label_set, convention);
        t.cells[{agg.method, column}] = {100.0 * m.mean_iou, 100.0 * m.mean_accuracy,
                                         agg.scenes.size(), agg.scenes};
    }
    std::sort(t.methods.begin(), t.methods.end());
    std::stable_sort(
        t.columns.begin(), t.columns.end(), [](const std::string& a, const std::string& b) {
            return ColumnRank(a) != ColumnRank(b) ? ColumnRank(a) < ColumnRank(b) : a < b;
        });
    return t;
}

std::string TableMarkdown(const Table& t) {
    std::string md = "| Method |";
    std::string rule = "|---|";
    for (const auto& c : t.columns) {
        md += " " + c + " mIoU | " + c + " mAcc |";
        rule += "---:|---:|";
    }
    md += "\n" + rule + "\n";
    for (const auto& m : t.methods) {
        md += "| " + m + " |";
        for (const auto& c : t.columns) {
            const auto it = t.cells.find({m, c});
            if (it == t.cells.end()) {
                md += " – | – |";
                continue;
            }
            md += " " + Number(it->second.miou, 1) + " | " + Number(it->second.macc, 1) + " |";
        }
        md += "\n";
    }
    md += "\nConvention: " + t.convention + "; one confusion matrix per split. Scenes per cell:";
    for (const auto& m : t.methods) {
        for (const auto& c : t.columns) {
            const auto it = t.cells.find({m, c});
            if (it != t.cells.end())
                md += " " + m + "/" + c + " " + std::to_string(it->second.scenes) + ";";
        }
    }
    md.back() = '.';
    return md + "\n";
}

std::string TableCsv(const Table& t) {
    std::string csv = "method";
    for (const auto& c : t.columns)
        csv += "," + CsvField(c + " mIoU") + "," + CsvField(c + " mAcc");
    for (const auto& c : t.columns) csv += "," + CsvField(c + " scenes");
    csv += "\n";
    for (const auto& m : t.methods) {
        csv += CsvField(m);
        for (const auto& c : t.columns) {
            const auto it = t.cells.find({m, c});
            csv += it == t.cells.end()
                       ? ",,"
                       : "," + Number(it->second.miou, 4) + "," + Number(it->second.macc, 4);
        }
        for (const auto& c : t.columns) {
            const auto it = t.cells.find({m, c});
            csv += "," + (it == t.cells.end() ? std::string() : std::to_string(it->second.scenes));
        }
        csv += "\n";
    }
    return csv;
}

std::string TableJson(const Table& t, const std::string& command) {
    nlohmann::json doc = io::RunRecordHeader(command, false);
    doc["run_dirs"] = t.run_dirs;
    doc["convention"] = t.convention;
    doc["methods"] = t.methods;
    doc["columns"] = t.columns;
    nlohmann::json cells = nlohmann::json::array();
    for (const auto& [key, cell] : t.cells) {
        cells.push_back({{"method", key.first},
                         {"column", key.second},
                         {"miou_percent", cell.miou},
                         {"macc_percent", cell.macc},
                         {"scenes", cell.scene_ids}});
    }
    doc["cells"] = cells;
    return doc.dump(2) + "\n";
}

}  // namespace utto::pipelines
