#pragma once
// ScanNet .sens files (version 4): the depth stream, depth intrinsics and per-frame poses are
// read; colour payloads are skipped by their byte count and never decoded (docs/method.md §0).

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace utto::recon::io {

/// The header fields of a .sens file that the reconstruction needs.
struct SensHeader {
    std::string sensor_name;
    Eigen::Matrix4f intrinsic_color = Eigen::Matrix4f::Identity();
    Eigen::Matrix4f intrinsic_depth = Eigen::Matrix4f::Identity();
    int32_t color_compression = 2;  ///< -1 unknown, 0 raw, 1 png, 2 jpeg
    int32_t depth_compression = 1;  ///< -1 unknown, 0 raw uint16, 1 zlib uint16, 2 occi
    uint32_t color_width = 0, color_height = 0, depth_width = 0, depth_height = 0;
    float depth_shift = 1000.0f;  ///< raw value / depth_shift = metres
};

/// Where one frame's depth payload lies in the file.
struct SensFrameIndex {
    uint64_t timestamp_depth = 0;
    uint64_t depth_offset = 0, depth_bytes = 0;
};

/// Reads the header and walks the frames (seeking over colour bytes). The stored poses are
/// returned only when `poses` is given (evaluation). Throws FileError on a truncated file, an
/// unsupported version or an unsupported depth compression.
void ReadSensIndex(const std::string& path, SensHeader& header, std::vector<SensFrameIndex>& frames,
                   std::vector<Eigen::Matrix4f>* poses = nullptr);

/// Reads and decompresses the depth payload of one frame (depth_width x depth_height uint16).
std::vector<uint16_t> ReadSensDepth(const std::string& path, const SensHeader& header,
                                    const SensFrameIndex& frame);

/// One frame for WriteSens: depth values, an opaque colour payload and a pose.
struct SensFrameData {
    std::vector<uint16_t> depth;
    std::string color_payload;
    Eigen::Matrix4f camera_to_world = Eigen::Matrix4f::Identity();
    uint64_t timestamp = 0;
};

/// Writes a version-4 .sens file (depth zlib-compressed when header.depth_compression == 1,
/// raw when 0); used by tests and for converting synthetic data.
void WriteSens(const std::string& path, const SensHeader& header,
               const std::vector<SensFrameData>& frames);

}  // namespace utto::recon::io
