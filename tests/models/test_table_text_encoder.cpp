#include <gtest/gtest.h>

#include "../common/temp_dir.hpp"
#include "utto/core/error.hpp"
#include "utto/io/npy.hpp"
#include "utto/models/table_text_encoder.hpp"

namespace utto::models {
namespace {

TEST(TableTextEncoder, SelectsRowsByNameAndNormalises) {
    testing::TempDir dir;
    core::MatrixXfR t(3, 2);
    t << 3, 4, 0, 2, -1, 0;
    io::WriteNpy(dir.File("t.npy"), t);
    testing::WriteBytes(dir.File("names.txt"), "sofa\nChair\ntable\n");
    const auto enc = MakeTextEncoder("table:" + dir.File("t.npy") + "," + dir.File("names.txt"));
    const TextEmbeddings e = enc->Encode({"table", "sofa", "chair"}, {"{}"});
    ASSERT_EQ(e.num_classes, 3);
    ASSERT_EQ(e.num_templates, 1);
    EXPECT_EQ(e.rows.row(0), Eigen::RowVector2f(-1, 0));
    EXPECT_TRUE(e.rows.row(1).isApprox(Eigen::RowVector2f(0.6f, 0.8f)));
    EXPECT_EQ(e.rows.row(2), Eigen::RowVector2f(0, 1));
    EXPECT_TRUE(e.notes.empty());
    const TextEmbeddings with_templates = enc->Encode({"sofa"}, {"a {} in a scene"});
    EXPECT_EQ(with_templates.notes.size(), 1u);  // says the templates were not applied
    try {
        (void)enc->Encode({"sofa", "lamp", "bed"}, {"{}"});
        FAIL();
    } catch (const core::FileError& err) {
        const std::string m = err.what();
        EXPECT_NE(m.find("'lamp', 'bed'"), std::string::npos) << m;
        EXPECT_NE(m.find("names.txt"), std::string::npos) << m;
    }
}

TEST(TableTextEncoder, ThreeDimensionalTablesAndNoNames) {
    testing::TempDir dir;
    std::vector<float> data(2 * 3 * 4);
    for (size_t i = 0; i < data.size(); ++i) data[i] = static_cast<float>(i + 1);
    io::WriteNpy(dir.File("t.npy"), data.data(), {2, 3, 4});
    const TableTextEncoder enc(dir.File("t.npy"), "");
    const TextEmbeddings e = enc.Encode({"a", "b"}, {"{}"});
    EXPECT_EQ(e.num_templates, 3);
    EXPECT_EQ(e.Dim(), 4);
    EXPECT_TRUE(
        e.rows.row(e.Index(1, 2)).isApprox(Eigen::RowVector4f(21, 22, 23, 24).normalized()));
    EXPECT_THROW((void)enc.Encode({"a", "b", "c"}, {"{}"}), core::FileError);
}

TEST(TableTextEncoder, BadTables) {
    testing::TempDir dir;
    core::MatrixXfR t(2, 2);
    t << 1, std::numeric_limits<float>::quiet_NaN(), 1, 1;
    io::WriteNpy(dir.File("nan.npy"), t);
    EXPECT_THROW(TableTextEncoder(dir.File("nan.npy"), ""), core::FileError);
    t << 1, 0, 1, 1;
    io::WriteNpy(dir.File("ok.npy"), t);
    testing::WriteBytes(dir.File("three.txt"), "a\nb\nc\n");
    EXPECT_THROW(TableTextEncoder(dir.File("ok.npy"), dir.File("three.txt")), core::FileError);
    EXPECT_THROW(TableTextEncoder(dir.File("missing.npy"), ""), core::FileError);
    EXPECT_THROW((void)MakeTextEncoder("tables:x.npy"), core::ConfigError);
}

}  // namespace
}  // namespace utto::models
