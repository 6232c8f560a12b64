// The plugin loader (utto/plugin/plugin.hpp) and the boundary it draws: the utto binary does not
// link LibTorch or Open3D, the modules export one symbol each, and a module that is missing, is
// not a shared object or lacks its entry point is a FileError that says what to do.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include "../common/temp_dir.hpp"
#include "utto/core/error.hpp"
#include "utto/plugin/plugin.hpp"

namespace {

using utto::plugin::Module;

std::string Output(const std::string& cmd) {
    std::string out;
    std::unique_ptr<FILE, int (*)(FILE*)> pipe(popen((cmd + " 2>&1").c_str(), "r"), pclose);
    if (!pipe) return out;
    std::array<char, 4096> buf{};
    while (fgets(buf.data(), static_cast<int>(buf.size()), pipe.get()) != nullptr)
        out += buf.data();
    return out;
}

/// The message of the FileError that Entry(module) throws ("" when it throws none).
std::string EntryError(const Module& module) {
    try {
        (void)utto::plugin::Entry(module);
    } catch (const utto::core::FileError& e) {
        return e.what();
    }
    return "";
}

class PluginDir : public ::testing::Test {
  protected:
    void SetUp() override { ::setenv("UTTO_PLUGIN_DIR", dir_.path().c_str(), 1); }
    void TearDown() override { ::unsetenv("UTTO_PLUGIN_DIR"); }
    utto::testing::TempDir dir_;
};

TEST_F(PluginDir, TheVariableAloneIsSearchedWhenSet) {
    ASSERT_EQ(utto::plugin::SearchPath().size(), 1U);
    EXPECT_EQ(utto::plugin::SearchPath()[0], dir_.path().string());
}

TEST_F(PluginDir, AMissingModuleNamesItsFileTheFoldersAndWhatToDo) {
    const std::string e = EntryError({"utto_nothing", "utto_nothing_v1", "the nothing adapter"});
    EXPECT_NE(e.find("libutto_nothing.so"), std::string::npos) << e;
    EXPECT_NE(e.find(dir_.path().string()), std::string::npos) << e;
    EXPECT_NE(e.find("the nothing adapter"), std::string::npos) << e;
    EXPECT_NE(e.find("--target utto_nothing"), std::string::npos) << e;
    EXPECT_NE(e.find("UTTO_PLUGIN_DIR"), std::string::npos) << e;
}

TEST_F(PluginDir, AFileThatIsNoSharedObjectIsRefusedWithTheLoadersReason) {
    utto::testing::WriteBytes(dir_.File("libutto_junk.so"), "not an ELF file\n");
    const std::string e = EntryError({"utto_junk", "utto_junk_v1", "junk"});
    EXPECT_NE(e.find(dir_.File("libutto_junk.so")), std::string::npos) << e;
    EXPECT_NE(e.find("cannot be loaded"), std::string::npos) << e;
}

TEST_F(PluginDir, AModuleWithoutTheEntryPointIsRefused) {
    // A real module under another name: the Open3D plugin has no "utto_torch_plugin_v1".
    const std::string from = std::string(UTTO_PLUGIN_BUILD_DIR) + "/libutto_open3d.so";
    ASSERT_EQ(std::system(("cp " + from + " " + dir_.File("libutto_other.so")).c_str()), 0);
    const std::string e = EntryError({"utto_other", "utto_torch_plugin_v1", "other"});
    EXPECT_NE(e.find("no entry point utto_torch_plugin_v1"), std::string::npos) << e;
}

TEST_F(PluginDir, ACommandThatNeedsAMissingModuleExits2NamingIt) {
    utto::testing::WriteBytes(dir_.File("scene.ply"),
                              "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"
                              "property float y\nproperty float z\nend_header\n0 0 0\n1 0 0\n"
                              "0 1 0\n");
    const std::string out =
        Output(std::string(UTTO_BINARY) + " segment --scene " + dir_.File("scene.ply") +
               " --classes chair,table --backbone torchscript:" + dir_.File("model.pt") +
               " --out " + dir_.File("seg") + "; echo exit=$?");
    EXPECT_NE(out.find("libutto_torch.so"), std::string::npos) << out;
    EXPECT_NE(out.find("UTTO_PLUGIN_DIR"), std::string::npos) << out;
    EXPECT_NE(out.find("exit=2"), std::string::npos) << out;
    EXPECT_FALSE(std::filesystem::exists(dir_.File("seg")));
}

TEST(Plugin, EntryIsFoundOnceAndCached) {
    const Module open3d{"utto_open3d", "utto_open3d_plugin_v1", "Open3D"};
    void* first = utto::plugin::Entry(open3d);
    ASSERT_NE(first, nullptr);
    EXPECT_EQ(utto::plugin::Entry(open3d), first);
}

TEST(Plugin, TheToolLinksNeitherLibTorchNorOpen3DNorTesseract) {
    const std::string needed = Output("readelf -d " + std::string(UTTO_BINARY));
    ASSERT_NE(needed.find("NEEDED"), std::string::npos) << needed;
    for (const char* lib :
         {"libtorch", "libc10", "libOpen3D", "libgomp", "libtesseract", "liblept"})
        EXPECT_EQ(needed.find(lib), std::string::npos) << lib << " is linked:\n" << needed;
}

TEST(Plugin, EachModuleExportsOneSymbol) {
    for (const std::string name : {"utto_torch", "utto_open3d", "utto_tesseract"}) {
        const std::string path = std::string(UTTO_PLUGIN_BUILD_DIR) + "/lib" + name + ".so";
        const std::string symbols = Output("nm -D --defined-only " + path);
        int defined = 0;
        for (size_t at = 0; (at = symbols.find('\n', at)) != std::string::npos; ++at) ++defined;
        EXPECT_EQ(defined, 1) << path << ":\n" << symbols;
        EXPECT_NE(symbols.find(name + "_plugin_v1"), std::string::npos) << symbols;
    }
}

}  // namespace
