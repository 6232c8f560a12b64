// utto privacy: the colour recogniser on hand cases, the audit on a short text-bearing scan (the
// colour frames read, the depth not), bad input that writes nothing, and audit frames that no
// other command reads (poisoned, the reconstruction and segmentation stay byte for byte).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "../common/temp_dir.hpp"
#include "utto/core/error.hpp"
#include "utto/io/provenance.hpp"
#include "utto/pipelines/privacy.hpp"
#include "utto/pipelines/reconstruct.hpp"
#include "utto/pipelines/segment.hpp"
#include "utto/pipelines/synth.hpp"
#include "utto/render/top_view.hpp"

namespace {

namespace fs = std::filesystem;
using namespace utto;

std::vector<uint8_t> Solid(uint8_t r, uint8_t g, uint8_t b, int n = 50) {
    std::vector<uint8_t> v;
    for (int i = 0; i < n; ++i) v.insert(v.end(), {r, g, b});
    return v;
}

TEST(DominantColour, NamesShadedPaletteColours) {
    EXPECT_EQ(pipelines::DominantColourName(Solid(238, 238, 232)), "white");
    EXPECT_EQ(pipelines::DominantColourName(Solid(20, 20, 22)), "black");
    EXPECT_EQ(pipelines::DominantColourName(Solid(120, 120, 120)), "grey");
    // A shade darkens a colour without changing its name (the audit frames are shaded).
    for (const double shade : {1.0, 0.6}) {
        auto s = [&](int v) { return static_cast<uint8_t>(v * shade); };
        EXPECT_EQ(pipelines::DominantColourName(Solid(s(196), s(32), s(36))), "red");
        EXPECT_EQ(pipelines::DominantColourName(Solid(s(238), s(132), s(28))), "orange");
        EXPECT_EQ(pipelines::DominantColourName(Solid(s(236), s(204), s(44))), "yellow");
        EXPECT_EQ(pipelines::DominantColourName(Solid(s(34), s(130), s(58))), "green");
        EXPECT_EQ(pipelines::DominantColourName(Solid(s(34), s(62), s(170))), "blue");
        EXPECT_EQ(pipelines::DominantColourName(Solid(s(112), s(48), s(140))), "purple");
    }
    // The median: a minority of print does not change the answer.
    std::vector<uint8_t> mixed = Solid(34, 62, 170, 80);
    const std::vector<uint8_t> ink = Solid(248, 248, 246, 20);
    mixed.insert(mixed.end(), ink.begin(), ink.end());
    EXPECT_EQ(pipelines::DominantColourName(mixed), "blue");
}

pipelines::SynthConfig TextScene(const std::string& out, uint64_t seed, int frames, int w, int h) {
    pipelines::SynthConfig c;
    c.out_dir = out;
    c.first_seed = seed;
    c.trajectory.frames = frames;
    c.camera = render::PinholeIntrinsics{}.Resized(w, h);
    c.room.text_items = 5;
    c.audit_rgb = true;
    return c;
}

TEST(Privacy, ColourFramesReadAndDepthDoesNot) {
    utto::testing::TempDir tmp;
    // Seed 2's scan starts facing a door plate and a poster.
    pipelines::RunSynth(TextScene(tmp.File("scenes"), 2, 12, 640, 480));
    pipelines::PrivacyConfig c;
    c.scene_dir = tmp.File("scenes/synth_000002");
    c.out_dir = tmp.File("audit");
    c.views = 2;
    const pipelines::PrivacySummary s = pipelines::RunPrivacy(c);
    EXPECT_EQ(s.items, 5);
    ASSERT_GE(s.seen_items, 2);
    std::map<std::string, pipelines::PrivacyModality> m;
    for (const auto& x : s.modalities) m[x.name] = x;
    ASSERT_EQ(m.size(), 4U);
    EXPECT_GE(m["rgb"].exact, 1) << s.table_markdown;
    EXPECT_GT(m["rgb"].char_similarity, 0.1);
    for (const char* name : {"depth", "mesh", "phi"}) {
        EXPECT_EQ(m[name].exact, 0) << name;
        EXPECT_EQ(m[name].strings, m["rgb"].strings);
    }
    EXPECT_GE(m["rgb"].attribute_macro_accuracy, 0.5);
    for (const char* f : {"privacy.json", "table.md", "run.json"})
        EXPECT_TRUE(fs::exists(tmp.path() / "audit" / f)) << f;
    const auto doc = io::ReadJson(tmp.File("audit/privacy.json"));
    EXPECT_EQ(doc["modalities"]["rgb"]["exact"], m["rgb"].exact);
    ASSERT_FALSE(doc["crops"].empty());
    for (const auto& crop : doc["crops"]) {
        const std::string file = crop["file"].get<std::string>();
        EXPECT_TRUE(fs::exists(tmp.path() / "audit" / file)) << file;
    }
}

void Poison(const fs::path& dir) {
    std::mt19937 rng(7);
    for (const auto& e : fs::directory_iterator(dir)) {
        std::ofstream f(e.path(), std::ios::binary | std::ios::trunc);
        for (int i = 0; i < 4096; ++i) f.put(static_cast<char>(rng()));
    }
}

std::string Bytes(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    return {std::istreambuf_iterator<char>(f), std::istreambuf_iterator<char>()};
}

TEST(Privacy, BadInputWritesNothing) {
    utto::testing::TempDir tmp;
    pipelines::SynthConfig plain = TextScene(tmp.File("plain"), 3, 2, 160, 120);
    plain.room.text_items = 0;
    pipelines::RunSynth(plain);
    pipelines::PrivacyConfig c;
    c.scene_dir = tmp.File("plain/synth_000003");
    c.out_dir = tmp.File("out");
    try {
        pipelines::RunPrivacy(c);
        FAIL() << "a scene without text items is an error";
    } catch (const core::FileError& e) {
        EXPECT_NE(std::string(e.what()).find("text_items"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("scene.json"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(c.out_dir));
    c.scene_dir = tmp.File("nowhere");
    EXPECT_THROW(pipelines::RunPrivacy(c), core::FileError);
    // An unreadable audit frame and an unknown engine.
    pipelines::RunSynth(TextScene(tmp.File("text"), 2, 12, 640, 480));
    c.scene_dir = tmp.File("text/synth_000002");
    c.engine = "nosuch";
    EXPECT_THROW(pipelines::RunPrivacy(c), core::ConfigError);
    c.engine = "tesseract";
    // An OCR command that writes bad JSON, an attribute command that writes nothing.
    c.engine = "cmd:sh -c 'echo nonsense > {out}'";
    EXPECT_THROW(pipelines::RunPrivacy(c), core::Error);
    EXPECT_FALSE(fs::exists(c.out_dir));
    c.engine = "tesseract";
    c.attributes = "cmd:true {in} {out}";
    EXPECT_THROW(pipelines::RunPrivacy(c), core::Error);
    EXPECT_FALSE(fs::exists(c.out_dir));
    c.attributes = "cmd:nothing-to-substitute";
    EXPECT_THROW(pipelines::RunPrivacy(c), core::ConfigError);
    // A recogniser command answers every item's colour.
    c.attributes = R"(cmd:printf '{"colour": "red"}' > {out} # {in})";
    c.views = 1;
    pipelines::RunPrivacy(c);
    const auto doc = io::ReadJson(c.out_dir + "/privacy.json");
    ASSERT_FALSE(doc["per_item"].empty());
    for (const auto& item : doc["per_item"])
        for (const auto& [name, m] : item["modalities"].items())
            EXPECT_EQ(m["colour_answer"], "red") << name;
    fs::remove_all(c.out_dir);
    c.attributes = "builtin";
    Poison(tmp.path() / "text/synth_000002/audit_rgb");
    try {
        pipelines::RunPrivacy(c);
        FAIL() << "a poisoned audit frame is an error for the audit";
    } catch (const core::FileError& e) {
        EXPECT_NE(std::string(e.what()).find("audit_rgb"), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(c.out_dir));
}

TEST(Privacy, PoisonedAuditFramesChangeNoOtherOutput) {
    utto::testing::TempDir tmp;
    pipelines::RunSynth(TextScene(tmp.File("scenes"), 4, 30, 160, 120));
    const std::string scene = tmp.File("scenes/synth_000004");
    auto reconstruct_and_segment = [&](const std::string& tag) {
        pipelines::ReconstructConfig r;
        r.input = scene;
        r.out = tmp.File("recon_" + tag);
        pipelines::RunReconstruct(r);
        pipelines::SegmentConfig s;
        s.scene = tmp.File("recon_" + tag + "/mesh.ply");
        s.out_dir = tmp.File("seg_" + tag);
        pipelines::RunSegment(s);
    };
    reconstruct_and_segment("clean");
    // The audit of that scan with its reconstruction and segmentation: the segment modality is
    // there and, flat print, reads nothing.
    pipelines::PrivacyConfig pc;
    pc.scene_dir = scene;
    pc.recon_dir = tmp.File("recon_clean");
    pc.segment_dir = tmp.File("seg_clean");
    pc.out_dir = tmp.File("audit");
    pc.views = 1;
    const pipelines::PrivacySummary audit = pipelines::RunPrivacy(pc);
    bool has_segment = false;
    for (const auto& m : audit.modalities) {
        if (m.name != "rgb") {
            EXPECT_EQ(m.exact, 0) << m.name;
        }
        has_segment |= m.name == "segment";
    }
    EXPECT_TRUE(has_segment);
    EXPECT_EQ(audit.modalities.size(), 5U);
    Poison(fs::path(scene) / "audit_rgb");
    reconstruct_and_segment("poisoned");
    for (const char* f : {"recon_%/mesh.ply", "recon_%/trajectory.txt", "seg_%/labels.ply",
                          "seg_%/probs.npy", "seg_%/unary.npy"}) {
        std::string a = f, b = f;
        a.replace(a.find('%'), 1, "clean");
        b.replace(b.find('%'), 1, "poisoned");
        ASSERT_TRUE(fs::exists(tmp.File(a))) << a;
        EXPECT_EQ(Bytes(tmp.File(a)), Bytes(tmp.File(b))) << f;
    }
}

TEST(ReliefSweep, CellsFollowTheGridAndReliefShowsInTheResidual) {
    utto::testing::TempDir tmp;
    pipelines::ReliefSweepConfig c;
    c.glyphs_cm = {5, 10};
    c.reliefs_mm = {0, 20};
    c.distances_m = {0.5, 1.0};
    c.out_dir = tmp.File("sweep");
    const pipelines::ReliefSweepSummary s = pipelines::RunReliefSweep(c);
    ASSERT_EQ(s.cells.size(), 8U);
    for (const auto& cell : s.cells) {
        EXPECT_NEAR(cell.glyph_px, cell.glyph_m * 577.6 / cell.distance_m, 1e-9);
        EXPECT_EQ(cell.strings, 2);
        // Two 5-character lines of 10 cm capitals are wider than the view from 0.5 m.
        EXPECT_EQ(cell.in_view, !(cell.glyph_m == 0.1 && cell.distance_m == 0.5));
        if (cell.relief_m == 0.0) {
            EXPECT_EQ(cell.exact, 0) << "a flat plate carries no text";
        }
    }
    for (const char* f : {"table.md", "sweep.json", "sweep_1m.png", "run.json"})
        EXPECT_TRUE(fs::exists(tmp.path() / "sweep" / f)) << f;
    // The plane residual of 5 cm capitals at 1 m: dark strokes where the ink stands 20 mm out; on
    // the flat plate only the darkest noise (the stretch maps its lowest 2% to black).
    auto dark_share = [&](const std::string& name) {
        const render::Rgb8Image im = render::ReadRgbPng(tmp.File("sweep/crops/" + name));
        int64_t dark = 0;
        for (size_t i = 0; i < im.rgb.size(); i += 3) dark += im.rgb[i] < 60 ? 1 : 0;
        return static_cast<double>(dark) / static_cast<double>(im.rgb.size() / 3);
    };
    const double relief = dark_share("g5cm_r20mm_d1m_depth-residual.png");
    const double flat = dark_share("g5cm_r0mm_d1m_depth-residual.png");
    EXPECT_GT(relief, 3.0 * flat) << relief << " vs " << flat;
    c.reliefs_mm = {-1.0};
    EXPECT_THROW(pipelines::RunReliefSweep(c), core::ConfigError);
}

}  // namespace
