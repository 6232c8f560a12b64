#include "utto/render/top_view.hpp"

#include <png.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>

#include "utto/core/error.hpp"

namespace utto::render {
namespace {

struct Frame {
    float x0 = 0, y1 = 0, scale = 1;  ///< pixel = ((x - x0) * scale, (y1 - y) * scale)
    int width = 1, height = 1;
};

Frame MakeFrame(const core::Points3f& p, int size) {
    const Eigen::Vector3f lo = p.colwise().minCoeff(), hi = p.colwise().maxCoeff();
    const float ext = std::max({hi.x() - lo.x(), hi.y() - lo.y(), 1e-6f});
    Frame f;
    f.scale = static_cast<float>(size - 1) / ext;
    f.x0 = lo.x();
    f.y1 = hi.y();
    f.width = std::max(1, static_cast<int>(std::ceil((hi.x() - lo.x()) * f.scale)) + 1);
    f.height = std::max(1, static_cast<int>(std::ceil((hi.y() - lo.y()) * f.scale)) + 1);
    return f;
}

}  // namespace

Rgb8Image RenderTopView(const core::Points3f& positions, const core::Faces3i& faces,
                        const core::Colors3u& colors, int size, double cut_fraction) {
    if (size < 2) throw core::Error("RenderTopView: size must be at least 2");
    if (colors.rows() != positions.rows())
        throw core::Error("RenderTopView: one colour per vertex expected");
    Rgb8Image img;
    if (positions.rows() == 0) return img;
    const Frame f = MakeFrame(positions, size);
    img.width = f.width;
    img.height = f.height;
    img.rgb.assign(static_cast<size_t>(f.width) * f.height * 3, 255);
    std::vector<float> zbuf(static_cast<size_t>(f.width) * f.height,
                            -std::numeric_limits<float>::infinity());
    const float zmin = positions.col(2).minCoeff(), zmax = positions.col(2).maxCoeff();
    const float cut = cut_fraction >= 1.0 ? std::numeric_limits<float>::infinity()
                                          : zmin + static_cast<float>(cut_fraction) * (zmax - zmin);
    auto px = [&](int v) { return (positions(v, 0) - f.x0) * f.scale; };
    auto py = [&](int v) { return (f.y1 - positions(v, 1)) * f.scale; };
    auto put = [&](int x, int y, float z, int v) {
        const size_t i = static_cast<size_t>(y) * f.width + x;
        if (z <= zbuf[i]) return;
        zbuf[i] = z;
        for (int c = 0; c < 3; ++c) img.rgb[i * 3 + c] = colors(v, c);
    };
    for (Eigen::Index t = 0; t < faces.rows(); ++t) {
        const int a = faces(t, 0), b = faces(t, 1), c = faces(t, 2);
        if (std::max({positions(a, 2), positions(b, 2), positions(c, 2)}) > cut) continue;
        const float ax = px(a), ay = py(a), bx = px(b), by = py(b), cx = px(c), cy = py(c);
        const float area = (bx - ax) * (cy - ay) - (cx - ax) * (by - ay);
        const int xmin = std::max(0, static_cast<int>(std::floor(std::min({ax, bx, cx}))));
        const int xmax = std::min(f.width - 1, static_cast<int>(std::ceil(std::max({ax, bx, cx}))));
        const int ymin = std::max(0, static_cast<int>(std::floor(std::min({ay, by, cy}))));
        const int ymax =
            std::min(f.height - 1, static_cast<int>(std::ceil(std::max({ay, by, cy}))));
        if (std::abs(area) < 1e-12f) continue;  // vertical faces are invisible from above
        for (int y = ymin; y <= ymax; ++y) {
            for (int x = xmin; x <= xmax; ++x) {
                const float qx = static_cast<float>(x) + 0.5f, qy = static_cast<float>(y) + 0.5f;
                const float wa = ((bx - qx) * (cy - qy) - (cx - qx) * (by - qy)) / area;
                const float wb = ((cx - qx) * (ay - qy) - (ax - qx) * (cy - qy)) / area;
                const float wc = 1.0f - wa - wb;
                if (wa < -1e-4f || wb < -1e-4f || wc < -1e-4f) continue;
                const float z = wa * positions(a, 2) + wb * positions(b, 2) + wc * positions(c, 2);
                put(x, y, z, wa >= wb && wa >= wc ? a : (wb >= wc ? b : c));
            }
        }
    }
    if (faces.rows() == 0) {  // a point cloud: 2 x 2 splats
        for (Eigen::Index v = 0; v < positions.rows(); ++v) {
            if (positions(v, 2) > cut) continue;
            const int x = static_cast<int>(px(static_cast<int>(v)));
            const int y = static_cast<int>(py(static_cast<int>(v)));
            for (int dy = 0; dy < 2; ++dy)
                for (int dx = 0; dx < 2; ++dx)
                    if (x + dx < f.width && y + dy < f.height)
                        put(x + dx, y + dy, positions(v, 2), static_cast<int>(v));
        }
    }
    return img;
}

void WriteRgbPng(const std::string& path, const Rgb8Image& image) {
    if (image.width <= 0 || image.height <= 0) throw core::FileError(path, "image", "empty image");
    const std::string tmp = path + ".tmp";
    FILE* fp = std::fopen(tmp.c_str(), "wb");
    if (!fp) throw core::FileError(path, "file", "cannot open for writing");
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
    png_infop info = png ? png_create_info_struct(png) : nullptr;
    if (!png || !info || setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        std::fclose(fp);
        std::filesystem::remove(tmp);
        throw core::FileError(path, "png", "libpng failed to write the image");
    }
    png_init_io(png, fp);
    png_set_IHDR(png, info, static_cast<png_uint_32>(image.width),
                 static_cast<png_uint_32>(image.height), 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (int y = 0; y < image.height; ++y) {
        png_write_row(png, const_cast<png_bytep>(image.rgb.data() +
                                                 static_cast<size_t>(y) * image.width * 3));
    }
    png_write_end(png, nullptr);
    png_destroy_write_struct(&png, &info);
    if (std::fclose(fp) != 0) throw core::FileError(path, "file", "write failed");
    std::filesystem::rename(tmp, path);
}

Rgb8Image ReadRgbPng(const std::string& path) {
    png_image im{};
    im.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&im, path.c_str()))
        throw core::FileError(path, "png", "not a readable PNG");
    im.format = PNG_FORMAT_RGB;
    Rgb8Image out;
    out.width = static_cast<int>(im.width);
    out.height = static_cast<int>(im.height);
    out.rgb.resize(PNG_IMAGE_SIZE(im));
    if (!png_image_finish_read(&im, nullptr, out.rgb.data(), 0, nullptr)) {
        png_image_free(&im);
        throw core::FileError(path, "png", "cannot decode the image");
    }
    return out;
}

}  // namespace utto::render
