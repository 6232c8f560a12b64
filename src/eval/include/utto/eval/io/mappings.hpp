#pragma once
// Raw-category mapping tables of the datasets, given by the user: ScanNet's
// scannetv2-labels.combined.tsv and Matterport's category_mapping.tsv (docs/method.md §3).

#include <string>
#include <unordered_map>
#include <vector>

namespace utto::eval::io {

/// A tab-separated table with a header row; CRLF line ends accepted.
struct TsvTable {
    std::vector<std::string> header;
    std::vector<std::vector<std::string>> rows;
    /// Index of column `name`; throws FileError naming `path` when absent.
    [[nodiscard]] size_t Column(const std::string& name, const std::string& path) const;
};

/// Reads a TSV table; throws FileError for a missing file or an empty table.
TsvTable ReadTsv(const std::string& path);

/// ScanNet's raw_category -> the id in `column` ("nyu40id" for NYU40, "id" for ScanNet200). The
/// first row of a raw category wins, as in ScanNet200's preprocessing; empty cells map to 0.
std::unordered_map<std::string, int> ReadScanNetLabelMap(const std::string& path,
                                                         const std::string& column);

/// Matterport's category index (the 1-based 'index' column, as faces' category_id) -> nyu40id;
/// entry 0 (unlabeled, also used for category_id -1) and empty cells map to 0.
std::vector<int> ReadMatterportCategoryMap(const std::string& path);

}  // namespace utto::eval::io
