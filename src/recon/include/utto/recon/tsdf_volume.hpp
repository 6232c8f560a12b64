#pragma once
// A voxel-hashed TSDF (blocks of 8^3 voxels in an open-addressing hash table), integrated
// projectively from depth images (Curless & Levoy weighting; docs/method.md §1.6). Voxel (i, j, k)
// has its centre at ((i, j, k) + 0.5) * voxel_size; tsdf values are normalised to [-1, 1].

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <nlohmann/json_fwd.hpp>
#include <vector>

#include "utto/recon/camera.hpp"

namespace utto::recon {

struct TsdfConfig {
    double voxel_size = 0.01;   ///< metres
    double truncation = 0.0;    ///< metres; 0 = 4 voxels
    float max_weight = 128.0f;  ///< running-average cap (keeps the model adaptive)
    int allocation_stride = 4;  ///< pixel stride when allocating blocks (blocks are 8 voxels wide)

    /// Throws ConfigError naming the field and bound.
    void Validate() const;
    /// The fields for run records (truncation: the effective one).
    [[nodiscard]] nlohmann::json ToJson() const;
    [[nodiscard]] double Truncation() const {
        return truncation > 0 ? truncation : 4.0 * voxel_size;
    }
};

struct TsdfVoxel {
    float tsdf = 1.0f;
    float weight = 0.0f;
};

/// What one Integrate call did.
struct IntegrateSummary {
    int64_t blocks_updated = 0;
    int64_t blocks_allocated = 0;
};

class TsdfVolume {
  public:
    static constexpr int kBlock = 8;
    static constexpr int kBlockVoxels = kBlock * kBlock * kBlock;

    explicit TsdfVolume(const TsdfConfig& config);

    /// Fuses one depth image taken from camera-to-world pose `pose`.
    IntegrateSummary Integrate(const DepthImage& depth, const Intrinsics& k,
                               const Eigen::Isometry3d& pose);

    [[nodiscard]] const TsdfConfig& config() const { return config_; }
    [[nodiscard]] size_t NumBlocks() const { return keys_.size(); }
    /// Block coordinates of block b (voxel index = 8 * key + local index).
    [[nodiscard]] const Eigen::Vector3i& BlockKey(size_t b) const { return keys_[b]; }
    /// The 512 voxels of block b, x-major inside the block: index = (z * 8 + y) * 8 + x.
    [[nodiscard]] const TsdfVoxel* BlockVoxels(size_t b) const {
        return voxels_.data() + b * kBlockVoxels;
    }
    /// Block index of a block key, or -1.
    [[nodiscard]] int64_t FindBlock(const Eigen::Vector3i& key) const;
    /// The voxel with global index (i, j, k), or nullptr when its block is not allocated.
    [[nodiscard]] const TsdfVoxel* FindVoxel(int i, int j, int k) const;
    /// Trilinear tsdf (metres) at a world point; false when any of the 8 voxels is unobserved.
    bool SampleSdf(const Eigen::Vector3f& p, float& sdf) const;

  private:
    int64_t InsertBlock(const Eigen::Vector3i& key);
    void Rehash(size_t capacity);

    TsdfConfig config_;
    std::vector<Eigen::Vector3i> keys_;
    std::vector<TsdfVoxel> voxels_;
    std::vector<uint32_t> last_frame_;
    std::vector<int64_t> table_;  ///< open addressing, -1 = empty
    size_t mask_ = 0;
    uint32_t frame_ = 0;
    std::vector<int64_t> active_;
};

/// Hash of a block key for the open-addressing table.
inline uint64_t HashBlockKey(const Eigen::Vector3i& k) {
    return (static_cast<uint64_t>(static_cast<uint32_t>(k.x())) * 73856093u) ^
           (static_cast<uint64_t>(static_cast<uint32_t>(k.y())) * 19349669u) ^
           (static_cast<uint64_t>(static_cast<uint32_t>(k.z())) * 83492791u);
}

}  // namespace utto::recon
