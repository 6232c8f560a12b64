// .sens writer/reader round trip, colour payload never decoded, truncated files rejected.
#include <gtest/gtest.h>

#include <filesystem>

#include "../common/temp_dir.hpp"
#include "utto/core/error.hpp"
#include "utto/recon/io/depth_sequence.hpp"
#include "utto/recon/io/ground_truth.hpp"
#include "utto/recon/io/sens_file.hpp"

using namespace utto::recon::io;

namespace {

SensHeader SmallHeader(int32_t compression) {
    SensHeader h;
    h.sensor_name = "StructureSensor";
    h.depth_compression = compression;
    h.depth_width = 4;
    h.depth_height = 3;
    h.color_width = 4;
    h.color_height = 3;
    h.intrinsic_depth(0, 0) = 3.0f;
    h.intrinsic_depth(1, 1) = 3.5f;
    h.intrinsic_depth(0, 2) = 1.5f;
    h.intrinsic_depth(1, 2) = 1.0f;
    return h;
}

std::vector<SensFrameData> SmallFrames() {
    std::vector<SensFrameData> frames(3);
    for (int i = 0; i < 3; ++i) {
        frames[i].depth.resize(12);
        for (int p = 0; p < 12; ++p) frames[i].depth[p] = static_cast<uint16_t>(1000 + 100 * i + p);
        frames[i].color_payload =
            std::string(static_cast<size_t>(20 + 7 * i), static_cast<char>('a' + i));
        frames[i].camera_to_world(0, 3) = static_cast<float>(i) * 0.5f;
    }
    return frames;
}

}  // namespace

TEST(SensFile, RoundTripZlibAndRaw) {
    for (int32_t compression : {0, 1}) {
        utto::testing::TempDir tmp;
        const std::string path = tmp.File("scene.sens");
        WriteSens(path, SmallHeader(compression), SmallFrames());
        DepthSequence seq(path, DepthFormat::kAuto, {});
        EXPECT_EQ(seq.format(), DepthFormat::kSens);
        ASSERT_EQ(seq.NumFrames(), 3u);
        EXPECT_DOUBLE_EQ(seq.intrinsics().fx, 3.0);
        EXPECT_DOUBLE_EQ(seq.intrinsics().fy, 3.5);
        EXPECT_EQ(seq.intrinsics().width, 4);
        EXPECT_DOUBLE_EQ(seq.depth_scale(), 1000.0);
        const auto d = seq.LoadDepth(2);
        EXPECT_FLOAT_EQ(d.depth[5], 1.205f);  // 1000 + 100 * 2 + 5
        const auto gt = ReadGroundTruth(seq);
        ASSERT_EQ(gt.size(), 3u);
        EXPECT_DOUBLE_EQ((*gt[2])(0, 3), 1.0);
    }
}

TEST(SensFile, ColourPayloadIsSkippedNotDecoded) {
    utto::testing::TempDir tmp;
    auto frames = SmallFrames();
    WriteSens(tmp.File("a.sens"), SmallHeader(1), frames);
    for (auto& f : frames)
        f.color_payload.assign(f.color_payload.size(), '\xff');  // garbage, same length
    WriteSens(tmp.File("b.sens"), SmallHeader(1), frames);
    DepthSequence a(tmp.File("a.sens"), DepthFormat::kSens, {});
    DepthSequence b(tmp.File("b.sens"), DepthFormat::kSens, {});
    for (size_t i = 0; i < 3; ++i) EXPECT_EQ(a.LoadDepth(i).depth, b.LoadDepth(i).depth);
}

TEST(SensFile, TruncatedFileIsAClearError) {
    utto::testing::TempDir tmp;
    WriteSens(tmp.File("full.sens"), SmallHeader(1), SmallFrames());
    const std::string bytes = utto::testing::ReadBytes(tmp.File("full.sens"));
    for (size_t cut : {size_t{10}, size_t{200}, bytes.size() - 30}) {
        utto::testing::WriteBytes(tmp.File("cut.sens"), bytes.substr(0, cut));
        try {
            DepthSequence seq(tmp.File("cut.sens"), DepthFormat::kSens, {});
            FAIL() << "expected an error at cut " << cut;
        } catch (const utto::core::FileError& e) {
            EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
        }
    }
}

TEST(SensFile, UnsupportedDepthCompressionIsRejected) {
    utto::testing::TempDir tmp;
    WriteSens(tmp.File("occi.sens"), SmallHeader(2), SmallFrames());
    EXPECT_THROW(DepthSequence(tmp.File("occi.sens"), DepthFormat::kSens, {}),
                 utto::core::FileError);
}
