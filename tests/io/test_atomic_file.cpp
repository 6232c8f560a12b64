#include <gtest/gtest.h>
#include <zlib.h>

#include "../common/temp_dir.hpp"
#include "utto/io/atomic_file.hpp"
#include "utto/io/provenance.hpp"

namespace utto::io {
namespace {
namespace fs = std::filesystem;

TEST(AtomicFile, FailedWriteLeavesNothing) {
    testing::TempDir dir;
    EXPECT_THROW(WriteFileAtomic(dir.File("x.txt"),
                                 [](std::ostream& o) {
                                     o << "half";
                                     throw std::runtime_error("boom");
                                 }),
                 std::runtime_error);
    EXPECT_TRUE(fs::is_empty(dir.path()));
}

TEST(AtomicFile, StagedDirCommitsOrVanishes) {
    testing::TempDir dir;
    const fs::path out = dir.path() / "out";
    {
        StagedOutputDir staged(out);
        WriteTextAtomic(staged.Path("a.txt"), "a");
    }  // never committed
    EXPECT_FALSE(fs::exists(out));
    EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 0);
    {
        StagedOutputDir staged(out);
        WriteTextAtomic(staged.Path("a.txt"), "a");
        WriteTextAtomic(staged.Path("sub/b.txt"), "b");
        staged.Commit();
    }
    EXPECT_EQ(testing::ReadBytes((out / "a.txt").string()), "a");
    EXPECT_EQ(testing::ReadBytes((out / "sub/b.txt").string()), "b");
    {  // an existing folder keeps its other files and receives the new ones
        StagedOutputDir staged(out);
        WriteTextAtomic(staged.Path("c.txt"), "c");
        staged.Commit();
    }
    EXPECT_TRUE(fs::exists(out / "a.txt"));
    EXPECT_TRUE(fs::exists(out / "c.txt"));
    EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 1);
}

TEST(Provenance, Crc32MatchesZlibOnTheWholeFile) {
    testing::TempDir dir;
    std::string data(40u << 20, '\0');  // spans several parallel chunks
    for (size_t i = 0; i < data.size(); ++i) data[i] = static_cast<char>((i * 2654435761u) >> 13);
    testing::WriteBytes(dir.File("f.bin"), data);
    const uLong expected = crc32_z(0, reinterpret_cast<const Bytef*>(data.data()), data.size());
    char hex[9];
    std::snprintf(hex, sizeof(hex), "%08lx", static_cast<unsigned long>(expected));
    EXPECT_EQ(FileCrc32(dir.File("f.bin")), hex);
    testing::WriteBytes(dir.File("g.bin"), "123456789");
    EXPECT_EQ(FileCrc32(dir.File("g.bin")), "cbf43926");  // the CRC-32 check value
}

}  // namespace
}  // namespace utto::io
