#pragma once
// index.html of `utto run` / `utto table` results: one row per finished scene job with its scores
// and a link to the scene's page (`utto view` writes view.html into the job folder).

#include <string>
#include <vector>

namespace utto::pipelines {

/// Name of a job's page inside its folder.
inline constexpr const char* kScenePageName = "view.html";

/// Writes `index_path` atomically: per run folder, a table of method, label set, scene, mIoU and
/// mAcc of every finished job (DONE present), linking its view.html when it exists and its folder
/// otherwise; links are relative to the index. Throws FileError on an unreadable metrics.json.
void WriteResultsIndex(const std::string& index_path, const std::vector<std::string>& run_dirs);

}  // namespace utto::pipelines
