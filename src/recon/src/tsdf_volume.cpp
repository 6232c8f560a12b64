#include "utto/recon/tsdf_volume.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <utility>
#include <vector>

#include "utto/core/error.hpp"

namespace utto::recon {
namespace {

inline int FloorDiv(int a, int b) { return a >= 0 ? a / b : -((-a + b - 1) / b); }

inline size_t Slot(const Eigen::Vector3i& key, size_t mask) {
    return static_cast<size_t>((HashBlockKey(key) * 0x9E3779B97F4A7C15ull) >> 20) & mask;
}

}  // namespace

void TsdfConfig::Validate() const {
    if (!(voxel_size > 0))
        throw core::ConfigError("tsdf.voxel_size = " + std::to_string(voxel_size) +
                                ": must be > 0");
    if (truncation < 0)
        throw core::ConfigError("tsdf.truncation = " + std::to_string(truncation) +
                                ": must be >= 0");
    if (truncation > 0 && truncation < voxel_size)
        throw core::ConfigError("tsdf.truncation = " + std::to_string(truncation) +
                                ": must be >= voxel_size");
    if (!(max_weight >= 1))
        throw core::ConfigError("tsdf.max_weight = " + std::to_string(max_weight) +
                                ": must be >= 1");
    if (allocation_stride < 1 || allocation_stride > 8)
        throw core::ConfigError("tsdf.allocation_stride = " + std::to_string(allocation_stride) +
                                ": must be in [1, 8]");
}

nlohmann::json TsdfConfig::ToJson() const {
    return {{"voxel_size", voxel_size},
            {"truncation", Truncation()},
            {"max_weight", max_weight},
            {"allocation_stride", allocation_stride}};
}

TsdfVolume::TsdfVolume(const TsdfConfig& config) : config_(config) {
    config_.Validate();
    Rehash(size_t{1} << 14);
}

void TsdfVolume::Rehash(size_t capacity) {
    table_.assign(capacity, -1);
    mask_ = capacity - 1;
    for (size_t b = 0; b < keys_.size(); ++b) {
        size_t s = Slot(keys_[b], mask_);
        while (table_[s] >= 0) s = (s + 1) & mask_;
        table_[s] = static_cast<int64_t>(b);
    }
}

int64_t TsdfVolume::FindBlock(const Eigen::Vector3i& key) const {
    size_t s = Slot(key, mask_);
    while (true) {
        const int64_t b = table_[s];
        if (b < 0) return -1;
        if (keys_[static_cast<size_t>(b)] == key) return b;
        s = (s + 1) & mask_;
    }
}

int64_t TsdfVolume::InsertBlock(const Eigen::Vector3i& key) {
    size_t s = Slot(key, mask_);
    while (true) {
        const int64_t b = table_[s];
        if (b < 0) break;
        if (keys_[static_cast<size_t>(b)] == key) return b;
        s = (s + 1) & mask_;
    }
    const auto b = static_cast<int64_t>(keys_.size());
    keys_.push_back(key);
    voxels_.resize(voxels_.size() + kBlockVoxels);
    last_frame_.push_back(UINT32_MAX);
    table_[s] = b;
    if (keys_.size() * 2 > table_.size()) Rehash(table_.size() * 2);
    return b;
}

const TsdfVoxel* TsdfVolume::FindVoxel(int i, int j, int k) const {
    const Eigen::Vector3i key(FloorDiv(i, kBlock), FloorDiv(j, kBlock), FloorDiv(k, kBlock));
    const int64_t b = FindBlock(key);
    if (b < 0) return nullptr;
    const int x = i - key.x() * kBlock, y = j - key.y() * kBlock, z = k - key.z() * kBlock;
    return BlockVoxels(static_cast<size_t>(b)) + (z * kBlock + y) * kBlock + x;
}

bool TsdfVolume::SampleSdf(const Eigen::Vector3f& p, float& sdf) const {
    const float inv = static_cast<float>(1.0 / config_.voxel_size);
    const Eigen::Vector3f g = p * inv - Eigen::Vector3f::Constant(0.5f);
    const Eigen::Vector3f f0 = g.array().floor();
    const Eigen::Vector3i i0 = f0.cast<int>();
    const Eigen::Vector3f f = g - f0;
    float acc = 0;
    for (int c = 0; c < 8; ++c) {
        const int dx = c & 1, dy = (c >> 1) & 1, dz = (c >> 2) & 1;
        const TsdfVoxel* v = FindVoxel(i0.x() + dx, i0.y() + dy, i0.z() + dz);
        if (!v || v->weight <= 0) return false;
        const float w =
            (dx ? f.x() : 1 - f.x()) * (dy ? f.y() : 1 - f.y()) * (dz ? f.z() : 1 - f.z());
        acc += w * v->tsdf;
    }
    sdf = acc * static_cast<float>(config_.Truncation());
    return true;
}

IntegrateSummary TsdfVolume::Integrate(const DepthImage& depth, const Intrinsics& k,
                                       const Eigen::Isometry3d& pose) {
    IntegrateSummary summary;
    const double trunc = config_.Truncation();
    const double block_size = config_.voxel_size * kBlock;
    const size_t before = keys_.size();
    active_.clear();
    const Eigen::Matrix3d r = pose.linear();
    const Eigen::Vector3d t = pose.translation();
    const int stride = config_.allocation_stride;
    const double step = block_size * 0.5;
    // Allocation: every block within the truncation band of a (strided) depth sample. The rows'
    // keys are looked up in parallel (the table is only read); the blocks not found are then
    // inserted, and the active list built, serially in ray order: the block indices and the list
    // are those one serial pass gives.
    const int rows = (depth.height + stride - 1) / stride;
    std::vector<std::vector<std::pair<Eigen::Vector3i, int64_t>>> found(static_cast<size_t>(rows));
    tbb::parallel_for(0, rows, [&](int row) {
        const int v = row * stride;
        auto& out = found[static_cast<size_t>(row)];
        Eigen::Vector3i last_key(INT32_MIN, 0, 0);
        for (int u = 0; u < depth.width; u += stride) {
            const double d = depth.At(u, v);
            if (d <= 0) continue;
            const Eigen::Vector3d ray((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
            const Eigen::Vector3d a = r * (ray * std::max(d - trunc, 1e-3)) + t;
            const Eigen::Vector3d b = r * (ray * (d + trunc)) + t;
            const double len = (b - a).norm();
            const int n = static_cast<int>(std::ceil(len / step));
            for (int s = 0; s <= n; ++s) {
                const Eigen::Vector3d p = a + (b - a) * (n > 0 ? static_cast<double>(s) / n : 0.0);
                const Eigen::Vector3i key = (p / block_size).array().floor().cast<int>();
                if (key == last_key) continue;
                last_key = key;
                out.emplace_back(key, FindBlock(key));
            }
        }
    });
    for (const auto& row : found) {
        for (const auto& [key, known] : row) {
            const auto blk = static_cast<size_t>(known >= 0 ? known : InsertBlock(key));
            if (last_frame_[blk] != frame_) {
                last_frame_[blk] = frame_;
                active_.push_back(static_cast<int64_t>(blk));
            }
        }
    }
    summary.blocks_allocated = static_cast<int64_t>(keys_.size() - before);
    summary.blocks_updated = static_cast<int64_t>(active_.size());

    // Update: each voxel of each active block projects into the image (projective TSDF).
    const Eigen::Matrix3f rt = r.transpose().cast<float>();
    const Eigen::Vector3f tf = t.cast<float>();
    const float vs = static_cast<float>(config_.voxel_size);
    const float fx = static_cast<float>(k.fx), fy = static_cast<float>(k.fy);
    const float cx = static_cast<float>(k.cx), cy = static_cast<float>(k.cy);
    const float trunc_f = static_cast<float>(trunc), inv_trunc = 1.0f / trunc_f;
    const float max_w = config_.max_weight;
    const int w = depth.width, h = depth.height;
    const float* dimg = depth.depth.data();
    const Eigen::Vector3f dx = rt.col(0) * vs, dy = rt.col(1) * vs, dz = rt.col(2) * vs;
    tbb::parallel_for(
        tbb::blocked_range<size_t>(0, active_.size(), 16),
        [&](const tbb::blocked_range<size_t>& range) {
            for (size_t a = range.begin(); a != range.end(); ++a) {
                const auto blk = static_cast<size_t>(active_[a]);
                TsdfVoxel* vox = voxels_.data() + blk * kBlockVoxels;
                const Eigen::Vector3f origin =
                    (keys_[blk].cast<float>() * kBlock + Eigen::Vector3f::Constant(0.5f)) * vs;
                const Eigen::Vector3f pc0 = rt * (origin - tf);
                for (int z = 0; z < kBlock; ++z) {
                    for (int y = 0; y < kBlock; ++y) {
                        Eigen::Vector3f pc =
                            pc0 + dy * static_cast<float>(y) + dz * static_cast<float>(z);
                        TsdfVoxel* row = vox + (z * kBlock + y) * kBlock;
                        for (int x = 0; x < kBlock; ++x, pc += dx) {
                            if (pc.z() <= 0) continue;
                            const float iz = 1.0f / pc.z();
                            const float uf = fx * pc.x() * iz + cx;
                            const float vf = fy * pc.y() * iz + cy;
                            if (!(uf >= 0) || !(vf >= 0) || uf > static_cast<float>(w - 1) ||
                                vf > static_cast<float>(h - 1))
                                continue;
                            const int u0 = std::min(static_cast<int>(uf), w - 2),
                                      v0 = std::min(static_cast<int>(vf), h - 2);
                            const float* q = dimg + v0 * w + u0;
                            const float fu = uf - static_cast<float>(u0),
                                        fv = vf - static_cast<float>(v0);
                            // Bilinear depth where the 2x2 neighbourhood is valid and continuous,
                            // else nearest.
                            float d = q[(fv >= 0.5f ? w : 0) + (fu >= 0.5f ? 1 : 0)];
                            const float d00 = q[0], d10 = q[1], d01 = q[w], d11 = q[w + 1];
                            const float lo = std::min(std::min(d00, d10), std::min(d01, d11));
                            const float hi = std::max(std::max(d00, d10), std::max(d01, d11));
                            if (lo > 0 && hi - lo < 0.1f * lo)
                                d = (d00 * (1 - fu) + d10 * fu) * (1 - fv) +
                                    (d01 * (1 - fu) + d11 * fu) * fv;
                            if (d <= 0) continue;
                            const float sdf = d - pc.z();
                            if (sdf < -trunc_f) continue;
                            const float tsdf = std::min(1.0f, sdf * inv_trunc);
                            TsdfVoxel& cell = row[x];
                            const float nw = cell.weight + 1.0f;
                            cell.tsdf = (cell.tsdf * cell.weight + tsdf) / nw;
                            cell.weight = std::min(nw, max_w);
                        }
                    }
                }
            }
        });
    ++frame_;
    return summary;
}

}  // namespace utto::recon
