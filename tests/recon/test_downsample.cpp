// Pyramid downsampling must not move silhouettes: 2x2 blocks handed to the surface in their
// top-left pixel (a cause of tracking drift on SynthRooms) shift every depth edge by half a fine
// pixel right and down in the tracking image but not in the ray-cast model.
#include <gtest/gtest.h>

#include <cmath>

#include "utto/recon/surface_maps.hpp"

using namespace utto::recon;

namespace {

// A near square (1 m) in front of a far wall (3 m); its edges fall inside 2x2 blocks.
DepthImage SquareOnWall(int w, int h, int x0, int x1, int y0, int y1) {
    DepthImage d{w, h, std::vector<float>(static_cast<size_t>(w) * h, 3.0f)};
    for (int y = y0; y < y1; ++y)
        for (int x = x0; x < x1; ++x) d.depth[static_cast<size_t>(y) * w + x] = 1.0f;
    return d;
}

// Centroid of the near pixels in units of the fine image, pixel centres at (2x + 0.5, 2y + 0.5)
// for a coarse pixel (x, y).
Eigen::Vector2d NearCentroid(const DepthImage& d, double scale) {
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    double n = 0;
    for (int y = 0; y < d.height; ++y)
        for (int x = 0; x < d.width; ++x)
            if (d.At(x, y) > 0 && d.At(x, y) < 2.0f) {
                c += Eigen::Vector2d(scale * (x + 0.5) - 0.5, scale * (y + 0.5) - 0.5);
                n += 1;
            }
    return c / n;
}

}  // namespace

// The old first-pixel reference moved this square's centroid by (+1, +1) fine pixels at offset 0
// (every edge falls inside a block, and each block went to its top-left pixel's surface).
TEST(Downsample, DepthEdgesStayInPlace) {
    for (int off : {0, 1}) {
        const DepthImage fine = SquareOnWall(64, 48, 21 + off, 41 + off, 13 + off, 31 + off);
        const Eigen::Vector2d c0 = NearCentroid(fine, 1.0);
        const DepthImage coarse = DownsampleDepth(fine);
        const Eigen::Vector2d c1 = NearCentroid(coarse, 2.0);
        EXPECT_LT((c1 - c0).norm(), 0.3) << "offset " << off << ": " << (c1 - c0).transpose();
        // Depths are not mixed across the edge.
        for (float z : coarse.depth)
            EXPECT_TRUE(std::abs(z - 1.0f) < 1e-6f || std::abs(z - 3.0f) < 1e-6f) << z;
    }
}

TEST(Downsample, SurfaceEdgesStayInPlace) {
    const Intrinsics k{60.0, 60.0, 31.5, 23.5, 64, 48};
    const DepthImage fine = SquareOnWall(64, 48, 21, 41, 13, 31);
    const SurfaceMap map = DepthToSurface(fine, k);
    const SurfaceMap coarse = DownsampleSurface(map);
    // The near square in the coarse map: centroid of its vertices' x, y over valid near pixels,
    // against the fine map's (both metric, camera frame).
    const auto centroid = [](const SurfaceMap& m) {
        Eigen::Vector2d c = Eigen::Vector2d::Zero();
        double n = 0;
        for (size_t i = 0; i < m.vertices.size(); ++i)
            if (m.Valid(i) && m.vertices[i].z() < 2.0f) {
                c += m.vertices[i].head<2>().cast<double>();
                n += 1;
            }
        return Eigen::Vector2d(c / n);
    };
    const Eigen::Vector2d c0 = centroid(map), c1 = centroid(coarse);
    // A fine pixel at 1 m is 17 mm; the old first-vertex reference moved the square by 22 mm,
    // the medoid reference keeps it within 3 mm.
    EXPECT_LT((c1 - c0).norm(), 0.003) << (c1 - c0).transpose();
}
