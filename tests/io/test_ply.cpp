#include <gtest/gtest.h>

#include "../common/temp_dir.hpp"
#include "utto/core/error.hpp"
#include "utto/io/ply.hpp"

namespace utto::io {
namespace {

core::Scene MakeScene() {
    core::Scene s;
    s.positions.resize(4, 3);
    s.positions << 0, 0, 0, 1, 0, 0, 0, 1, 0, 0.25f, 0.5f, 2.0f;
    s.normals.resize(4, 3);
    s.normals << 0, 0, 1, 0, 0, 1, 0, 0, 1, 1, 0, 0;
    s.faces.resize(2, 3);
    s.faces << 0, 1, 2, 1, 3, 2;
    s.scalars["label"] = {1, 2, 3, 40};
    s.scalars["uncertainty"] = {0.0, 0.25, 0.5, 1.0};
    return s;
}

void ExpectSame(const core::Scene& a, const core::Scene& b) {
    EXPECT_TRUE(a.positions.isApprox(b.positions, 1e-6f));
    EXPECT_TRUE(a.normals.isApprox(b.normals, 1e-6f));
    EXPECT_EQ(a.faces, b.faces);
    ASSERT_EQ(a.scalars.size(), b.scalars.size());
    for (const auto& [name, values] : a.scalars) {
        ASSERT_TRUE(b.scalars.count(name)) << name;
        for (size_t i = 0; i < values.size(); ++i)
            EXPECT_NEAR(values[i], b.scalars.at(name)[i], 1e-6);
    }
}

TEST(Ply, RoundTripBinaryAndAscii) {
    testing::TempDir dir;
    const core::Scene s = MakeScene();
    for (auto fmt : {PlyFormat::kBinaryLittleEndian, PlyFormat::kAscii}) {
        PlyWriteOptions opt;
        opt.format = fmt;
        WritePly(dir.File("s.ply"), s, opt);
        ExpectSame(s, ReadPly(dir.File("s.ply")));
    }
}

TEST(Ply, ReadsHandWrittenAsciiWithColorsQuadsAndExtraElements) {
    testing::TempDir dir;
    testing::WriteBytes(
        dir.File("q.ply"),
        "ply\r\nformat ascii 1.0\r\ncomment hi\r\nelement vertex 4\r\n"
        "property double x\r\nproperty double y\r\nproperty double z\r\n"
        "property uchar red\r\nproperty uchar green\r\nproperty uchar blue\r\n"
        "property int label\r\nelement face 1\r\nproperty list uchar uint vertex_index\r\n"
        "property int category\r\nelement edge 1\r\nproperty int vertex1\r\nproperty int "
        "vertex2\r\n"
        "end_header\r\n0 0 0 255 0 0 5\r\n1 0 0 0 255 0 5\r\n1 1 0 0 0 255 6\r\n0 1 0 9 9 9 6\r\n"
        "4 0 1 2 3 7\r\n0 1\r\n");
    const core::Scene s = ReadPly(dir.File("q.ply"));
    EXPECT_EQ(s.NumVertices(), 4);
    EXPECT_FALSE(s.HasColors());  // scene colour is dropped unless asked for
    EXPECT_FALSE(s.HasNormals());
    ASSERT_EQ(s.faces.rows(), 2);  // the quad is fan-triangulated
    EXPECT_EQ(s.faces(1, 0), 0);
    EXPECT_EQ(s.faces(1, 2), 3);
    EXPECT_EQ(s.scalars.at("label")[2], 6);
    EXPECT_EQ(s.face_scalars.at("category"), (std::vector<double>{7, 7}));
    PlyReadOptions keep;
    keep.keep_colors = true;
    const core::Scene c = ReadPly(dir.File("q.ply"), keep);
    ASSERT_TRUE(c.HasColors());
    EXPECT_EQ(c.colors(1, 1), 255);
}

TEST(Ply, ReadsBigEndian) {
    testing::TempDir dir;
    std::string bytes =
        "ply\nformat binary_big_endian 1.0\nelement vertex 1\nproperty float x\nproperty float "
        "y\nproperty float z\nend_header\n";
    const float xyz[3] = {1.5f, -2.0f, 3.25f};
    for (float f : xyz) {
        char b[4];
        std::memcpy(b, &f, 4);
        bytes.append({b[3], b[2], b[1], b[0]});
    }
    testing::WriteBytes(dir.File("be.ply"), bytes);
    const core::Scene s = ReadPly(dir.File("be.ply"));
    EXPECT_FLOAT_EQ(s.positions(0, 0), 1.5f);
    EXPECT_FLOAT_EQ(s.positions(0, 1), -2.0f);
    EXPECT_FLOAT_EQ(s.positions(0, 2), 3.25f);
}

void ExpectError(const std::string& path, const std::string& fragment) {
    try {
        ReadPly(path);
        FAIL() << "expected an error mentioning " << fragment;
    } catch (const core::FileError& e) {
        const std::string msg = e.what();
        EXPECT_NE(msg.find(path), std::string::npos) << msg;
        EXPECT_NE(msg.find(fragment), std::string::npos) << msg;
    }
}

TEST(Ply, MalformedInputsNameTheFileAndProblem) {
    testing::TempDir dir;
    const std::string head =
        "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty "
        "float z\n";
    testing::WriteBytes(dir.File("a.ply"), "not a ply\n");
    ExpectError(dir.File("a.ply"), "first line");
    testing::WriteBytes(dir.File("b.ply"), head + "end_header\n0 0 0\n1 1\n");
    ExpectError(dir.File("b.ply"), "ends early");
    testing::WriteBytes(
        dir.File("c.ply"),
        "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nend_header\n0\n");
    ExpectError(dir.File("c.ply"), "x, y and z");
    testing::WriteBytes(dir.File("d.ply"),
                        head +
                            "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 "
                            "0 0\n1 1 1\n3 0 1 5\n");
    ExpectError(dir.File("d.ply"), "outside [0, 2)");
    testing::WriteBytes(dir.File("e.ply"), head + "end_header\n0 0 0\n1 nan 1\n");
    ExpectError(dir.File("e.ply"), "not finite");
    testing::WriteBytes(dir.File("f.ply"), head + "end_header\n0 0 0\n1 1 1\n2 2 2\n");
    ExpectError(dir.File("f.ply"), "more ASCII values");
    testing::WriteBytes(dir.File("g.ply"),
                        "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float "
                        "x\nproperty float y\nproperty float z\nend_header\n" +
                            std::string(20, '\0'));
    ExpectError(dir.File("g.ply"), "truncated");
    testing::WriteBytes(dir.File("h.ply"), head + "end_header\n0 0 0\n1 x 1\n");
    ExpectError(dir.File("h.ply"), "expected a number");
    ExpectError(dir.File("missing.ply"), "cannot open");
}

TEST(Ply, WriteIsAtomicAndKeepsIntegerLabels) {
    testing::TempDir dir;
    WritePly(dir.File("s.ply"), MakeScene(), {});
    const std::string bytes = testing::ReadBytes(dir.File("s.ply"));
    EXPECT_NE(bytes.find("property int label"), std::string::npos);
    EXPECT_NE(bytes.find("property float uncertainty"), std::string::npos);
    EXPECT_EQ(bytes.find("red"), std::string::npos);
    int files = 0;
    for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir.path())) ++files;
    EXPECT_EQ(files, 1);  // no temporary file left behind
}

}  // namespace
}  // namespace utto::io
