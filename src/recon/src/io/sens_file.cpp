#include "utto/recon/io/sens_file.hpp"

#include <zlib.h>

#include <cstring>
#include <filesystem>
#include <fstream>

#include "utto/core/error.hpp"
#include "utto/io/atomic_file.hpp"

namespace utto::recon::io {
namespace {

template <typename T>
void ReadPod(std::ifstream& in, T& value, const std::string& path, const char* field) {
    in.read(reinterpret_cast<char*>(&value), sizeof(T));
    if (!in) throw core::FileError(path, field, "file is truncated");
}

void ReadMat(std::ifstream& in, Eigen::Matrix4f& m, const std::string& path, const char* field) {
    float v[16];
    in.read(reinterpret_cast<char*>(v), sizeof(v));
    if (!in) throw core::FileError(path, field, "file is truncated");
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) m(r, c) = v[r * 4 + c];  // stored row-major
}

template <typename T>
void WritePod(std::ostream& out, const T& value) {
    out.write(reinterpret_cast<const char*>(&value), sizeof(T));
}

void WriteMat(std::ostream& out, const Eigen::Matrix4f& m) {
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) WritePod(out, m(r, c));
}

}  // namespace

void ReadSensIndex(const std::string& path, SensHeader& header, std::vector<SensFrameIndex>& frames,
                   std::vector<Eigen::Matrix4f>* poses) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw core::FileError(path, "open", "cannot open .sens file (missing?)");
    std::error_code ec;
    const uint64_t file_size = std::filesystem::file_size(path, ec);
    uint32_t version = 0;
    ReadPod(in, version, path, "version");
    if (version != 4)
        throw core::FileError(path, "version", "expected 4, found " + std::to_string(version));
    uint64_t name_len = 0;
    ReadPod(in, name_len, path, "sensor_name length");
    if (name_len > 4096) throw core::FileError(path, "sensor_name length", "implausible value");
    header.sensor_name.resize(name_len);
    in.read(header.sensor_name.data(), static_cast<std::streamsize>(name_len));
    Eigen::Matrix4f extrinsic;
    ReadMat(in, header.intrinsic_color, path, "intrinsic_color");
    ReadMat(in, extrinsic, path, "extrinsic_color");
    ReadMat(in, header.intrinsic_depth, path, "intrinsic_depth");
    ReadMat(in, extrinsic, path, "extrinsic_depth");
    ReadPod(in, header.color_compression, path, "color_compression_type");
    ReadPod(in, header.depth_compression, path, "depth_compression_type");
    ReadPod(in, header.color_width, path, "color_width");
    ReadPod(in, header.color_height, path, "color_height");
    ReadPod(in, header.depth_width, path, "depth_width");
    ReadPod(in, header.depth_height, path, "depth_height");
    ReadPod(in, header.depth_shift, path, "depth_shift");
    if (header.depth_compression != 0 && header.depth_compression != 1)
        throw core::FileError(path, "depth_compression_type",
                              "only raw (0) and zlib (1) uint16 depth are supported, found " +
                                  std::to_string(header.depth_compression));
    if (header.depth_width == 0 || header.depth_height == 0 || header.depth_width > 16384 ||
        header.depth_height > 16384)
        throw core::FileError(path, "depth_width/depth_height", "implausible depth image size");
    if (!(header.depth_shift > 0)) throw core::FileError(path, "depth_shift", "must be > 0");
    uint64_t num_frames = 0;
    ReadPod(in, num_frames, path, "num_frames");
    frames.clear();
    if (poses) poses->clear();
    for (uint64_t i = 0; i < num_frames; ++i) {
        const std::string field = "frame " + std::to_string(i);
        SensFrameIndex f;
        uint64_t ts_color = 0, color_bytes = 0;
        Eigen::Matrix4f camera_to_world;
        ReadMat(in, camera_to_world, path, field.c_str());
        ReadPod(in, ts_color, path, field.c_str());
        ReadPod(in, f.timestamp_depth, path, field.c_str());
        ReadPod(in, color_bytes, path, field.c_str());
        ReadPod(in, f.depth_bytes, path, field.c_str());
        const auto here = static_cast<uint64_t>(in.tellg());
        f.depth_offset = here + color_bytes;
        if (color_bytes > file_size || f.depth_bytes > file_size ||
            f.depth_offset + f.depth_bytes > file_size)
            throw core::FileError(path, field, "file is truncated (payload runs past the end)");
        in.seekg(static_cast<std::streamoff>(f.depth_offset + f.depth_bytes));
        frames.push_back(f);
        if (poses) poses->push_back(camera_to_world);
    }
}

std::vector<uint16_t> ReadSensDepth(const std::string& path, const SensHeader& header,
                                    const SensFrameIndex& frame) {
    const size_t n = static_cast<size_t>(header.depth_width) * header.depth_height;
    // Raw depth is exactly 2 bytes a pixel and deflate expands at most 1032:1: checked before
    // the image is allocated.
    if ((header.depth_compression == 0 && frame.depth_bytes != n * 2) ||
        static_cast<double>(n) * 2.0 > 1100.0 * static_cast<double>(frame.depth_bytes)) {
        throw core::FileError(path, "depth payload",
                              std::to_string(frame.depth_bytes) + " bytes cannot hold a " +
                                  std::to_string(header.depth_width) + " x " +
                                  std::to_string(header.depth_height) + " depth image");
    }
    std::ifstream in(path, std::ios::binary);
    if (!in) throw core::FileError(path, "open", "cannot open .sens file");
    in.seekg(static_cast<std::streamoff>(frame.depth_offset));
    std::string payload(frame.depth_bytes, '\0');
    in.read(payload.data(), static_cast<std::streamsize>(payload.size()));
    if (!in) throw core::FileError(path, "depth payload", "file is truncated");
    std::vector<uint16_t> depth(n);
    if (header.depth_compression == 0) {
        if (payload.size() != n * 2)
            throw core::FileError(path, "depth payload", "wrong size for raw depth");
        std::memcpy(depth.data(), payload.data(), n * 2);
        return depth;
    }
    uLongf out_len = static_cast<uLongf>(n * 2);
    const int rc = uncompress(reinterpret_cast<Bytef*>(depth.data()), &out_len,
                              reinterpret_cast<const Bytef*>(payload.data()),
                              static_cast<uLong>(payload.size()));
    if (rc != Z_OK || out_len != n * 2)
        throw core::FileError(path, "depth payload",
                              "zlib stream is corrupt or has the wrong size");
    return depth;
}

void WriteSens(const std::string& path, const SensHeader& header,
               const std::vector<SensFrameData>& frames) {
    utto::io::WriteFileAtomic(path, [&](std::ostream& out) {
        WritePod(out, uint32_t{4});
        WritePod(out, static_cast<uint64_t>(header.sensor_name.size()));
        out.write(header.sensor_name.data(),
                  static_cast<std::streamsize>(header.sensor_name.size()));
        WriteMat(out, header.intrinsic_color);
        WriteMat(out, Eigen::Matrix4f::Identity());
        WriteMat(out, header.intrinsic_depth);
        WriteMat(out, Eigen::Matrix4f::Identity());
        WritePod(out, header.color_compression);
        WritePod(out, header.depth_compression);
        WritePod(out, header.color_width);
        WritePod(out, header.color_height);
        WritePod(out, header.depth_width);
        WritePod(out, header.depth_height);
        WritePod(out, header.depth_shift);
        WritePod(out, static_cast<uint64_t>(frames.size()));
        for (const auto& f : frames) {
            std::string depth_bytes(reinterpret_cast<const char*>(f.depth.data()),
                                    f.depth.size() * 2);
            if (header.depth_compression == 1) {
                uLongf len = compressBound(static_cast<uLong>(depth_bytes.size()));
                std::string z(len, '\0');
                compress(reinterpret_cast<Bytef*>(z.data()), &len,
                         reinterpret_cast<const Bytef*>(depth_bytes.data()),
                         static_cast<uLong>(depth_bytes.size()));
                z.resize(len);
                depth_bytes = std::move(z);
            }
            WriteMat(out, f.camera_to_world);
            WritePod(out, f.timestamp);
            WritePod(out, f.timestamp);
            WritePod(out, static_cast<uint64_t>(f.color_payload.size()));
            WritePod(out, static_cast<uint64_t>(depth_bytes.size()));
            out.write(f.color_payload.data(), static_cast<std::streamsize>(f.color_payload.size()));
            out.write(depth_bytes.data(), static_cast<std::streamsize>(depth_bytes.size()));
        }
        WritePod(out, uint64_t{0});  // no IMU frames
    });
}

}  // namespace utto::recon::io
