#pragma once
// Read-only memory maps of whole files, and 2-D float32 NPY arrays read in place through them.

#include <cstddef>
#include <cstdint>
#include <string>

#include "utto/core/types.hpp"

namespace utto::io {

/// A whole file mapped read-only (MAP_PRIVATE, pre-faulted). An empty file maps to no bytes.
/// Throws FileError naming the file when it cannot be opened or mapped.
class MappedFile {
  public:
    MappedFile() = default;
    explicit MappedFile(const std::string& path);
    ~MappedFile();
    MappedFile(MappedFile&& other) noexcept;
    MappedFile& operator=(MappedFile&& other) noexcept;
    MappedFile(const MappedFile&) = delete;
    MappedFile& operator=(const MappedFile&) = delete;

    [[nodiscard]] const unsigned char* data() const { return data_; }
    [[nodiscard]] size_t size() const { return size_; }

  private:
    const unsigned char* data_ = nullptr;
    size_t size_ = 0;
};

/// A 2-D NPY array as a row-major float matrix without a copy where the file allows it: the file
/// is mapped when it holds little-endian float32 data aligned as an Eigen matrix's own storage
/// (so every computation on it runs exactly as on a matrix read into memory); any other supported
/// array is read and converted (ReadNpyMatrix). `field` names the array in error messages.
class NpyMatrixView {
  public:
    static NpyMatrixView Open(const std::string& path, const std::string& field = "array");

    [[nodiscard]] const float* data() const { return data_; }
    [[nodiscard]] int64_t rows() const { return rows_; }
    [[nodiscard]] int64_t cols() const { return cols_; }
    /// True when the data are read in place from the mapped file.
    [[nodiscard]] bool mapped() const { return map_.size() > 0; }

  private:
    MappedFile map_;
    core::MatrixXfR owned_;
    const float* data_ = nullptr;
    int64_t rows_ = 0, cols_ = 0;
};

}  // namespace utto::io
