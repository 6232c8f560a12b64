#pragma once
// TorchScript adapters (LibTorch, CPU). All of LibTorch stays in torch_models.cpp, which is the
// plugin module libutto_torch.so, loaded on first use (utto/plugin/plugin.hpp says where it is
// looked for; a missing module is a FileError naming what to build or set). Every module
// is loaded onto the CPU and patched as clip.load(device="cpu") patches OpenAI's archives: device
// constants "cuda" become "cpu", float16 casts (aten::to) become float32, parameters float32.
//
// Backbone ("torchscript:MODEL.pt"): the module's forward(positions, normals) takes two float32
// tensors of shape [V, 3] (metres, unit normals; no colour) and returns a [V, d] floating tensor
// (converted to float32). Output of another shape or with non-finite values is an error.
//
// Text encoder ("clip:MODEL.pt[,VOCAB.txt.gz]"): the module has a method encode_text(tokens)
// taking an int64 tensor [N, 77] of CLIP BPE ids (start token, ids, end token, zero padding) and
// returning [N, d]; OpenAI's released CLIP archives have it. Prompts are encoded in batches of
// 64; rows are L2-normalised. The vocabulary is the spec's second part, else
// TextEncoderOptions::clip_vocab, else bpe_simple_vocab_16e6.txt.gz beside the model.
//
// Image encoder ("torchscript:MODEL.pt"): forward(image) takes a float32 [1, 3, H, W] tensor,
// RGB normalised with the ImageNet mean/std (kImageNetMean/kImageNetStd), and returns patch
// features as either [1, e, h, w] (a feature map) or [1, N, e] token features with N = h * w or
// N = 1 + h * w (a leading CLS token is dropped); for tokens the grid is h = H / p, w = W / p for
// a patch size p dividing H and W that makes h * w match (DINO/DINOv2 ViTs: p = 8, 14 or 16; so
// render at multiples of the patch size). Dict or tuple
// outputs are not accepted: export a wrapper returning the patch tokens.

#include <memory>
#include <string>

#include "utto/models/backbone.hpp"
#include "utto/models/image_encoder.hpp"
#include "utto/models/text_encoder.hpp"

namespace utto::models {

/// Loads a TorchScript backbone; throws FileError when the file is not a loadable module.
std::unique_ptr<Backbone> MakeTorchScriptBackbone(const std::string& model_path, int threads);

/// Loads a CLIP TorchScript text tower and its tokenizer; throws FileError on either file.
std::unique_ptr<TextEncoder> MakeClipTextEncoder(const std::string& model_path,
                                                 const std::string& vocab_path, int threads);

/// Loads a TorchScript dense image encoder; throws FileError when the file is not loadable.
std::unique_ptr<ImageEncoder> MakeTorchScriptImageEncoder(const std::string& model_path,
                                                          int threads);

}  // namespace utto::models
