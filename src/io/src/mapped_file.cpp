#include "utto/io/mapped_file.hpp"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <bit>
#include <cerrno>
#include <cstring>
#include <utility>

#include "utto/core/error.hpp"
#include "utto/io/npy.hpp"

namespace utto::io {

MappedFile::MappedFile(const std::string& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw core::FileError(path, "open", std::strerror(errno));
    struct stat st {};
    if (::fstat(fd, &st) != 0) {
        const int err = errno;
        ::close(fd);
        throw core::FileError(path, "open", std::strerror(err));
    }
    size_ = static_cast<size_t>(st.st_size);
    if (size_ > 0) {
        void* p = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE | MAP_POPULATE, fd, 0);
        if (p == MAP_FAILED) {
            const int err = errno;
            ::close(fd);
            throw core::FileError(path, "mmap", std::strerror(err));
        }
        data_ = static_cast<const unsigned char*>(p);
    }
    ::close(fd);  // the mapping keeps the file
}

MappedFile::~MappedFile() {
    if (data_ != nullptr) ::munmap(const_cast<unsigned char*>(data_), size_);
}

MappedFile::MappedFile(MappedFile&& other) noexcept
    : data_(std::exchange(other.data_, nullptr)), size_(std::exchange(other.size_, 0)) {}

MappedFile& MappedFile::operator=(MappedFile&& other) noexcept {
    if (this != &other) {
        if (data_ != nullptr) ::munmap(const_cast<unsigned char*>(data_), size_);
        data_ = std::exchange(other.data_, nullptr);
        size_ = std::exchange(other.size_, 0);
    }
    return *this;
}

NpyMatrixView NpyMatrixView::Open(const std::string& path, const std::string& field) {
    const NpyHeader h = ReadNpyHeader(path);  // checks the shape against the file's size
    NpyMatrixView v;
    if (h.shape.size() == 2 && h.type == NpyType::kFloat32 && !h.big_endian &&
        std::endian::native == std::endian::little && h.NumElements() > 0) {
        MappedFile map(path);
        const unsigned char* p = map.data() + h.data_offset;
        const size_t need = static_cast<size_t>(h.NumElements()) * sizeof(float);
        if (map.size() >= h.data_offset + need &&
            reinterpret_cast<uintptr_t>(p) % EIGEN_MAX_ALIGN_BYTES == 0) {
            v.map_ = std::move(map);
            v.data_ = reinterpret_cast<const float*>(p);
            v.rows_ = h.shape[0];
            v.cols_ = h.shape[1];
            return v;
        }
    }
    v.owned_ = ReadNpyMatrix(path, field);
    v.data_ = v.owned_.data();
    v.rows_ = v.owned_.rows();
    v.cols_ = v.owned_.cols();
    return v;
}

}  // namespace utto::io
