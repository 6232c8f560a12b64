// index.html of run results: one row per finished job, linking its page or its folder; run pages
// are written only for finished segmentation jobs without one.
#include <gtest/gtest.h>

#include "fixture.hpp"
#include "utto/pipelines/results_index.hpp"
#include "utto/view/page.hpp"

namespace utto::view {
namespace {

namespace fs = std::filesystem;

void Job(const fs::path& dir, double miou, bool done) {
    fs::create_directories(dir);
    io::WriteJson((dir / "metrics.json").string(), {{"miou", miou}, {"macc", 0.5}});
    if (done) io::WriteTextAtomic((dir / "DONE").string(), "{}");
}

TEST(ResultsIndex, RowsLinkPagesOrFolders) {
    testing::TempDir dir;
    const fs::path run = dir.path() / "run";
    Job(run / "utto" / "scannet20" / "scene_a", 0.4567, true);
    Job(run / "utto" / "scannet20" / "scene_b", 0.25, true);
    Job(run / "backbone" / "scannet20" / "scene_a", 0.125, false);  // not finished: no row
    io::WriteTextAtomic((run / "utto" / "scannet20" / "scene_a" / "view.html").string(),
                        "<html></html>");
    fs::create_directories(run / "_work" / "scene_a");
    pipelines::WriteResultsIndex((run / "index.html").string(), {run.string()});
    const std::string html = testing::ReadBytes((run / "index.html").string());
    EXPECT_NE(
        html.find(
            "<a "
            "href=\"utto/scannet20/scene_a/view.html\">scene_a</a></td><td>45.7</td><td>50.0</td>"),
        std::string::npos)
        << html;
    EXPECT_NE(html.find("<a href=\"utto/scannet20/scene_b\">scene_b</a></td><td>25.0</td>"),
              std::string::npos)
        << html;
    EXPECT_EQ(html.find("12.5"), std::string::npos);
    EXPECT_EQ(html.find("_work"), std::string::npos);
    EXPECT_NE(html.find("2 finished scene jobs, 1 with a page."), std::string::npos);

    // From elsewhere (utto table's folder) the links go through the run folder.
    fs::create_directories(dir.File("tables"));
    pipelines::WriteResultsIndex(dir.File("tables/index.html"), {run.string()});
    EXPECT_NE(testing::ReadBytes(dir.File("tables/index.html"))
                  .find("href=\"../run/utto/scannet20/scene_b\""),
              std::string::npos);
}

TEST(ResultsIndex, RunPagesForFinishedSegmentations) {
    if (!PageLibraryAvailable())
        GTEST_SKIP() << "three.js not embedded: run scripts/install-deps.sh and configure again";
    testing::TempDir dir;
    const auto fx = testing::MakeSegmentedRun(dir, 12);
    const fs::path job = dir.path() / "run" / "utto" / "scannet20" / "scene_a";
    fs::create_directories(job.parent_path());
    fs::rename(fx.run_dir, job);
    io::WriteTextAtomic((job / "DONE").string(), "{}");
    EXPECT_EQ(WriteRunPages(dir.File("run"), 250000), 1);
    EXPECT_TRUE(fs::exists(job / "view.html"));
    EXPECT_EQ(WriteRunPages(dir.File("run"), 250000), 0);  // a page that exists is kept
}

}  // namespace
}  // namespace utto::view
