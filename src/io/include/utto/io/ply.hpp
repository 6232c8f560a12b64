#pragma once
// PLY reader and writer: ASCII and binary (little- and big-endian on read, little-endian on write).

#include <string>

#include "utto/core/types.hpp"

namespace utto::io {

struct PlyReadOptions {
    bool keep_colors =
        false;  ///< scene colours are dropped unless explicitly asked for (METHOD §0)
};

enum class PlyFormat { kAscii, kBinaryLittleEndian };

struct PlyWriteOptions {
    PlyFormat format = PlyFormat::kBinaryLittleEndian;
    /// Per-vertex scalar properties written as int32 instead of float (e.g. "label", "instance").
    std::vector<std::string> integer_scalars = {"label", "instance", "category", "nyu40",
                                                "segment"};
};

/// Reads vertices (x, y, z), optional normals (nx, ny, nz), triangles (faces with 3 or more
/// indices are fan-triangulated) and every other per-vertex scalar property into Scene::scalars.
/// Throws FileError naming the file and the offending element or property.
core::Scene ReadPly(const std::string& path, const PlyReadOptions& options = {});

/// Writes a scene to `path` atomically (temporary name, then rename).
void WritePly(const std::string& path, const core::Scene& scene,
              const PlyWriteOptions& options = {});

}  // namespace utto::io
