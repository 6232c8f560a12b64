// The utto binary itself: tta-plan then refine end to end, and exit codes on bad input.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include "../common/temp_dir.hpp"
#include "../support/planted.hpp"
#include "../support/run_utto.hpp"
#include "utto/io/atomic_file.hpp"
#include "utto/io/npy.hpp"
#include "utto/io/ply.hpp"

namespace utto {
namespace {
namespace fs = std::filesystem;

using testing::RunUtto;

TEST(CliRefine, PlanThenRefineEndToEndAndExitCodes) {
    testing::TempDir dir;
    const testing::PlantedScene p = testing::MakePlantedScene(2000, 3, 16, 3);
    io::WritePly(dir.File("s.ply"), p.scene);
    ASSERT_EQ(RunUtto("tta-plan --scene " + dir.File("s.ply") + " --out " + dir.File("plan") +
                      " --views 3"),
              0);
    for (int m = 0; m < 3; ++m) {
        ASSERT_TRUE(fs::exists(dir.File("plan/view_" + std::to_string(m) + ".ply")));
        io::WriteNpy(dir.File("plan/view_" + std::to_string(m) + ".npy"),
                     testing::PlantedView(p, m, 0.4f, 0.3f, 1));
    }
    io::WriteNpy(dir.File("t.npy"), p.prototypes);
    io::WriteTextAtomic(dir.File("c.txt"), "wall\nfloor\nsofa\n");
    const std::string common = "refine --scene " + dir.File("s.ply") + " --plan " +
                               dir.File("plan/plan.json") + " --features '" +
                               dir.File("plan/view_{m}.npy") + "' --text " + dir.File("t.npy") +
                               " --classes " + dir.File("c.txt") + " --tau 10";
    ASSERT_EQ(RunUtto(common + " --out " + dir.File("out")), 0);
    for (const char* f : {"labels.ply", "probs.npy", "unary.npy", "run.json"})
        EXPECT_TRUE(fs::exists(dir.File(std::string("out/") + f))) << f;

    // Bad inputs: non-zero exit and nothing under OUT.
    io::WriteNpy(dir.File("plan/view_1.npy"), core::MatrixXfR::Zero(1999, 16));
    EXPECT_EQ(RunUtto(common + " --out " + dir.File("bad1")), 2);
    EXPECT_FALSE(fs::exists(dir.File("bad1")));
    EXPECT_NE(RunUtto(common + " --lambda-g -1 --out " + dir.File("bad2")), 0);
    EXPECT_FALSE(fs::exists(dir.File("bad2")));
    testing::WriteBytes(dir.File("broken.ply"),
                        "ply\nformat ascii 1.0\nelement vertex 3\nend_header\n");
    EXPECT_EQ(RunUtto("tta-plan --scene " + dir.File("broken.ply") + " --out " + dir.File("bad3")),
              2);
    EXPECT_FALSE(fs::exists(dir.File("bad3")));
    for (const auto& e : fs::directory_iterator(dir.path())) {
        EXPECT_EQ(e.path().filename().string().find("staging"), std::string::npos) << e.path();
    }
}

}  // namespace
}  // namespace utto
