#include <gtest/gtest.h>

#include "../common/temp_dir.hpp"
#include "../support/planted.hpp"
#include "utto/core/error.hpp"
#include "utto/io/atomic_file.hpp"
#include "utto/io/npy.hpp"
#include "utto/io/ply.hpp"
#include "utto/io/provenance.hpp"
#include "utto/pipelines/refine.hpp"
#include "utto/pipelines/tta_plan.hpp"

namespace utto::pipelines {
namespace {
namespace fs = std::filesystem;

/// tta-plan, an in-test "external backbone" writing view_{m}.npy, and the refine config.
struct Fixture {
    testing::TempDir dir;
    testing::PlantedScene planted = testing::MakePlantedScene(3000, 4, 24, 5);
    RefinePipelineConfig cfg;

    Fixture() {
        io::WritePly(dir.File("scene.ply"), planted.scene);
        TtaPlanConfig plan;
        plan.scene = dir.File("scene.ply");
        plan.out_dir = dir.File("plan");
        plan.plan.views = 4;
        RunTtaPlan(plan);
        for (int m = 0; m < 4; ++m) {
            const core::Scene view =
                io::ReadPly(dir.File("plan/view_" + std::to_string(m) + ".ply"));
            EXPECT_EQ(view.NumVertices(), 3000);
            io::WriteNpy(dir.File("plan/view_" + std::to_string(m) + ".npy"),
                         testing::PlantedView(planted, m, 0.5f, 0.4f, 9));
        }
        io::WriteNpy(dir.File("text.npy"), planted.prototypes);
        io::WriteTextAtomic(dir.File("classes.txt"), "wall\t1\nfloor\t2\nchair\t5\nsofa\t6\n");
        cfg.scene = dir.File("scene.ply");
        cfg.plan = dir.File("plan/plan.json");
        cfg.features_pattern = dir.File("plan/view_{m}.npy");
        cfg.text = dir.File("text.npy");
        cfg.classes = dir.File("classes.txt");
        cfg.out_dir = dir.File("out");
        cfg.refine.tta.tau = 10.0;
    }
};

TEST(RefinePipeline, WritesTheFourOutputsWithTheStatedShapes) {
    Fixture f;
    const RefinePipelineReport rep = RunRefine(f.cfg);
    EXPECT_EQ(rep.vertices, 3000);
    const core::Scene labels = io::ReadPly(f.dir.File("out/labels.ply"));
    ASSERT_EQ(labels.NumVertices(), 3000);
    for (const char* s : {"label", "confidence", "uncertainty"})
        ASSERT_TRUE(labels.scalars.count(s)) << s;
    const core::MatrixXfR probs = io::ReadNpyMatrix(f.dir.File("out/probs.npy"));
    const core::MatrixXfR unary = io::ReadNpyMatrix(f.dir.File("out/unary.npy"));
    ASSERT_EQ(probs.rows(), 3000);
    ASSERT_EQ(probs.cols(), 4);
    ASSERT_EQ(unary.rows(), 3000);
    ASSERT_EQ(unary.cols(), 4);
    const std::vector<int> ids = {1, 2, 5, 6};
    int right = 0, unary_right = 0;
    for (int64_t v = 0; v < 3000; ++v) {
        EXPECT_NEAR(probs.row(v).cast<double>().sum(), 1.0, 1e-6);
        EXPECT_GE(probs.row(v).minCoeff(), -1e-9f);
        Eigen::Index best = 0, ubest = 0;
        probs.row(v).maxCoeff(&best);
        unary.row(v).maxCoeff(&ubest);
        EXPECT_EQ(labels.scalars.at("label")[static_cast<size_t>(v)],
                  ids[static_cast<size_t>(best)]);  // class-list ids
        EXPECT_GE(labels.scalars.at("uncertainty")[static_cast<size_t>(v)], 0.0);
        EXPECT_LE(labels.scalars.at("uncertainty")[static_cast<size_t>(v)], 1.0);
        right += best == f.planted.truth[static_cast<size_t>(v)] ? 1 : 0;
        unary_right += ubest == f.planted.truth[static_cast<size_t>(v)] ? 1 : 0;
    }
    EXPECT_GT(right, unary_right);
    const nlohmann::json run = io::ReadJson(f.dir.File("out/run.json"));
    EXPECT_EQ(run["setting"], "private");
    EXPECT_EQ(run["inputs"]["features"].size(), 4u);
    EXPECT_EQ(run["inputs"]["scene"]["crc32"].get<std::string>().size(), 8u);
    EXPECT_TRUE(run["plan_scene_matches"].get<bool>());
    for (const char* k : {"iterations", "relative_residual", "termination"})
        EXPECT_TRUE(run["solver"].contains(k)) << k;
    for (const char* k : {"tta_aggregation", "text_prototypes", "graphs", "solve"})
        EXPECT_TRUE(run["time_s"].contains(k)) << k;
    EXPECT_EQ(run["solver"]["termination"], "converged");
    EXPECT_EQ(run["parameters"]["refine"], f.cfg.refine.ToJson());  // tau = 10, not the default
    EXPECT_TRUE(run["solver"].contains("simplex_deviation"));
}

TEST(RefinePipeline, PlanRecordsMatricesThatReproduceTheViews) {
    Fixture f;
    const nlohmann::json plan = io::ReadJson(f.dir.File("plan/plan.json"));
    ASSERT_EQ(plan["augmentations"].size(), 4u);
    for (int m = 0; m < 4; ++m) {
        const auto& a = plan["augmentations"][static_cast<size_t>(m)];
        Eigen::Matrix4d mat;
        for (int r = 0; r < 4; ++r)
            for (int c = 0; c < 4; ++c)
                mat(r, c) = a["matrix"][static_cast<size_t>(r)][static_cast<size_t>(c)];
        if (m == 0) {
            EXPECT_TRUE(mat.isApprox(Eigen::Matrix4d::Identity()));
        }
        const core::Scene view = io::ReadPly(f.dir.File("plan/" + a["file"].get<std::string>()));
        for (int64_t v = 0; v < 3000; v += 301) {
            const Eigen::Vector4d p =
                mat * f.planted.scene.positions.row(v).cast<double>().transpose().homogeneous();
            EXPECT_NEAR((p.head<3>() - view.positions.row(v).cast<double>().transpose()).norm(),
                        0.0, 1e-5);
        }
        EXPECT_TRUE(view.scalars.empty());  // geometry only
    }
}

/// Runs the refine pipeline expecting a FileError that mentions `fragment`, and no output folder.
void ExpectRejected(Fixture& f, const std::string& fragment) {
    try {
        RunRefine(f.cfg);
        FAIL() << "expected an error mentioning " << fragment;
    } catch (const core::Error& e) {
        EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(f.cfg.out_dir));
    for (const auto& e : fs::directory_iterator(f.dir.path())) {
        EXPECT_EQ(e.path().filename().string().find(".out.staging"), std::string::npos)
            << "staging left behind";
    }
}

TEST(RefinePipeline, BadInputsAreClearErrorsAndWriteNothing) {
    {
        Fixture f;
        testing::WriteBytes(
            f.dir.File("scene.ply"),
            "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nend_header\n");
        ExpectRejected(f, "scene.ply");
    }
    {
        Fixture f;
        testing::WriteBytes(f.dir.File("plan/view_2.npy"), "\x93NUMPY\x01\x00garbage");
        ExpectRejected(f, "view_2.npy");
    }
    {
        Fixture f;
        io::WriteNpy(f.dir.File("plan/view_1.npy"), core::MatrixXfR::Ones(2999, 24));
        ExpectRejected(f, "has 2999 rows but the scene");
    }
    {
        Fixture f;
        core::MatrixXfR h = testing::PlantedView(f.planted, 3, 0.5f, 0.4f, 9);
        h(1234, 5) = std::numeric_limits<float>::quiet_NaN();
        io::WriteNpy(f.dir.File("plan/view_3.npy"), h);
        ExpectRejected(f, "row 1234");
    }
    {
        Fixture f;
        io::WriteTextAtomic(f.dir.File("classes.txt"), "\n# nothing\n");
        ExpectRejected(f, "empty");
    }
    {
        Fixture f;
        io::WriteTextAtomic(f.dir.File("classes.txt"), "wall\nfloor\n");
        ExpectRejected(f, "lists 2");
    }
}

}  // namespace
}  // namespace utto::pipelines
