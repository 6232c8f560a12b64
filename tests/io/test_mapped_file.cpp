// Read-only file maps and NPY matrices read in place: the mapped path is taken exactly when the
// file holds aligned little-endian float32, and every path gives ReadNpyMatrix's values.
#include <gtest/gtest.h>

#include <string>

#include "../common/temp_dir.hpp"
#include "utto/core/error.hpp"
#include "utto/io/mapped_file.hpp"
#include "utto/io/npy.hpp"

namespace utto::io {
namespace {

/// A version-1 NPY header for `descr` and `shape`, padded so the data start at `data_at`.
std::string Header(const std::string& descr, size_t data_at, const std::string& shape = "(2, 3)") {
    std::string dict =
        "{'descr': '" + descr + "', 'fortran_order': False, 'shape': " + shape + ", }";
    dict.append(data_at - 10 - dict.size() - 1, ' ');
    dict += '\n';
    std::string h = "\x93NUMPY";
    h += '\x01';
    h += '\0';
    h += static_cast<char>(dict.size() & 0xFF);
    h += static_cast<char>(dict.size() >> 8);
    return h + dict;
}

template <typename T>
std::string Bytes(std::initializer_list<T> values) {
    std::string s;
    for (T v : values) s.append(reinterpret_cast<const char*>(&v), sizeof(T));
    return s;
}

TEST(MappedFile, MapsTheWholeFileAndNamesAMissingOne) {
    testing::TempDir dir;
    testing::WriteBytes(dir.File("a.bin"), "hello");
    const MappedFile a(dir.File("a.bin"));
    ASSERT_EQ(a.size(), 5u);
    EXPECT_EQ(std::string(reinterpret_cast<const char*>(a.data()), a.size()), "hello");
    testing::WriteBytes(dir.File("empty.bin"), "");
    const MappedFile empty(dir.File("empty.bin"));
    EXPECT_EQ(empty.size(), 0u);
    EXPECT_EQ(empty.data(), nullptr);
    try {
        const MappedFile missing(dir.File("missing.bin"));
        FAIL() << "mapped a missing file";
    } catch (const core::FileError& e) {
        EXPECT_NE(std::string(e.what()).find("missing.bin"), std::string::npos) << e.what();
    }
    MappedFile moved = MappedFile(dir.File("a.bin"));
    EXPECT_EQ(moved.size(), 5u);
}

TEST(NpyMatrixView, MapsAlignedFloat32AndConvertsTheRest) {
    testing::TempDir dir;
    core::MatrixXfR m(2, 3);
    m << 1, 2, 3, 4, 5.5f, -6;
    // What utto and numpy write: data at a multiple of 64 bytes: read in place.
    WriteNpy(dir.File("aligned.npy"), m);
    const NpyMatrixView aligned = NpyMatrixView::Open(dir.File("aligned.npy"));
    EXPECT_TRUE(aligned.mapped());
    EXPECT_EQ(Eigen::Map<const core::MatrixXfR>(aligned.data(), 2, 3), m);
    // float32 starting at byte 80 (not a multiple of 32): converted, same values.
    testing::WriteBytes(dir.File("offset.npy"),
                        Header("<f4", 80) + Bytes<float>({1, 2, 3, 4, 5.5f, -6}));
    const NpyMatrixView offset = NpyMatrixView::Open(dir.File("offset.npy"));
    EXPECT_FALSE(offset.mapped());
    EXPECT_EQ(Eigen::Map<const core::MatrixXfR>(offset.data(), 2, 3), m);
    // float64 and big-endian float32: converted.
    testing::WriteBytes(dir.File("f8.npy"),
                        Header("<f8", 128) + Bytes<double>({1, 2, 3, 4, 5.5, -6}));
    const NpyMatrixView f8 = NpyMatrixView::Open(dir.File("f8.npy"));
    EXPECT_FALSE(f8.mapped());
    EXPECT_EQ(Eigen::Map<const core::MatrixXfR>(f8.data(), f8.rows(), f8.cols()), m);
    std::string big;
    for (float v : {1.0f, 2.0f, 3.0f, 4.0f, 5.5f, -6.0f}) {
        const std::string b = Bytes<float>({v});
        big.append(b.rbegin(), b.rend());
    }
    testing::WriteBytes(dir.File("be.npy"), Header(">f4", 128) + big);
    const NpyMatrixView be = NpyMatrixView::Open(dir.File("be.npy"));
    EXPECT_FALSE(be.mapped());
    EXPECT_EQ(Eigen::Map<const core::MatrixXfR>(be.data(), 2, 3), m);
}

TEST(NpyMatrixView, BadFilesAreTheReadersErrors) {
    testing::TempDir dir;
    // truncated: the header promises 6 floats, the file holds 2
    testing::WriteBytes(dir.File("short.npy"), Header("<f4", 128) + Bytes<float>({1, 2}));
    EXPECT_THROW((void)NpyMatrixView::Open(dir.File("short.npy")), core::FileError);
    EXPECT_THROW((void)NpyMatrixView::Open(dir.File("missing.npy")), core::FileError);
    testing::WriteBytes(dir.File("one_d.npy"),
                        Header("<f4", 128, "(3,)") + Bytes<float>({1, 2, 3}));
    EXPECT_THROW((void)NpyMatrixView::Open(dir.File("one_d.npy"), "features"), core::FileError);
}

}  // namespace
}  // namespace utto::io
