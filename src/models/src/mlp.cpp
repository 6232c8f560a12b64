#include "utto/models/mlp.hpp"

#include <tbb/parallel_for.h>
#include <zlib.h>

#include <cstring>
#include <fstream>
#include <iterator>

#include "utto/core/error.hpp"
#include "utto/io/atomic_file.hpp"

namespace utto::models {
namespace {

constexpr char kMagic[8] = {'U', 'T', 'T', 'O', 'B', 'B', 'W', '1'};

class Writer {
  public:
    void Bytes(const void* p, size_t n) {
        const auto* c = static_cast<const char*>(p);
        buf_.insert(buf_.end(), c, c + n);
    }
    void U32(uint32_t v) { Bytes(&v, 4); }
    void F32(float v) { Bytes(&v, 4); }
    void Floats(const float* p, size_t n) { Bytes(p, n * 4); }
    std::string& buf() { return buf_; }

  private:
    std::string buf_;
};

class Reader {
  public:
    Reader(const std::string& path, const std::string& buf, size_t end)
        : path_(path), buf_(buf), end_(end) {}
    void Bytes(void* p, size_t n, const char* field) {
        if (pos_ + n > end_) throw core::FileError(path_, field, "file ends early (truncated?)");
        std::memcpy(p, buf_.data() + pos_, n);
        pos_ += n;
    }
    uint32_t U32(const char* field, uint32_t max) {
        uint32_t v = 0;
        Bytes(&v, 4, field);
        if (v > max)
            throw core::FileError(path_, field, "value " + std::to_string(v) + " out of range");
        return v;
    }
    float F32(const char* field) {
        float v = 0;
        Bytes(&v, 4, field);
        return v;
    }
    void Floats(float* p, size_t n, const char* field) { Bytes(p, n * 4, field); }
    [[nodiscard]] size_t pos() const { return pos_; }

  private:
    const std::string& path_;
    const std::string& buf_;
    size_t end_;
    size_t pos_ = 0;
};

}  // namespace

int Mlp::OutputDim() const {
    return layers.empty() ? 0 : static_cast<int>(layers.back().weight.rows());
}

void Mlp::Validate() const {
    if (layers.empty()) throw core::Error("mlp: no layers");
    if (input_scale.size() != input_mean.size()) throw core::Error("mlp: input mean/scale differ");
    Eigen::Index in = input_mean.size();
    for (size_t l = 0; l < layers.size(); ++l) {
        const MlpLayer& L = layers[l];
        if (L.weight.cols() != in || L.bias.size() != L.weight.rows())
            throw core::Error("mlp: layer " + std::to_string(l) + " dimensions do not chain");
        if (!L.weight.allFinite() || !L.bias.allFinite())
            throw core::Error("mlp: layer " + std::to_string(l) + " has non-finite values");
        in = L.weight.rows();
    }
}

core::MatrixXfR Mlp::Forward(const core::MatrixXfR& x) const {
    const Eigen::Index n = x.rows();
    core::MatrixXfR out(n, OutputDim());
    constexpr Eigen::Index kBlock = 1024;
    const Eigen::Index blocks = (n + kBlock - 1) / kBlock;
    tbb::parallel_for(Eigen::Index{0}, blocks, [&](Eigen::Index b) {
        const Eigen::Index r0 = b * kBlock;
        const Eigen::Index rn = std::min(kBlock, n - r0);
        core::MatrixXfR h =
            (x.middleRows(r0, rn).rowwise() - input_mean.transpose()).array().rowwise() *
            input_scale.transpose().array();
        for (size_t l = 0; l < layers.size(); ++l) {
            core::MatrixXfR z = h * layers[l].weight.transpose();
            z.rowwise() += layers[l].bias.transpose();
            if (l + 1 < layers.size()) z = z.cwiseMax(0.0f);
            h = std::move(z);
        }
        out.middleRows(r0, rn) = h;
    });
    return out;
}

void WriteBackboneWeights(const std::string& path, const BackboneWeights& w) {
    w.mlp.Validate();
    Writer o;
    o.Bytes(kMagic, 8);
    o.U32(kBackboneWeightsVersion);
    o.F32(w.voxel_size);
    o.U32(static_cast<uint32_t>(w.radii.size()));
    o.Floats(w.radii.data(), w.radii.size());
    o.U32(w.normals == DescriptorNormals::kEstimated ? 1U : 0U);
    o.U32(w.context ? 1U : 0U);
    o.U32(static_cast<uint32_t>(w.note.size()));
    o.Bytes(w.note.data(), w.note.size());
    o.U32(static_cast<uint32_t>(w.mlp.InputDim()));
    o.Floats(w.mlp.input_mean.data(), size_t(w.mlp.InputDim()));
    o.Floats(w.mlp.input_scale.data(), size_t(w.mlp.InputDim()));
    o.U32(static_cast<uint32_t>(w.mlp.layers.size()));
    for (const MlpLayer& L : w.mlp.layers) {
        o.U32(static_cast<uint32_t>(L.weight.rows()));
        o.Floats(L.weight.data(), size_t(L.weight.size()));
        o.Floats(L.bias.data(), size_t(L.bias.size()));
    }
    const uint32_t crc = static_cast<uint32_t>(crc32(
        0L, reinterpret_cast<const Bytef*>(o.buf().data()), static_cast<uInt>(o.buf().size())));
    o.U32(crc);
    io::WriteFileAtomic(
        path, [&](std::ostream& os) { os.write(o.buf().data(), std::streamsize(o.buf().size())); });
}

BackboneWeights ReadBackboneWeights(const std::string& path) {
    std::ifstream f(path, std::ios::binary);
    if (!f) throw core::FileError(path, "file", "cannot open the built-in backbone weights");
    const std::string buf((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
    if (buf.size() < 16 || std::memcmp(buf.data(), kMagic, 8) != 0)
        throw core::FileError(path, "magic", "not a utto built-in backbone weights file");
    uint32_t stored = 0;
    std::memcpy(&stored, buf.data() + buf.size() - 4, 4);
    const uint32_t crc = static_cast<uint32_t>(
        crc32(0L, reinterpret_cast<const Bytef*>(buf.data()), static_cast<uInt>(buf.size() - 4)));
    if (crc != stored) throw core::FileError(path, "crc32", "checksum mismatch (corrupt file)");
    Reader in(path, buf, buf.size() - 4);
    char magic[8];
    in.Bytes(magic, 8, "magic");
    const uint32_t version = in.U32("version", 1000);
    if (version < 1 || version > kBackboneWeightsVersion)
        throw core::FileError(path, "version",
                              "version " + std::to_string(version) + " is not supported");
    BackboneWeights w;
    w.voxel_size = in.F32("voxel_size");
    if (!(w.voxel_size > 0.0f)) throw core::FileError(path, "voxel_size", "must be > 0");
    w.radii.resize(in.U32("radii", 64));
    in.Floats(w.radii.data(), w.radii.size(), "radii");
    if (version >= 2) {
        const uint32_t source = in.U32("normals", 1);  // 0 input, 1 estimated
        w.normals = source == 1 ? DescriptorNormals::kEstimated : DescriptorNormals::kInput;
    }
    if (version >= 3) w.context = in.U32("context", 1) == 1;
    w.note.resize(in.U32("note", 1u << 20));
    in.Bytes(w.note.data(), w.note.size(), "note");
    const uint32_t dim = in.U32("input_dim", 1u << 16);
    w.mlp.input_mean.resize(dim);
    w.mlp.input_scale.resize(dim);
    in.Floats(w.mlp.input_mean.data(), dim, "input_mean");
    in.Floats(w.mlp.input_scale.data(), dim, "input_scale");
    const uint32_t nl = in.U32("layers", 64);
    uint32_t prev = dim;
    for (uint32_t l = 0; l < nl; ++l) {
        const uint32_t out = in.U32("layer_dim", 1u << 16);
        MlpLayer L{core::MatrixXfR(out, prev), Eigen::VectorXf(out)};
        in.Floats(L.weight.data(), size_t(L.weight.size()), "layer_weight");
        in.Floats(L.bias.data(), out, "layer_bias");
        w.mlp.layers.push_back(std::move(L));
        prev = out;
    }
    if (in.pos() != buf.size() - 4)
        throw core::FileError(path, "size", "trailing bytes after the layers");
    try {
        w.mlp.Validate();
    } catch (const core::Error& e) {
        throw core::FileError(path, "layers", e.what());
    }
    return w;
}

}  // namespace utto::models
