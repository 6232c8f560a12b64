// The TorchScript and CLIP adapters: the plugin module libutto_torch.so (torch_plugin.hpp).
#include "utto/models/torch_models.hpp"

#include <ATen/Parallel.h>
#include <torch/csrc/jit/ir/ir.h>
#include <torch/script.h>

#include <algorithm>
#include <cstring>
#include <mutex>
#include <thread>

#include "torch_plugin.hpp"
#include "utto/core/error.hpp"
#include "utto/models/clip_tokenizer.hpp"

namespace utto::models {
namespace {

constexpr int64_t kTextBatch = 64;

void SetThreads(int threads) {
    const int n =
        threads > 0 ? threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    at::set_num_threads(n);
}

/// Makes a module traced for CUDA in half precision (as OpenAI's CLIP archives are) run on the
/// CPU, the way clip.load(device="cpu") does: device constants "cuda..." become "cpu", casts to
/// float16 (dtype 5) in aten::to become float32 (dtype 6), parameters become float32.
void PatchForCpu(torch::jit::Module* module) {
    module->to(torch::kFloat32);
    for (const torch::jit::Module& sub : module->modules()) {
        for (const torch::jit::Method& method : sub.get_methods()) {
            torch::jit::Graph& graph = *method.graph();
            std::vector<torch::jit::Block*> blocks{graph.block()};
            while (!blocks.empty()) {
                torch::jit::Block* block = blocks.back();
                blocks.pop_back();
                for (torch::jit::Node* node : block->nodes()) {
                    for (torch::jit::Block* b : node->blocks()) blocks.push_back(b);
                    if (node->kind() == c10::prim::Constant &&
                        node->hasAttribute(c10::attr::value) &&
                        node->output()->type()->kind() == c10::TypeKind::DeviceObjType &&
                        node->kindOf(c10::attr::value) == torch::jit::AttributeKind::s &&
                        node->s(c10::attr::value).rfind("cuda", 0) == 0) {
                        node->s_(c10::attr::value, "cpu");
                    }
                    if (node->kind() != c10::aten::to) continue;
                    for (size_t i = 1; i <= 2 && i < node->inputs().size(); ++i) {
                        const torch::jit::Node* in = node->inputs()[i]->node();
                        const bool half =
                            in->kind() == c10::prim::Constant &&
                            in->hasAttribute(c10::attr::value) &&
                            in->kindOf(c10::attr::value) == torch::jit::AttributeKind::i &&
                            in->i(c10::attr::value) == 5 &&
                            node->inputs()[i]->type()->kind() == c10::TypeKind::IntType;
                        if (!half) continue;
                        torch::jit::WithInsertPoint guard(
                            node);  // a new constant: pooled ones are shared
                        node->replaceInput(i, graph.insertConstant(static_cast<int64_t>(6)));
                    }
                }
            }
        }
    }
}

torch::jit::Module Load(const std::string& path) {
    try {
        torch::jit::Module m = torch::jit::load(path, torch::kCPU);
        m.eval();
        PatchForCpu(&m);
        return m;
    } catch (const c10::Error& e) {
        throw core::FileError(path, "TorchScript",
                              std::string("cannot load the module: ") + e.what_without_backtrace());
    }
}

std::string ShapeOf(const at::Tensor& t) {
    std::string s = "[";
    for (int64_t k = 0; k < t.dim(); ++k) s += (k ? ", " : "") + std::to_string(t.size(k));
    return s + "]";
}

/// Converts a floating tensor to a contiguous CPU float32 tensor; throws Error otherwise.
at::Tensor AsFloat(const c10::IValue& value, const std::string& who) {
    if (!value.isTensor())
        throw core::Error(who + " returned a " + value.tagKind() + ", expected a tensor");
    const at::Tensor t = value.toTensor();
    if (!at::isFloatingType(t.scalar_type())) {
        throw core::Error(who + " returned a tensor of type " +
                          std::string(c10::toString(t.scalar_type())) + ", expected float32");
    }
    return t.to(torch::kCPU, torch::kFloat32).contiguous();
}

core::MatrixXfR ToMatrix(const at::Tensor& t) {
    core::MatrixXfR m(t.size(0), t.size(1));
    std::memcpy(m.data(), t.data_ptr<float>(), static_cast<size_t>(t.numel()) * sizeof(float));
    return m;
}

class TorchScriptBackbone : public Backbone {
  public:
    TorchScriptBackbone(std::string path, int threads)
        : path_(std::move(path)), module_(Load(path_)) {
        SetThreads(threads);
    }
    [[nodiscard]] std::string Describe() const override { return "torchscript:" + path_; }

    [[nodiscard]] core::MatrixXfR Embed(const core::Points3f& positions,
                                        const core::Points3f& normals) const override {
        const std::string who = "backbone " + path_;
        ValidateGeometry(positions, normals, who);
        const int64_t v = positions.rows();
        const at::Tensor p =
            torch::from_blob(const_cast<float*>(positions.data()), {v, 3}, torch::kFloat32).clone();
        const at::Tensor n =
            torch::from_blob(const_cast<float*>(normals.data()), {v, 3}, torch::kFloat32).clone();
        c10::IValue out;
        {
            std::lock_guard<std::mutex> lock(mutex_);
            torch::NoGradGuard no_grad;
            try {
                out = module_.forward({p, n});
            } catch (const c10::Error& e) {
                throw core::Error(who + ": forward(positions [V,3], normals [V,3]) failed: " +
                                  e.what_without_backtrace());
            }
        }
        const at::Tensor t = AsFloat(out, who);
        if (t.dim() != 2)
            throw core::Error(who + " returned a tensor of shape " + ShapeOf(t) +
                              ", expected [V, d] with V = " + std::to_string(v));
        const core::MatrixXfR e = ToMatrix(t);
        ValidateEmbeddings(e, v, who);
        return e;
    }

  private:
    std::string path_;
    mutable torch::jit::Module module_;
    mutable std::mutex mutex_;
};

class ClipTextEncoder : public TextEncoder {
  public:
    ClipTextEncoder(std::string path, const std::string& vocab, int threads)
        : path_(std::move(path)), module_(Load(path_)), tokenizer_(vocab) {
        SetThreads(threads);
        if (!module_.find_method("encode_text")) {
            throw core::FileError(
                path_, "encode_text",
                "the TorchScript module has no encode_text method (not a CLIP model?)");
        }
    }
    [[nodiscard]] std::string Describe() const override { return "clip:" + path_; }

    [[nodiscard]] TextEmbeddings Encode(const std::vector<std::string>& class_names,
                                        const std::vector<std::string>& templates) const override {
        ValidateTemplates(templates);
        if (class_names.empty())
            throw core::ConfigError("classes: at least one class name is needed");
        std::vector<std::string> prompts;
        for (const std::string& c : class_names) {
            for (const std::string& t : templates) prompts.push_back(FillTemplate(t, c));
        }
        const std::string who = "CLIP text encoder " + path_;
        TextEmbeddings out;
        out.num_classes = static_cast<int64_t>(class_names.size());
        out.num_templates = static_cast<int64_t>(templates.size());
        const auto total = static_cast<int64_t>(prompts.size());
        for (int64_t begin = 0; begin < total; begin += kTextBatch) {
            const int64_t count = std::min(kTextBatch, total - begin);
            std::vector<int64_t> ids = tokenizer_.Tokenize(
                std::vector<std::string>(prompts.begin() + begin, prompts.begin() + begin + count),
                ClipTokenizer::kContextLength, true);
            const at::Tensor tokens =
                torch::from_blob(ids.data(), {count, ClipTokenizer::kContextLength}, torch::kInt64)
                    .clone();
            c10::IValue value;
            {
                std::lock_guard<std::mutex> lock(mutex_);
                torch::NoGradGuard no_grad;
                try {
                    value = module_.get_method("encode_text")({tokens});
                } catch (const c10::Error& e) {
                    throw core::Error(who + ": encode_text(tokens [N,77] int64) failed: " +
                                      e.what_without_backtrace());
                }
            }
            const at::Tensor t = AsFloat(value, who);
            if (t.dim() != 2 || t.size(0) != count) {
                throw core::Error(who + ": encode_text returned shape " + ShapeOf(t) + " for " +
                                  std::to_string(count) + " prompts, expected [N, d]");
            }
            if (begin == 0) out.rows.resize(total, t.size(1));
            if (t.size(1) != out.rows.cols())
                throw core::Error(who +
                                  ": encode_text changed its output dimension between batches");
            out.rows.middleRows(begin, count) = ToMatrix(t);
        }
        for (Eigen::Index r = 0; r < out.rows.rows(); ++r) {
            if (!out.rows.row(r).allFinite())
                throw core::Error(who + ": non-finite embedding for '" +
                                  prompts[static_cast<size_t>(r)] + "'");
        }
        NormalizeRows(&out.rows);
        return out;
    }

  private:
    std::string path_;
    mutable torch::jit::Module module_;
    ClipTokenizer tokenizer_;
    mutable std::mutex mutex_;
};

class TorchScriptImageEncoder : public ImageEncoder {
  public:
    TorchScriptImageEncoder(std::string path, int threads)
        : path_(std::move(path)), module_(Load(path_)) {
        SetThreads(threads);
    }
    [[nodiscard]] std::string Describe() const override { return "torchscript:" + path_; }

    [[nodiscard]] PatchFeatures Encode(const RgbImage& image) const override {
        const std::string who = "image encoder " + path_;
        const int h = image.height, w = image.width;
        if (h <= 0 || w <= 0 ||
            image.rgb.size() != static_cast<size_t>(h) * static_cast<size_t>(w) * 3) {
            throw core::Error(who + ": the image buffer does not hold H x W x 3 values");
        }
        at::Tensor x = torch::empty({1, 3, h, w}, torch::kFloat32);
        float* dst = x.data_ptr<float>();
        const size_t plane = static_cast<size_t>(h) * static_cast<size_t>(w);
        for (size_t i = 0; i < plane; ++i) {
            for (size_t c = 0; c < 3; ++c)
                dst[c * plane + i] = (image.rgb[i * 3 + c] - kImageNetMean[c]) / kImageNetStd[c];
        }
        c10::IValue value;
        {
            std::lock_guard<std::mutex> lock(mutex_);
            torch::NoGradGuard no_grad;
            try {
                value = module_.forward({x});
            } catch (const c10::Error& e) {
                throw core::Error(
                    who + ": forward(image [1,3,H,W]) failed: " + e.what_without_backtrace());
            }
        }
        at::Tensor t = AsFloat(value, who);
        PatchFeatures f;
        f.image_h = h;
        f.image_w = w;
        if (t.dim() == 4 && t.size(0) == 1) {
            f.grid_h = static_cast<int>(t.size(2));
            f.grid_w = static_cast<int>(t.size(3));
            t = t[0].permute({1, 2, 0}).reshape({t.size(2) * t.size(3), t.size(1)}).contiguous();
        } else if (t.dim() == 3 && t.size(0) == 1) {
            int64_t n = t.size(1);
            if (!GridFor(n, h, w, &f) && GridFor(n - 1, h, w, &f)) {
                t = t.slice(1, 1, n);
                --n;
            } else if (f.grid_h == 0) {
                throw core::Error(who + " returned " + std::to_string(n) +
                                  " tokens, which is no patch grid of a " + std::to_string(h) +
                                  " x " + std::to_string(w) + " image");
            }
            t = t[0].contiguous();
        } else {
            throw core::Error(who + " returned shape " + ShapeOf(t) +
                              ", expected [1, e, h, w] or [1, h*w(+1), e]");
        }
        if (f.grid_h > h || f.grid_w > w || f.grid_h < 1 || f.grid_w < 1) {
            throw core::Error(who + " returned a " + std::to_string(f.grid_h) + " x " +
                              std::to_string(f.grid_w) + " grid for a " + std::to_string(h) +
                              " x " + std::to_string(w) + " image");
        }
        f.features = ToMatrix(t);
        if (!f.features.allFinite()) throw core::Error(who + " returned non-finite features");
        return f;
    }

  private:
    /// Finds the patch size p dividing H and W with (H / p) * (W / p) == n.
    static bool GridFor(int64_t n, int h, int w, PatchFeatures* f) {
        for (int p = 1; p <= std::min(h, w); ++p) {
            if (h % p == 0 && w % p == 0 && static_cast<int64_t>(h / p) * (w / p) == n) {
                f->grid_h = h / p;
                f->grid_w = w / p;
                return true;
            }
        }
        return false;
    }

    std::string path_;
    mutable torch::jit::Module module_;
    mutable std::mutex mutex_;
};

std::unique_ptr<Backbone> NewTorchScriptBackbone(const std::string& model_path, int threads) {
    return std::make_unique<TorchScriptBackbone>(model_path, threads);
}

std::unique_ptr<TextEncoder> NewClipTextEncoder(const std::string& model_path,
                                                const std::string& vocab_path, int threads) {
    return std::make_unique<ClipTextEncoder>(model_path, vocab_path, threads);
}

std::unique_ptr<ImageEncoder> NewTorchScriptImageEncoder(const std::string& model_path,
                                                         int threads) {
    return std::make_unique<TorchScriptImageEncoder>(model_path, threads);
}

}  // namespace
}  // namespace utto::models

extern "C" __attribute__((visibility("default"))) const utto::models::detail::TorchPlugin*
utto_torch_plugin_v1() {
    namespace m = utto::models;
    static const m::detail::TorchPlugin table{m::detail::kTorchPluginAbi, m::NewTorchScriptBackbone,
                                              m::NewClipTextEncoder, m::NewTorchScriptImageEncoder};
    return &table;
}
