// Readers against the real data in ../shared/data and against folders written here.
#include <gtest/gtest.h>
#include <png.h>

#include <Eigen/Geometry>
#include <filesystem>
#include <fstream>

#include "../common/data_dir.hpp"
#include "../common/temp_dir.hpp"
#include "utto/core/error.hpp"
#include "utto/recon/io/depth_sequence.hpp"
#include "utto/recon/io/ground_truth.hpp"
#include "utto/recon/io/png16.hpp"

namespace fs = std::filesystem;
using namespace utto::recon;
using namespace utto::recon::io;

TEST(DepthSequence, TumFr1XyzRealData) {
    UTTO_REQUIRE_DATA("tum_fr1_xyz");
    const std::string dir = utto::testing::DataDir() + "/tum_fr1_xyz";
    DepthSequence seq(dir, DepthFormat::kAuto, {});
    EXPECT_EQ(seq.format(), DepthFormat::kTum);
    ASSERT_EQ(seq.NumFrames(), 37u);
    EXPECT_NEAR(seq.Timestamp(0), 1305031102.160407, 1e-6);
    EXPECT_DOUBLE_EQ(seq.intrinsics().fx, 517.3);
    EXPECT_DOUBLE_EQ(seq.intrinsics().cy, 255.3);
    EXPECT_EQ(seq.intrinsics().width, 640);
    EXPECT_DOUBLE_EQ(seq.depth_scale(), 5000.0);
    const DepthImage d = seq.LoadDepth(0);
    size_t valid = 0;
    double sum = 0;
    for (float v : d.depth)
        if (v > 0) {
            ++valid;
            sum += v;
        }
    EXPECT_GT(valid, d.depth.size() / 2);
    EXPECT_GT(sum / static_cast<double>(valid), 0.5);  // a desk scene at roughly 0.5-2 m
    EXPECT_LT(sum / static_cast<double>(valid), 2.5);
    const auto gt = ReadGroundTruth(seq);
    ASSERT_EQ(gt.size(), 37u);
    for (const auto& p : gt) ASSERT_TRUE(p.has_value());
    // groundtruth.txt line nearest 1305031102.160407 is 1305031102.1614 (tx 1.3405).
    EXPECT_NEAR((*gt[0])(0, 3), 1.3405, 5e-3);
}

TEST(DepthSequence, RedwoodRealData) {
    UTTO_REQUIRE_DATA("redwood_open3d/RGBD");
    const std::string dir = utto::testing::DataDir() + "/redwood_open3d/RGBD";
    DepthSequence seq(dir, DepthFormat::kAuto, {});
    EXPECT_EQ(seq.format(), DepthFormat::kRedwood);
    ASSERT_EQ(seq.NumFrames(), 5u);
    EXPECT_DOUBLE_EQ(seq.intrinsics().fx, 525.0);
    EXPECT_DOUBLE_EQ(seq.intrinsics().cx, 319.5);
    EXPECT_NE(seq.intrinsics_source().find("camera_primesense.json"), std::string::npos);
    const auto gt = ReadGroundTruth(seq);
    ASSERT_EQ(gt.size(), 5u);
    ASSERT_TRUE(gt[0].has_value());
    EXPECT_NEAR((*gt[0])(0, 0), -0.2739592186924325, 1e-12);
    EXPECT_NEAR((*gt[0])(2, 3), 2.1264800183565487, 1e-12);
}

TEST(DepthSequence, SevenScenesLayoutReal3DMatch) {
    UTTO_REQUIRE_DATA("3dmatch_replica/3dmatch/seq-01");
    const std::string dir = utto::testing::DataDir() + "/3dmatch_replica/3dmatch/seq-01";
    DepthSequence seq(dir, DepthFormat::kAuto, {});
    EXPECT_EQ(seq.format(), DepthFormat::kSevenScenes);
    ASSERT_EQ(seq.NumFrames(), 5u);
    EXPECT_DOUBLE_EQ(seq.Timestamp(3), 116.0);
    EXPECT_NEAR(seq.intrinsics().fx, 570.342, 1e-3);  // from ../camera-intrinsics.txt
    const auto gt = ReadGroundTruth(seq);
    for (const auto& p : gt) {
        ASSERT_TRUE(p.has_value());
        const Eigen::Matrix3d r = p->topLeftCorner(3, 3);
        EXPECT_NEAR(r.determinant(), 1.0, 1e-3);
    }
}

// Replica office0 in NICE-SLAM's layout: results/depthNNNNNN.png (value / 6553.5 = m),
// traj.txt (line n = frame n, camera-to-world row-major), ../cam_params.json.
TEST(DepthSequence, ReplicaNiceSlamLayoutRealData) {
    UTTO_REQUIRE_DATA("3dmatch_replica/replica/office0");
    const std::string dir = utto::testing::DataDir() + "/3dmatch_replica/replica/office0";
    DepthSequence seq(dir, DepthFormat::kAuto, {});
    EXPECT_EQ(seq.format(), DepthFormat::kReplica);
    ASSERT_EQ(seq.NumFrames(), 4u);
    EXPECT_DOUBLE_EQ(seq.Timestamp(3), 3.0);
    EXPECT_DOUBLE_EQ(seq.intrinsics().fx, 600.0);
    EXPECT_DOUBLE_EQ(seq.intrinsics().cy, 339.5);
    EXPECT_EQ(seq.intrinsics().width, 1200);
    EXPECT_EQ(seq.intrinsics().height, 680);
    EXPECT_DOUBLE_EQ(seq.depth_scale(), 6553.5);
    EXPECT_NE(seq.intrinsics_source().find("cam_params.json"), std::string::npos);
    const DepthImage d = seq.LoadDepth(0);
    const Image16 raw = ReadPng16(seq.DepthFile(0));
    const size_t centre = 340 * 1200 + 600;
    ASSERT_GT(raw.pixels[centre], 0);
    EXPECT_NEAR(d.depth[centre], raw.pixels[centre] / 6553.5, 1e-6);
    const auto gt = ReadGroundTruth(seq);
    ASSERT_EQ(gt.size(), 4u);
    for (const auto& p : gt) ASSERT_TRUE(p.has_value());
    // traj.txt, first line: 9.062491181555123454e-01 ... -3.569159214564542326e-01 (row 0).
    EXPECT_NEAR((*gt[0])(0, 0), 0.9062491181555123, 1e-12);
    EXPECT_NEAR((*gt[0])(0, 3), -0.3569159214564542, 1e-12);
    EXPECT_NEAR((*gt[1])(0, 3), -0.3392391072404580, 1e-12);  // line 2 is frame 1
    EXPECT_NE(ParseDepthFormat("replica"), DepthFormat::kAuto);
    EXPECT_EQ(DepthFormatName(DepthFormat::kReplica), "replica");
}

TEST(DepthSequence, ReplicaWithoutCamParamsNeedsIntrinsics) {
    utto::testing::TempDir tmp;
    const fs::path dir = tmp.path() / "office";
    fs::create_directories(dir / "results");
    WritePng16((dir / "results" / "depth000000.png").string(),
               Image16{8, 6, std::vector<uint16_t>(48, 13107)});
    std::ofstream(dir / "traj.txt") << "1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1\n";
    try {
        DepthSequence seq(dir.string(), DepthFormat::kAuto, {});
        ADD_FAILURE() << "no error without cam_params.json";
    } catch (const utto::core::FileError& e) {
        EXPECT_NE(std::string(e.what()).find("cam_params.json"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("intrinsics"), std::string::npos) << e.what();
    }
    SequenceOverrides o;
    o.intrinsics = std::array<double, 4>{5.0, 5.0, 3.5, 2.5};
    DepthSequence seq(dir.string(), DepthFormat::kReplica, o);
    EXPECT_NEAR(seq.LoadDepth(0).depth[0], 13107 / 6553.5, 1e-6);  // NICE-SLAM's scale by default
    std::ofstream(dir / "traj.txt") << "1 0 0\n";
    EXPECT_THROW(ReadGroundTruth(seq), utto::core::FileError);
}

namespace {

void WriteScanNetFolder(const fs::path& dir, int frames, bool with_intrinsics) {
    fs::create_directories(dir / "depth");
    fs::create_directories(dir / "pose");
    Image16 img{8, 6, std::vector<uint16_t>(48, 1500)};
    for (int i = 0; i < frames; ++i) {
        img.pixels[static_cast<size_t>(i)] = 0;
        WritePng16((dir / "depth" / (std::to_string(i) + ".png")).string(), img);
        std::ofstream(dir / "pose" / (std::to_string(i) + ".txt"))
            << "1 0 0 " << i << "\n0 1 0 0\n0 0 1 0\n0 0 0 1\n";
    }
    if (with_intrinsics) {
        fs::create_directories(dir / "intrinsic");
        std::ofstream(dir / "intrinsic" / "intrinsic_depth.txt")
            << "5 0 3.5 0\n0 5 2.5 0\n0 0 1 0\n0 0 0 1\n";
    }
}

}  // namespace

TEST(DepthSequence, ScanNetFolderOrderScaleAndPoses) {
    utto::testing::TempDir tmp;
    const fs::path dir = tmp.path() / "scene";
    WriteScanNetFolder(dir, 12, true);
    DepthSequence seq(dir.string(), DepthFormat::kAuto, {});
    EXPECT_EQ(seq.format(), DepthFormat::kScanNet);
    ASSERT_EQ(seq.NumFrames(), 12u);
    EXPECT_DOUBLE_EQ(seq.Timestamp(10), 10.0);  // numeric, not lexicographic order
    const DepthImage d = seq.LoadDepth(10);
    EXPECT_EQ(d.depth[10], 0.0f);
    EXPECT_FLOAT_EQ(d.depth[11], 1.5f);
    EXPECT_DOUBLE_EQ(seq.intrinsics().fx, 5.0);
    const auto gt = ReadGroundTruth(seq);
    EXPECT_DOUBLE_EQ((*gt[10])(0, 3), 10.0);
    SequenceOverrides o;
    o.depth_scale = 500.0;
    o.intrinsics = std::array<double, 4>{6, 7, 3, 2};
    DepthSequence seq2(dir.string(), DepthFormat::kSynthRooms, o);
    EXPECT_FLOAT_EQ(seq2.LoadDepth(0).depth[1], 3.0f);
    EXPECT_DOUBLE_EQ(seq2.intrinsics().fy, 7.0);
}

TEST(DepthSequence, MissingIntrinsicsIsAClearError) {
    utto::testing::TempDir tmp;
    const fs::path dir = tmp.path() / "scene";
    WriteScanNetFolder(dir, 2, false);
    try {
        DepthSequence seq(dir.string(), DepthFormat::kScanNet, {});
        FAIL() << "expected an error";
    } catch (const utto::core::FileError& e) {
        EXPECT_NE(std::string(e.what()).find("intrinsic_depth.txt: intrinsics: missing"),
                  std::string::npos)
            << e.what();
    }
}

TEST(DepthSequence, MissingDepthFileIsAClearError) {
    utto::testing::TempDir tmp;
    fs::create_directories(tmp.path() / "depth");
    std::ofstream(tmp.path() / "depth.txt") << "# header\n1.0 depth/a.png\n";
    try {
        DepthSequence seq(tmp.path().string(), DepthFormat::kTum, {});
        FAIL() << "expected an error";
    } catch (const utto::core::FileError& e) {
        EXPECT_NE(std::string(e.what()).find("a.png: depth image: missing file"), std::string::npos)
            << e.what();
    }
}

TEST(DepthSequence, EightBitPngIsRejected) {
    utto::testing::TempDir tmp;
    {  // an 8-bit grayscale PNG, as a colour-converted or 8-bit-quantised depth map would be
        FILE* f = std::fopen(tmp.File("d8.png").c_str(), "wb");
        png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
        png_infop info = png_create_info_struct(png);
        png_init_io(png, f);
        png_set_IHDR(png, info, 4, 2, 8, PNG_COLOR_TYPE_GRAY, PNG_INTERLACE_NONE,
                     PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
        png_write_info(png, info);
        unsigned char row[4] = {1, 2, 3, 4};
        png_write_row(png, row);
        png_write_row(png, row);
        png_write_end(png, nullptr);
        png_destroy_write_struct(&png, &info);
        std::fclose(f);
    }
    try {
        (void)ReadPng16(tmp.File("d8.png"));
        FAIL() << "expected an error";
    } catch (const utto::core::FileError& e) {
        EXPECT_NE(
            std::string(e.what()).find("expected a 16-bit single-channel PNG, found bit depth 8"),
            std::string::npos)
            << e.what();
    }
}

TEST(DepthSequence, Png16RoundTrip) {
    utto::testing::TempDir tmp;
    Image16 img{3, 2, {0, 1, 258, 65535, 4000, 7}};
    WritePng16(tmp.File("a.png"), img);
    const Image16 back = ReadPng16(tmp.File("a.png"));
    EXPECT_EQ(back.width, 3);
    EXPECT_EQ(back.pixels, img.pixels);
}
