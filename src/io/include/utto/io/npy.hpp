#pragma once
// NumPy .npy reader and writer (format versions 1.0, 2.0 and 3.0; C order).

#include <cstdint>
#include <string>
#include <vector>

#include "utto/core/types.hpp"

namespace utto::io {

enum class NpyType {
    kFloat16,
    kFloat32,
    kFloat64,
    kInt8,
    kInt16,
    kInt32,
    kInt64,
    kUInt8,
    kUInt16,
    kUInt32,
    kUInt64
};

struct NpyHeader {
    NpyType type = NpyType::kFloat32;
    bool big_endian = false;
    std::vector<int64_t> shape;
    size_t data_offset = 0;  ///< byte offset of the array data in the file
    [[nodiscard]] int64_t NumElements() const;
};

/// Parses the header only; throws FileError on a malformed header or a Fortran-order array.
NpyHeader ReadNpyHeader(const std::string& path);

/// Reads any supported numeric array converted to float32, with its shape.
std::vector<float> ReadNpyAsFloat(const std::string& path, std::vector<int64_t>* shape);

/// Reads any supported integer or float array converted to int64 (floats must be integral).
std::vector<int64_t> ReadNpyAsInt(const std::string& path, std::vector<int64_t>* shape);

/// Reads a 2-D array as a row-major float matrix. `field` names the array in error messages.
core::MatrixXfR ReadNpyMatrix(const std::string& path, const std::string& field = "array");

/// Writes a float32 array of the given shape atomically (format version 1.0).
void WriteNpy(const std::string& path, const float* data, const std::vector<int64_t>& shape);
/// Writes an int32 array of the given shape atomically.
void WriteNpy(const std::string& path, const int32_t* data, const std::vector<int64_t>& shape);
/// Writes a row-major float matrix as a 2-D float32 array.
void WriteNpy(const std::string& path, const core::MatrixXfR& m);

}  // namespace utto::io
