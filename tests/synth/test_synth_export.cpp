// The written scene (utto synth): layout, byte-identical reruns, and depth that lands on the
// reference mesh when back-projected with the written poses and intrinsics.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <set>

#include "../common/temp_dir.hpp"
#include "utto/core/error.hpp"
#include "utto/io/ply.hpp"
#include "utto/io/provenance.hpp"
#include "utto/pipelines/synth.hpp"
#include "utto/render/top_view.hpp"
#include "utto/synth/depth_png.hpp"
#include "utto/synth/scannet_export.hpp"

namespace {

namespace fs = std::filesystem;
using namespace utto;

pipelines::SynthConfig Config(const std::string& out, uint64_t seed, int frames, bool noise,
                              int w = 160, int h = 120) {
    pipelines::SynthConfig c;
    c.out_dir = out;
    c.first_seed = seed;
    c.trajectory.frames = frames;
    c.camera = render::PinholeIntrinsics{}.Resized(w, h);
    c.noise.enabled = noise;
    return c;
}

std::vector<std::string> Files(const fs::path& dir) {
    std::vector<std::string> out;
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
        if (e.is_regular_file()) out.push_back(fs::relative(e.path(), dir).string());
    }
    std::sort(out.begin(), out.end());
    return out;
}

TEST(SynthExport, WritesTheScanNetLayout) {
    utto::testing::TempDir tmp;
    const auto s = pipelines::RunSynth(Config(tmp.File("out"), 7, 3, true));
    EXPECT_EQ(s.scenes, 1);
    EXPECT_EQ(s.frames, 3);
    const fs::path scene = tmp.path() / "out" / "synth_000007";
    EXPECT_EQ(Files(scene),
              (std::vector<std::string>{
                  "depth/0.png", "depth/1.png", "depth/2.png", "intrinsic/intrinsic_depth.txt",
                  "pose/0.txt", "pose/1.txt", "pose/2.txt", "scene.json", "synth_000007_gt.ply",
                  "synth_000007_observable.ply", "synth_000007_scanned.ply"}));
    EXPECT_TRUE(fs::exists(tmp.path() / "out" / "synth_run.json"));
    const core::Scene gt =
        io::ReadPly((scene / "synth_000007_gt.ply").string(), io::PlyReadOptions{true});
    EXPECT_FALSE(gt.HasColors());
    ASSERT_TRUE(gt.scalars.count("label") && gt.scalars.count("instance"));
    EXPECT_GT(gt.faces.rows(), 1000);
    const auto json = io::ReadJson((scene / "scene.json").string());
    EXPECT_EQ(json["seed"], 7);
    EXPECT_EQ(json["scene"], "synth_000007");
    EXPECT_EQ(json["camera"]["width"], 160);
    EXPECT_TRUE(json["noise"]["enabled"].get<bool>());
    EXPECT_GE(json["objects"].size(), 10U);
    EXPECT_FALSE(json.contains("text_items")) << "no text items unless asked for";
    EXPECT_FALSE(json.contains("audit_rgb"));
    const synth::DepthImage16 d = synth::ReadDepthPng((scene / "depth/0.png").string());
    EXPECT_EQ(d.width, 160);
    EXPECT_EQ(d.height, 120);
    const render::PinholeIntrinsics k =
        synth::ReadIntrinsicText((scene / "intrinsic/intrinsic_depth.txt").string(), 160, 120);
    EXPECT_NEAR(k.fx, 577.6 / 4, 1e-6);
    EXPECT_NEAR(k.cx, 79.5, 1e-6);
}

TEST(SynthExport, TextItemsAndAuditFramesAreListed) {
    utto::testing::TempDir tmp;
    pipelines::SynthConfig c = Config(tmp.File("out"), 2, 2, true);
    c.room.text_items = 5;
    c.room.text_relief_mm = 2.0;
    c.audit_rgb = true;
    pipelines::RunSynth(c);
    const fs::path scene = tmp.path() / "out" / "synth_000002";
    const auto json = io::ReadJson((scene / "scene.json").string());
    ASSERT_TRUE(json.contains("text_items"));
    EXPECT_EQ(json["text_items"].size(), 5U);
    for (const auto& t : json["text_items"]) {
        EXPECT_FALSE(t["lines"].empty());
        EXPECT_EQ(t["corners"].size(), 4U);
        EXPECT_DOUBLE_EQ(t["relief_m"].get<double>(), 0.002);
        bool listed = false;
        for (const auto& o : json["objects"]) listed |= o["instance"] == t["instance"];
        EXPECT_TRUE(listed);
    }
    EXPECT_EQ(json["audit_rgb"]["width"], 320) << "twice the depth camera's resolution";
    for (const char* f : {"audit_rgb/0.png", "audit_rgb/1.png"}) {
        const render::Rgb8Image im = render::ReadRgbPng((scene / f).string());
        EXPECT_EQ(im.width, 320);
        EXPECT_EQ(im.height, 240);
    }
}

TEST(SynthExport, SameSeedGivesByteIdenticalOutput) {
    utto::testing::TempDir tmp;
    pipelines::RunSynth(Config(tmp.File("a"), 11, 4, true));
    pipelines::SynthConfig c = Config(tmp.File("b"), 11, 4, true);
    c.threads = 1;  // a different thread count must not change a byte
    pipelines::RunSynth(c);
    pipelines::RunSynth(Config(tmp.File("c"), 12, 4, true));
    const fs::path a = tmp.path() / "a" / "synth_000011", b = tmp.path() / "b" / "synth_000011";
    const auto files = Files(a);
    ASSERT_EQ(files, Files(b));
    ASSERT_EQ(files.size(), 13U);
    for (const std::string& f : files) {
        EXPECT_EQ(utto::testing::ReadBytes((a / f).string()),
                  utto::testing::ReadBytes((b / f).string()))
            << f;
    }
    EXPECT_NE(
        utto::testing::ReadBytes((a / "depth/0.png").string()),
        utto::testing::ReadBytes((tmp.path() / "c" / "synth_000012" / "depth/0.png").string()));
}

double PointTriangleDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                             const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
    // Ericson, Real-Time Collision Detection, 5.1.5 (closest point on a triangle).
    const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
    const double d1 = ab.dot(ap), d2 = ac.dot(ap);
    if (d1 <= 0 && d2 <= 0) return (p - a).norm();
    const Eigen::Vector3d bp = p - b;
    const double d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0 && d4 <= d3) return (p - b).norm();
    const double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) return (p - (a + d1 / (d1 - d3) * ab)).norm();
    const Eigen::Vector3d cp = p - c;
    const double d5 = ab.dot(cp), d6 = ac.dot(cp);
    if (d6 >= 0 && d5 <= d6) return (p - c).norm();
    const double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) return (p - (a + d2 / (d2 - d6) * ac)).norm();
    const double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
        return (p - (b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b))).norm();
    const double denom = 1.0 / (va + vb + vc);
    return (p - (a + ab * (vb * denom) + ac * (vc * denom))).norm();
}

// Brute-force distance from sampled back-projected pixels to every triangle of the written mesh.
std::vector<double> BackProjectionDistances(const fs::path& scene, int frames, int w, int h,
                                            int stride) {
    const std::string name = scene.filename().string();
    const core::Scene gt = io::ReadPly((scene / (name + "_gt.ply")).string());
    const render::PinholeIntrinsics k =
        synth::ReadIntrinsicText((scene / "intrinsic/intrinsic_depth.txt").string(), w, h);
    std::vector<double> dist;
    for (int f = 0; f < frames; ++f) {
        const synth::DepthImage16 d =
            synth::ReadDepthPng((scene / "depth" / (std::to_string(f) + ".png")).string());
        const Eigen::Isometry3d pose =
            synth::ReadPoseText((scene / "pose" / (std::to_string(f) + ".txt")).string());
        for (int v = f % stride; v < h; v += stride) {
            for (int u = (f / 2) % stride; u < w; u += stride) {
                const uint16_t mm = d.pixels[static_cast<size_t>(v * w + u)];
                if (mm == 0) continue;
                const double z = mm / 1000.0;
                const Eigen::Vector3d p =
                    pose * Eigen::Vector3d((u - k.cx) / k.fx * z, (v - k.cy) / k.fy * z, z);
                double best = 1e9;
                for (Eigen::Index t = 0; t < gt.faces.rows(); ++t) {
                    const Eigen::Vector3d a = gt.positions.row(gt.faces(t, 0)).cast<double>();
                    if ((a - p).squaredNorm() > 4.0) continue;  // triangles are < 1 m across
                    best = std::min(best, PointTriangleDistance(
                                              p, a, gt.positions.row(gt.faces(t, 1)).cast<double>(),
                                              gt.positions.row(gt.faces(t, 2)).cast<double>()));
                }
                dist.push_back(best);
            }
        }
    }
    return dist;
}

double Quantile(std::vector<double> v, double q) {
    std::sort(v.begin(), v.end());
    return v[static_cast<size_t>(q * static_cast<double>(v.size() - 1))];
}

TEST(SynthExport, BackProjectedDepthLandsOnTheReferenceMesh) {
    utto::testing::TempDir tmp;
    pipelines::RunSynth(Config(tmp.File("ideal"), 5, 4, false, 320, 240));
    const auto ideal =
        BackProjectionDistances(tmp.path() / "ideal" / "synth_000005", 4, 320, 240, 16);
    ASSERT_GT(ideal.size(), 800U);
    EXPECT_LT(Quantile(ideal, 0.5), 0.01);
    EXPECT_LT(Quantile(ideal, 0.5), 0.001);  // millimetre rounding only
    EXPECT_LT(Quantile(ideal, 0.99), 0.01);
    pipelines::RunSynth(Config(tmp.File("noisy"), 5, 4, true, 320, 240));
    const auto noisy =
        BackProjectionDistances(tmp.path() / "noisy" / "synth_000005", 4, 320, 240, 16);
    EXPECT_LT(Quantile(noisy, 0.5), 0.02);
    RecordProperty("ideal_median_mm", std::to_string(1000.0 * Quantile(ideal, 0.5)));
    RecordProperty("ideal_p99_mm", std::to_string(1000.0 * Quantile(ideal, 0.99)));
    RecordProperty("noisy_median_mm", std::to_string(1000.0 * Quantile(noisy, 0.5)));
    RecordProperty("samples", std::to_string(ideal.size()));
    EXPECT_GT(Quantile(noisy, 0.5), Quantile(ideal, 0.5));
}

TEST(SynthExport, SplitsAndBadConfigWriteNothing) {
    EXPECT_STREQ(pipelines::SynthSplit(0), "validation");
    EXPECT_STREQ(pipelines::SynthSplit(9999), "validation");
    EXPECT_STREQ(pipelines::SynthSplit(100000), "train");
    EXPECT_STREQ(pipelines::SynthSplit(199999), "train");
    EXPECT_STREQ(pipelines::SynthSplit(50000), "other");
    utto::testing::TempDir tmp;
    pipelines::SynthConfig c = Config(tmp.File("bad"), 1, 0, true);
    EXPECT_THROW(pipelines::RunSynth(c), core::ConfigError);
    EXPECT_FALSE(fs::exists(tmp.File("bad")));
    c = Config(tmp.File("split"), 100000, 1, true, 80, 60);
    c.count = 2;
    const auto s = pipelines::RunSynth(c);
    EXPECT_EQ(s.scenes, 2);
    EXPECT_TRUE(fs::exists(tmp.path() / "split" / "synth_100001" / "depth" / "0.png"));
    EXPECT_EQ(synth::SceneName(123), "synth_000123");
    EXPECT_EQ(synth::SceneName(1234567), "synth_1234567");
}

}  // namespace
