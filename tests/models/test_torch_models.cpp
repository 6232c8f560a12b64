#include <gtest/gtest.h>

#include <filesystem>
#include <memory>

#include "../common/data_dir.hpp"
#include "../common/temp_dir.hpp"
#include "python_helper.hpp"
#include "utto/core/error.hpp"
#include "utto/core/random.hpp"
#include "utto/models/clip_tokenizer.hpp"
#include "utto/models/prompt_templates.hpp"
#include "utto/models/torch_models.hpp"

namespace utto::models {
namespace {

// Tiny real TorchScript modules, scripted by Debian's python3-torch during the test.
constexpr const char* kMakeModels = R"PY(
import sys, torch
d = sys.argv[1]

class Backbone(torch.nn.Module):
    def __init__(self):
        super().__init__()
        self.lin = torch.nn.Linear(6, 4)
        with torch.no_grad():
            self.lin.weight.copy_(torch.arange(24, dtype=torch.float32).reshape(4, 6) / 10)
            self.lin.bias.copy_(torch.tensor([0.5, -0.5, 1.0, 0.0]))
    def forward(self, positions: torch.Tensor, normals: torch.Tensor) -> torch.Tensor:
        return self.lin(torch.cat([positions, normals], dim=1))

class ShortBackbone(torch.nn.Module):
    def forward(self, positions: torch.Tensor, normals: torch.Tensor) -> torch.Tensor:
        return positions[1:]

class NanBackbone(torch.nn.Module):
    def forward(self, positions: torch.Tensor, normals: torch.Tensor) -> torch.Tensor:
        return positions / 0.0 * 0.0

class IntBackbone(torch.nn.Module):
    def forward(self, positions: torch.Tensor, normals: torch.Tensor) -> torch.Tensor:
        return positions.long()

class Clip(torch.nn.Module):
    # Like CLIP's encode_text it reads token ids [N, 77]; it returns the first 8 ids as floats
    # so the test can check exactly what the tokenizer fed it.
    @torch.jit.export
    def encode_text(self, text: torch.Tensor) -> torch.Tensor:
        assert text.dtype == torch.int64 and text.shape[1] == 77
        return text[:, :8].float()
    def forward(self, text: torch.Tensor) -> torch.Tensor:
        return self.encode_text(text)

class FeatureMap(torch.nn.Module):
    # [1, 3, H, W] -> [1, 3, H/14, W/14]: the mean of each 14 x 14 patch
    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return torch.nn.functional.avg_pool2d(x, 14)

class Tokens(torch.nn.Module):
    # DINOv2-style [1, 1 + h*w, e] with a CLS token first; e = 3 patch means + 1 constant
    def forward(self, x: torch.Tensor) -> torch.Tensor:
        f = torch.nn.functional.avg_pool2d(x, 14).flatten(2).transpose(1, 2)
        f = torch.cat([f, torch.ones(1, f.shape[1], 1)], dim=2)
        cls = torch.full((1, 1, 4), 99.0)
        return torch.cat([cls, f], dim=1)

class BadTokens(torch.nn.Module):
    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return torch.zeros(1, 11, 5)  # no grid of a 56 x 84 image

class CudaHalfClip(torch.nn.Module):
    # Traced in float32, then edited into what OpenAI's archives hold: a float16 cast, a CUDA
    # device constant and float16 weights. It cannot run on a CPU unless patched.
    def __init__(self):
        super().__init__()
        self.w = torch.nn.Parameter(torch.eye(8))
    def encode_text(self, text):
        x = text[:, :8].to(torch.float32)
        z = torch.zeros(x.shape[0], 8, device=text.device, dtype=torch.float32)
        return x @ self.w + z
    def forward(self, text):
        return self.encode_text(text)

tokens = torch.zeros(2, 77, dtype=torch.long)
t = torch.jit.trace_module(CudaHalfClip(), {"encode_text": tokens, "forward": tokens}, check_trace=False)
for meth in [t.encode_text, t.forward]:
    for n in meth.graph.findAllNodes("prim::Constant"):
        if n.output().type().kind() == "DeviceObjType":
            n.s_("value", "cuda")
    for n in meth.graph.findAllNodes("aten::to"):
        for i in list(n.inputs())[1:3]:
            p = i.node()
            if p.kind() == "prim::Constant" and i.type().kind() == "IntType" and p.i("value") == 6:
                p.i_("value", 5)
t.half()
t.save(d + "/cudahalf.pt")
try:
    torch.jit.load(d + "/cudahalf.pt").encode_text(tokens)
    sys.exit("the CUDA/half module unexpectedly runs on the CPU unpatched")
except RuntimeError:
    pass

for name, m in [("backbone", Backbone()), ("short", ShortBackbone()), ("nan", NanBackbone()),
                ("int", IntBackbone()), ("clip", Clip()), ("fmap", FeatureMap()),
                ("tokens", Tokens()), ("badtokens", BadTokens())]:
    torch.jit.script(m).save(d + "/" + name + ".pt")
)PY";

// CTest runs each test in its own process, so the scripted models are made once per build into
// a folder keyed by the script's hash (made in a temporary folder, then renamed into place).
class TorchModels : public ::testing::Test {
  protected:
    static void SetUpTestSuite() {
        const std::string key = std::to_string(core::Fnv1a64(kMakeModels));
        models_ = std::filesystem::path(UTTO_TEST_CACHE_DIR) / ("torch_models_" + key);
        if (std::filesystem::exists(models_ / "done")) return;
        testing::TempDir scratch;
        ASSERT_EQ(
            testing::RunPython(scratch, "make_models.py", kMakeModels, scratch.path().string()), 0);
        testing::WriteBytes(scratch.File("done"), "");
        std::error_code ec;
        std::filesystem::rename(scratch.path(), models_, ec);  // fails harmlessly if another won
        ASSERT_TRUE(std::filesystem::exists(models_ / "done")) << ec.message();
    }
    static std::string Model(const std::string& name) {
        return (models_ / (name + ".pt")).string();
    }
    static std::string Vocab() { return testing::DataDir() + "/clip/bpe_simple_vocab_16e6.txt.gz"; }

    static std::filesystem::path models_;
};
std::filesystem::path TorchModels::models_;

core::Points3f Grid(int n, float scale) {
    core::Points3f p(n, 3);
    for (int i = 0; i < n; ++i)
        p.row(i) << scale * static_cast<float>(i), 1.0f - static_cast<float>(i % 7), 0.25f;
    return p;
}

TEST_F(TorchModels, BackboneComputesForwardOfPositionsAndNormals) {
    const auto backbone = MakeBackbone("torchscript:" + Model("backbone"), {});
    const core::Points3f p = Grid(40, 0.1f), n = Grid(40, -0.3f);
    const core::MatrixXfR e = backbone->Embed(p, n);
    ASSERT_EQ(e.rows(), 40);
    ASSERT_EQ(e.cols(), 4);
    Eigen::Matrix<float, 4, 6> w;
    for (int k = 0; k < 24; ++k) w(k / 6, k % 6) = static_cast<float>(k) / 10.0f;
    const Eigen::Vector4f b(0.5f, -0.5f, 1.0f, 0.0f);
    for (int v = 0; v < 40; ++v) {
        Eigen::Matrix<float, 6, 1> x;
        x << p.row(v).transpose(), n.row(v).transpose();
        EXPECT_TRUE(e.row(v).transpose().isApprox(w * x + b, 1e-5f)) << v;
    }
}

TEST_F(TorchModels, BackboneOutputIsValidated) {
    const core::Points3f p = Grid(10, 0.1f);
    auto error_of = [&](const std::string& name) -> std::string {
        try {
            (void)MakeTorchScriptBackbone(Model(name), 1)->Embed(p, p);
        } catch (const core::Error& e) {
            return e.what();
        }
        return "";
    };
    EXPECT_NE(error_of("short").find("9 rows for 10 vertices"), std::string::npos)
        << error_of("short");
    EXPECT_NE(error_of("nan").find("non-finite"), std::string::npos) << error_of("nan");
    EXPECT_NE(error_of("int").find("expected float32"), std::string::npos) << error_of("int");
    EXPECT_THROW((void)MakeTorchScriptBackbone(Vocab(), 1), core::FileError);
}

TEST_F(TorchModels, ClipEncoderFeedsTokenizedPromptsInClassTemplateOrder) {
    UTTO_REQUIRE_DATA("clip/bpe_simple_vocab_16e6.txt.gz");
    const auto enc = MakeTextEncoder("clip:" + Model("clip") + "," + Vocab());
    const ClipTokenizer tok(Vocab());
    const std::vector<std::string> classes = {"sofa", "shower curtain", "chair"};
    const TextEmbeddings e =
        enc->Encode(classes, ClipImageNetTemplates());  // 240 prompts, 4 batches
    ASSERT_EQ(e.num_classes, 3);
    ASSERT_EQ(e.num_templates, 80);
    ASSERT_EQ(e.Dim(), 8);
    for (int64_t c = 0; c < 3; ++c) {
        for (int64_t k = 0; k < 80; k += 13) {
            std::vector<int64_t> ids = tok.EncodeWithSpecial(FillTemplate(
                ClipImageNetTemplates()[static_cast<size_t>(k)], classes[static_cast<size_t>(c)]));
            ids.resize(8, 0);
            Eigen::RowVectorXf expected(8);
            for (int j = 0; j < 8; ++j)
                expected[j] = static_cast<float>(ids[static_cast<size_t>(j)]);
            EXPECT_TRUE(e.rows.row(e.Index(c, k)).isApprox(expected.normalized(), 1e-6f))
                << c << " " << k;
        }
    }
}

TEST_F(TorchModels, ClipArchiveTracedForCudaInHalfRunsOnTheCpu) {
    UTTO_REQUIRE_DATA("clip/bpe_simple_vocab_16e6.txt.gz");
    const std::vector<std::string> classes = {"sofa", "chair"};
    const TextEmbeddings want = MakeTextEncoder("clip:" + Model("clip") + "," + Vocab())
                                    ->Encode(classes, ClipSevenTemplates());
    const TextEmbeddings got = MakeTextEncoder("clip:" + Model("cudahalf") + "," + Vocab())
                                   ->Encode(classes, ClipSevenTemplates());
    EXPECT_TRUE(
        got.rows.isApprox(want.rows, 1e-6f));  // float32 after patching: ids up to 49407 exact
}

TEST_F(TorchModels, ClipEncoderNeedsEncodeTextAndAVocabulary) {
    UTTO_REQUIRE_DATA("clip/bpe_simple_vocab_16e6.txt.gz");
    EXPECT_THROW((void)MakeClipTextEncoder(Model("backbone"), Vocab(), 1), core::FileError);
    EXPECT_THROW((void)MakeTextEncoder("clip:" + Model("clip")),
                 core::FileError);  // no vocabulary beside it
    TextEncoderOptions o;
    o.clip_vocab = Vocab();
    EXPECT_NO_THROW((void)MakeTextEncoder("clip:" + Model("clip"), o));
}

RgbImage TestImage(int h, int w) {
    RgbImage img;
    img.height = h;
    img.width = w;
    img.rgb.resize(static_cast<size_t>(h * w * 3));
    for (int r = 0; r < h; ++r) {
        for (int c = 0; c < w; ++c) {
            float* px = img.Pixel(r, c);
            px[0] = static_cast<float>(r) / static_cast<float>(h);
            px[1] = static_cast<float>(c) / static_cast<float>(w);
            px[2] = 0.5f;
        }
    }
    return img;
}

/// The mean of the ImageNet-normalised channel `ch` over the 14 x 14 patch (i, j).
float PatchMean(const RgbImage& img, int i, int j, int ch) {
    double s = 0.0;
    for (int r = 14 * i; r < 14 * i + 14; ++r) {
        for (int c = 14 * j; c < 14 * j + 14; ++c)
            s += (img.Pixel(r, c)[ch] - kImageNetMean[ch]) / kImageNetStd[ch];
    }
    return static_cast<float>(s / 196.0);
}

TEST_F(TorchModels, ImageEncoderAcceptsFeatureMapsAndTokens) {
    const RgbImage img = TestImage(56, 84);  // 4 x 6 patches of 14 px
    for (const std::string name : {"fmap", "tokens"}) {
        const PatchFeatures f = MakeImageEncoder("torchscript:" + Model(name))->Encode(img);
        ASSERT_EQ(f.grid_h, 4) << name;
        ASSERT_EQ(f.grid_w, 6) << name;
        ASSERT_EQ(f.features.rows(), 24) << name;
        ASSERT_EQ(f.features.cols(), name == "fmap" ? 3 : 4) << name;
        for (int i = 0; i < 4; ++i) {
            for (int j = 0; j < 6; ++j) {
                for (int ch = 0; ch < 3; ++ch)
                    EXPECT_NEAR(f.features(i * 6 + j, ch), PatchMean(img, i, j, ch), 1e-4f) << name;
            }
        }
        EXPECT_EQ(f.PatchOf(0, 0), 0);
        EXPECT_EQ(f.PatchOf(55, 83), 23);
        EXPECT_EQ(f.PatchOf(14, 13), 6);
    }
    EXPECT_THROW((void)MakeImageEncoder("torchscript:" + Model("badtokens"))->Encode(img),
                 core::Error);
    EXPECT_THROW((void)MakeImageEncoder("builtin-later"), core::ConfigError);
}

}  // namespace
}  // namespace utto::models
