#include "utto/recon/io/png16.hpp"

#include <png.h>

#include <cstdio>
#include <filesystem>
#include <memory>

#include "utto/core/error.hpp"

namespace utto::recon::io {
namespace {

struct FileCloser {
    void operator()(FILE* f) const { std::fclose(f); }
};

[[noreturn]] void PngErrorHandler(png_structp png, png_const_charp message) {
    auto* msg = static_cast<std::string*>(png_get_error_ptr(png));
    *msg = message;
    png_longjmp(png, 1);
}

void PngWarningHandler(png_structp, png_const_charp) {}

}  // namespace

Image16 ReadPng16(const std::string& path) {
    std::unique_ptr<FILE, FileCloser> file(std::fopen(path.c_str(), "rb"));
    if (!file) throw core::FileError(path, "depth image", "cannot open file (missing?)");
    unsigned char sig[8] = {};
    if (std::fread(sig, 1, 8, file.get()) != 8 || png_sig_cmp(sig, 0, 8) != 0)
        throw core::FileError(path, "depth image", "not a PNG file");
    std::string message;
    png_structp png =
        png_create_read_struct(PNG_LIBPNG_VER_STRING, &message, PngErrorHandler, PngWarningHandler);
    png_infop info = png_create_info_struct(png);
    Image16 img;
    std::vector<png_bytep> rows;
    int bit_depth = 0, color_type = 0;
    // libpng reports errors with longjmp; no C++ object with a destructor is created below it.
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_read_struct(&png, &info, nullptr);
        throw core::FileError(path, "depth image", "corrupt PNG: " + message);
    }
    png_init_io(png, file.get());
    png_set_sig_bytes(png, 8);
    png_read_info(png, info);
    bit_depth = png_get_bit_depth(png, info);
    color_type = png_get_color_type(png, info);
    if (bit_depth != 16 || color_type != PNG_COLOR_TYPE_GRAY) {
        png_destroy_read_struct(&png, &info, nullptr);
        throw core::FileError(path, "depth image",
                              "expected a 16-bit single-channel PNG, found bit depth " +
                                  std::to_string(bit_depth) + ", colour type " +
                                  std::to_string(color_type));
    }
    img.width = static_cast<int>(png_get_image_width(png, info));
    img.height = static_cast<int>(png_get_image_height(png, info));
    // Deflate expands at most 1032:1, so a header larger than that is a damaged file; checked
    // before the pixels are allocated.
    std::error_code ec;
    const auto file_bytes = static_cast<double>(std::filesystem::file_size(path, ec));
    if (ec || 2.0 * img.width * img.height > 1100.0 * file_bytes) {
        png_destroy_read_struct(&png, &info, nullptr);
        throw core::FileError(path, "depth image",
                              std::to_string(img.width) + " x " + std::to_string(img.height) +
                                  " pixels cannot be stored in a file of " +
                                  std::to_string(static_cast<uint64_t>(file_bytes)) + " bytes");
    }
    img.pixels.resize(static_cast<size_t>(img.width) * img.height);
    png_set_swap(png);  // PNG stores 16-bit samples big-endian; the host is little-endian
    rows.resize(static_cast<size_t>(img.height));
    for (int y = 0; y < img.height; ++y)
        rows[y] =
            reinterpret_cast<png_bytep>(img.pixels.data() + static_cast<size_t>(y) * img.width);
    png_read_image(png, rows.data());
    png_read_end(png, nullptr);
    png_destroy_read_struct(&png, &info, nullptr);
    return img;
}

void WritePng16(const std::string& path, const Image16& image) {
    const std::string tmp = path + ".tmp-png";
    {
        std::unique_ptr<FILE, FileCloser> file(std::fopen(tmp.c_str(), "wb"));
        if (!file) throw core::FileError(path, "depth image", "cannot create file");
        std::string message;
        png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &message, PngErrorHandler,
                                                  PngWarningHandler);
        png_infop info = png_create_info_struct(png);
        std::vector<png_bytep> rows(static_cast<size_t>(image.height));
        if (setjmp(png_jmpbuf(png))) {
            png_destroy_write_struct(&png, &info);
            throw core::FileError(path, "depth image", "PNG write failed: " + message);
        }
        png_init_io(png, file.get());
        png_set_IHDR(png, info, static_cast<png_uint_32>(image.width),
                     static_cast<png_uint_32>(image.height), 16, PNG_COLOR_TYPE_GRAY,
                     PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
        png_set_compression_level(png, 1);
        png_write_info(png, info);
        png_set_swap(png);
        for (int y = 0; y < image.height; ++y)
            rows[y] = reinterpret_cast<png_bytep>(
                const_cast<uint16_t*>(image.pixels.data() + static_cast<size_t>(y) * image.width));
        png_write_image(png, rows.data());
        png_write_end(png, nullptr);
        png_destroy_write_struct(&png, &info);
    }
    std::filesystem::rename(tmp, path);
}

}  // namespace utto::recon::io
