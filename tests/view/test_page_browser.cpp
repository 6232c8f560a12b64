// The page in headless Chromium (Debian's `chromium`): a screenshot is not blank, uncertainty
// colouring changes the pixels, the legend lists exactly the classes present, goals are drawn and
// tagged. Skips when Chromium or the embedded three.js is absent.
#include <gtest/gtest.h>
#include <png.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <functional>
#include <memory>

#include "fixture.hpp"
#include "utto/view/page.hpp"

namespace utto::view {
namespace {

std::string Chromium() {
    const char* env = std::getenv("UTTO_CHROMIUM");
    const std::string path = env != nullptr ? env : "/usr/bin/chromium";
    return std::filesystem::exists(path) ? path : std::string();
}

/// Runs headless Chromium on file://page#hash with `action` (--screenshot=FILE or --dump-dom), in a
/// fresh profile with its own HOME and XDG folders (nothing shared with another Chromium, such as
/// ~/.pki or a crash database; TMPDIR stays, as its lock socket's path must be short), and tries
/// again, at most three times, when a run exits non-zero or `finished` (what a complete run leaves)
/// does not hold. Each failed try is reported with its exit code and the end of Chromium's log.
int RunChromium(const testing::TempDir& dir, const std::string& page, const std::string& hash,
                const std::string& action, const std::string& stdout_file,
                const std::function<bool()>& finished) {
    static int runs = 0;
    int code = -1;
    for (int attempt = 1; attempt <= 3; ++attempt) {
        const std::string home = dir.File("chromium-" + std::to_string(++runs));
        std::filesystem::create_directories(home);
        const std::string cmd =
            "HOME=" + home + " XDG_CONFIG_HOME=" + home + "/config XDG_CACHE_HOME=" + home +
            "/cache timeout 120 " + Chromium() +
            " --headless --no-sandbox --disable-gpu --enable-unsafe-swiftshader --disable-quic"
            " --no-first-run --disable-background-networking --disable-component-update"
            " --disable-sync --disable-breakpad --disable-dev-shm-usage --user-data-dir=" +
            home + "/profile --window-size=800,600 --hide-scrollbars " + action + " 'file://" +
            page + "#" + hash + "' > " + stdout_file + " 2> " + dir.File("chromium.log");
        const int status = std::system(cmd.c_str());
        code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
        if (code == 0 && finished()) return 0;
        const std::string log = testing::ReadBytes(dir.File("chromium.log"));
        std::fprintf(stderr, "chromium try %d of 3 (%s): exit %d%s; log ends:\n%s\n", attempt,
                     action.c_str(), code, code == 0 ? ", output incomplete" : "",
                     log.substr(log.size() > 2000 ? log.size() - 2000 : 0).c_str());
    }
    return code;
}

struct Image {
    int width = 0, height = 0;
    std::vector<uint8_t> rgba;
    [[nodiscard]] const uint8_t* At(int x, int y) const {
        return &rgba[(static_cast<size_t>(y) * width + x) * 4];
    }
};

Image ReadPng(const std::string& path) {
    png_image image{};
    image.version = PNG_IMAGE_VERSION;
    Image out;
    if (png_image_begin_read_from_file(&image, path.c_str()) == 0) return out;
    image.format = PNG_FORMAT_RGBA;
    out.width = static_cast<int>(image.width);
    out.height = static_cast<int>(image.height);
    out.rgba.resize(PNG_IMAGE_SIZE(image));
    if (png_image_finish_read(&image, nullptr, out.rgba.data(), 0, nullptr) == 0) out.rgba.clear();
    return out;
}

Image Screenshot(const testing::TempDir& dir, const std::string& page, const std::string& hash) {
    const std::string png = dir.File("shot-" + hash.substr(hash.find('=') + 1) + ".png");
    std::filesystem::remove(png);  // a page's shot must not stand in for another's
    EXPECT_EQ(RunChromium(dir, page, hash, "--screenshot=" + png, dir.File("shot.out"),
                          [&] { return std::filesystem::exists(png); }),
              0)
        << testing::ReadBytes(dir.File("chromium.log"));
    return ReadPng(png);
}

std::string DumpDom(const testing::TempDir& dir, const std::string& page, const std::string& hash) {
    const std::string out = dir.File("dom.html");
    EXPECT_EQ(
        RunChromium(
            dir, page, hash, "--dump-dom", out,
            [&] { return testing::ReadBytes(out).find("data-ready=\"1\"") != std::string::npos; }),
        0);
    return testing::ReadBytes(out);
}

/// Share of pixels (in the middle, away from the panels) that differ from the page background.
double DrawnShare(const Image& im) {
    int64_t drawn = 0, total = 0;
    for (int y = im.height / 4; y < im.height * 3 / 4; ++y) {
        for (int x = im.width / 4; x < im.width * 3 / 4; ++x) {
            const uint8_t* p = im.At(x, y);
            drawn +=
                std::abs(p[0] - 0x1d) + std::abs(p[1] - 0x20) + std::abs(p[2] - 0x26) > 24 ? 1 : 0;
            ++total;
        }
    }
    return static_cast<double>(drawn) / static_cast<double>(total);
}

double DifferentShare(const Image& a, const Image& b) {
    int64_t diff = 0;
    for (size_t i = 0; i + 3 < a.rgba.size(); i += 4) {
        diff += std::abs(a.rgba[i] - b.rgba[i]) + std::abs(a.rgba[i + 1] - b.rgba[i + 1]) +
                    std::abs(a.rgba[i + 2] - b.rgba[i + 2]) >
                30;
    }
    return static_cast<double>(diff) / static_cast<double>(a.rgba.size() / 4);
}

/// The text between id="legend" and the next panel.
std::string LegendOf(const std::string& dom) {
    const size_t a = dom.find("id=\"legend\"");
    const size_t b = dom.find("id=\"info\"", a);
    return a == std::string::npos ? std::string() : dom.substr(a, b - a);
}

#define UTTO_REQUIRE_BROWSER()                                                      \
    if (Chromium().empty())                                                         \
        GTEST_SKIP() << "Chromium not found (/usr/bin/chromium or UTTO_CHROMIUM); " \
                        "scripts/install-deps.sh installs it";                      \
    if (!PageLibraryAvailable())                                                    \
    GTEST_SKIP() << "three.js not embedded: run scripts/install-deps.sh and configure again"

TEST(PageBrowser, SegmentedScene) {
    UTTO_REQUIRE_BROWSER();
    testing::TempDir dir;
    const auto fx = testing::MakeSegmentedRun(dir);
    ViewConfig cfg;
    cfg.runs = {fx.run_dir};
    cfg.out = dir.File("view.html");
    const ViewSummary s = WriteViewPage(cfg);
    EXPECT_EQ(s.present, fx.present);

    const Image label = Screenshot(dir, cfg.out, "colour=label");
    const Image uncertainty = Screenshot(dir, cfg.out, "colour=uncertainty");
    ASSERT_EQ(label.width, 800);
    ASSERT_EQ(uncertainty.rgba.size(), label.rgba.size());
    EXPECT_GT(DrawnShare(label), 0.3) << "the mesh should fill much of the middle of the view";
    EXPECT_GT(DifferentShare(label, uncertainty), 0.1)
        << "switching to uncertainty should recolour the mesh";

    const std::string dom = DumpDom(dir, cfg.out, "colour=label");
    EXPECT_NE(dom.find("data-ready=\"1\""), std::string::npos) << "the page script did not finish";
    const std::string legend = LegendOf(dom);
    for (const auto& name : fx.present)
        EXPECT_NE(legend.find(">" + name + "<"), std::string::npos)
            << name << " missing from the legend";
    for (const auto& name : fx.absent)
        EXPECT_EQ(legend.find(">" + name + "<"), std::string::npos) << name << " is not present";
    EXPECT_NE(dom.find("<title>utto view: segment [label] legend: "), std::string::npos);

    // A picked vertex shows its class and top 3 (vertex 0 lies in the first band: floor).
    const std::string picked = DumpDom(dir, cfg.out, "colour=correct&pick=0");
    EXPECT_NE(picked.find("id=\"info-class\">floor<"), std::string::npos);
    EXPECT_NE(picked.find("top 3: floor 60.0%"), std::string::npos);
    EXPECT_NE(picked.find("data-colouring=\"correct\""), std::string::npos);
    EXPECT_NE(LegendOf(picked).find(">wrong<"), std::string::npos);
}

TEST(PageBrowser, GoalsAreDrawnAndTagged) {
    UTTO_REQUIRE_BROWSER();
    testing::TempDir dir;
    const auto fx = testing::MakeSegmentedRun(dir);
    const std::string ground = testing::MakeGroundRun(dir, fx.gt_path);
    ViewConfig with, without;
    with.runs = {fx.run_dir, ground};
    with.out = dir.File("goals.html");
    without.runs = {fx.run_dir};
    without.out = dir.File("plain.html");
    EXPECT_EQ(WriteViewPage(with).goals, 2);
    WriteViewPage(without);
    const Image a = Screenshot(dir, with.out, "colour=label");
    const Image b = Screenshot(dir, without.out, "colour=label");
    EXPECT_GT(DrawnShare(a), 0.3);
    // Arrows in the goal colour (reachable: 255,194,61) appear only on the page with goals.
    auto arrow_pixels = [](const Image& im) {
        int64_t k = 0;
        for (int y = 0; y < im.height; ++y)
            for (int x = 0; x < im.width; ++x) {
                const uint8_t* p = im.At(x, y);
                k += p[0] > 200 && p[1] > 150 && p[1] < 230 && p[2] < 110 ? 1 : 0;
            }
        return k;
    };
    EXPECT_GT(arrow_pixels(a), 30);
    EXPECT_GT(DifferentShare(a, b), 0.001);
    const std::string dom = DumpDom(dir, with.out, "colour=label");
    EXPECT_NE(dom.find(">couch #1<"), std::string::npos);
    EXPECT_NE(dom.find(">couch #2 (unreachable)<"), std::string::npos);
    EXPECT_NE(dom.find("couch → sofa (cosine 0.83): 2 candidates"), std::string::npos);
    EXPECT_NE(dom.find("best cosine 0.21 &lt; --min-similarity 0.5"), std::string::npos);
    for (const auto& name : fx.present)
        EXPECT_NE(LegendOf(dom).find(">" + name + "<"), std::string::npos) << name;
}

}  // namespace
}  // namespace utto::view
