#include "utto/synth/depth_png.hpp"

#include <png.h>

#include <cmath>
#include <csetjmp>
#include <cstdio>
#include <memory>

#include "utto/core/error.hpp"
#include "utto/io/atomic_file.hpp"

namespace utto::synth {
namespace {

void AppendBytes(png_structp png, png_bytep data, png_size_t length) {
    auto* out = static_cast<std::string*>(png_get_io_ptr(png));
    out->append(reinterpret_cast<const char*>(data), length);
}

void NoFlush(png_structp) {}

struct ReadSource {
    const std::string* bytes;
    size_t offset;
};

void ReadBytes(png_structp png, png_bytep data, png_size_t length) {
    auto* src = static_cast<ReadSource*>(png_get_io_ptr(png));
    if (src->offset + length > src->bytes->size()) png_error(png, "truncated file");
    std::copy_n(src->bytes->data() + src->offset, length, data);
    src->offset += length;
}

}  // namespace

DepthImage16 QuantiseDepth(const std::vector<float>& depth_m, int width, int height,
                           double units_per_metre) {
    DepthImage16 img{width, height, std::vector<uint16_t>(depth_m.size(), 0)};
    for (size_t i = 0; i < depth_m.size(); ++i) {
        const double v = std::round(static_cast<double>(depth_m[i]) * units_per_metre);
        img.pixels[i] = (v >= 1.0 && v <= 65535.0) ? static_cast<uint16_t>(v) : uint16_t{0};
    }
    return img;
}

void WriteDepthPng(const std::string& path, const DepthImage16& image) {
    if (image.width <= 0 || image.height <= 0 ||
        image.pixels.size() !=
            static_cast<size_t>(image.width) * static_cast<size_t>(image.height)) {
        throw core::FileError(path, "image", "size does not match its pixels");
    }
    std::string bytes;
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!png || !info) {
        png_destroy_write_struct(&png, &info);
        throw core::FileError(path, "png", "cannot allocate the encoder");
    }
    std::vector<png_byte> row(static_cast<size_t>(image.width) * 2);
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        throw core::FileError(path, "png", "encoding failed");
    }
    png_set_write_fn(png, &bytes, AppendBytes, NoFlush);
    png_set_compression_level(png, 3);
    png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_UP);
    png_set_IHDR(png, info, static_cast<png_uint_32>(image.width),
                 static_cast<png_uint_32>(image.height), 16, PNG_COLOR_TYPE_GRAY,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (int v = 0; v < image.height; ++v) {
        const uint16_t* src =
            image.pixels.data() + static_cast<size_t>(v) * static_cast<size_t>(image.width);
        for (int u = 0; u < image.width; ++u) {  // PNG stores 16-bit samples big-endian
            row[2 * static_cast<size_t>(u)] = static_cast<png_byte>(src[u] >> 8U);
            row[2 * static_cast<size_t>(u) + 1] = static_cast<png_byte>(src[u] & 0xFFU);
        }
        png_write_row(png, row.data());
    }
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    io::WriteFileAtomic(path, [&](std::ostream& out) {
        out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
    });
}

DepthImage16 ReadDepthPng(const std::string& path) {
    std::string bytes;
    {
        std::unique_ptr<FILE, int (*)(FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
        if (!f) throw core::FileError(path, "file", "cannot be opened");
        char buf[65536];
        size_t n = 0;
        while ((n = std::fread(buf, 1, sizeof buf, f.get())) > 0) bytes.append(buf, n);
    }
    if (bytes.size() < 8 ||
        png_sig_cmp(reinterpret_cast<png_const_bytep>(bytes.data()), 0, 8) != 0) {
        throw core::FileError(path, "signature", "not a PNG file");
    }
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!png || !info) {
        png_destroy_read_struct(&png, &info, nullptr);
        throw core::FileError(path, "png", "cannot allocate the decoder");
    }
    DepthImage16 img;
    std::vector<png_byte> row;
    ReadSource src{&bytes, 0};
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_read_struct(&png, &info, nullptr);
        throw core::FileError(path, "png", "corrupt image data");
    }
    png_set_read_fn(png, &src, ReadBytes);
    png_read_info(png, info);
    const int depth = png_get_bit_depth(png, info), type = png_get_color_type(png, info);
    if (type != PNG_COLOR_TYPE_GRAY || (depth != 16 && depth != 8)) {
        png_destroy_read_struct(&png, &info, nullptr);
        throw core::FileError(path, "color type", "expected an 8- or 16-bit greyscale depth image");
    }
    img.width = static_cast<int>(png_get_image_width(png, info));
    img.height = static_cast<int>(png_get_image_height(png, info));
    img.pixels.resize(static_cast<size_t>(img.width) * static_cast<size_t>(img.height));
    row.resize(png_get_rowbytes(png, info));
    for (int v = 0; v < img.height; ++v) {
        png_read_row(png, row.data(), nullptr);
        uint16_t* dst = img.pixels.data() + static_cast<size_t>(v) * static_cast<size_t>(img.width);
        for (int u = 0; u < img.width; ++u) {
            dst[u] = depth == 16 ? static_cast<uint16_t>((row[2 * static_cast<size_t>(u)] << 8U) |
                                                         row[2 * static_cast<size_t>(u) + 1])
                                 : row[static_cast<size_t>(u)];
        }
    }
    png_destroy_read_struct(&png, &info, nullptr);
    return img;
}

}  // namespace utto::synth
