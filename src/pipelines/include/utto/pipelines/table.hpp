#pragma once
// `utto table`: the paper's Table 1 (method x dataset, mIoU and mAcc in percent) from the finished
// scenes of one or more `utto run` folders; each cell comes from one confusion matrix summed over
// the split's scenes (never from averaged per-scene metrics).

#include <map>
#include <string>
#include <vector>

namespace utto::pipelines {

struct TableOptions {
    std::string convention = "scannet";  ///< scannet | openscene, applied to the summed matrices

    /// Throws ConfigError naming the field.
    void Validate() const;
};

struct TableCell {
    double miou = 0.0;                   ///< percent
    double macc = 0.0;                   ///< percent
    size_t scenes = 0;                   ///< finished scenes summed into the cell
    std::vector<std::string> scene_ids;  ///< those scenes, sorted
};

struct Table {
    std::string convention;
    std::vector<std::string> run_dirs;  ///< the folders read
    std::vector<std::string> methods;   ///< rows
    std::vector<std::string>
        columns;  ///< "ScanNet20", "ScanNet40", "ScanNet200", "Matterport3D", ...
    std::map<std::pair<std::string, std::string>, TableCell> cells;  ///< (method, column)
};

/// The column title of a dataset and label set: ScanNet20/40/200, Matterport3D, or
/// "<Dataset>/<label set>" for other pairs (e.g. "SynthRooms/scannet20").
std::string ColumnTitle(const std::string& dataset, const std::string& label_set);

/// Collects and sums the runs under `out_dirs`; throws FileError when none holds a finished scene.
Table BuildTable(const std::vector<std::string>& out_dirs, const TableOptions& options);

/// Markdown: one row per method, "<column> mIoU" and "<column> mAcc" columns, one decimal.
std::string TableMarkdown(const Table& table);

/// CSV of the same shape (method, then mIoU/mAcc per column, four decimals, then scene counts).
std::string TableCsv(const Table& table);

/// The run record of a table (`utto table --json`): tool, version, command line, the run folders
/// read, the convention, and every cell with its full-precision mIoU/mAcc and the scenes summed.
std::string TableJson(const Table& table, const std::string& command);

}  // namespace utto::pipelines
