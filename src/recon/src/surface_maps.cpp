#include "utto/recon/surface_maps.hpp"

#include <tbb/parallel_for.h>

#include <cmath>
#include <limits>

namespace utto::recon {

DepthImage DownsampleDepth(const DepthImage& depth, float max_diff) {
    DepthImage out;
    out.width = depth.width / 2;
    out.height = depth.height / 2;
    out.depth.assign(static_cast<size_t>(out.width) * out.height, 0.0f);
    tbb::parallel_for(0, out.height, [&](int y) {
        for (int x = 0; x < out.width; ++x) {
            // The reference is the block's lower median, not its first pixel: a first-pixel
            // reference hands a depth edge's block to the surface in its top-left corner, which
            // shifts every silhouette by half a fine pixel right and down (a tracking bias).
            float vals[4];
            int m = 0;
            for (int c = 0; c < 4; ++c) {
                float d = depth.At(2 * x + (c & 1), 2 * y + (c >> 1));
                if (!(d > 0)) continue;
                int p = m++;  // insertion sort of at most four values
                for (; p > 0 && vals[p - 1] > d; --p) vals[p] = vals[p - 1];
                vals[p] = d;
            }
            const float ref = m > 0 ? vals[(m - 1) / 2] : 0.0f;
            float sum = 0;
            int n = 0;
            for (int c = 0; c < m; ++c) {
                if (std::abs(vals[c] - ref) > max_diff) continue;
                sum += vals[c];
                ++n;
            }
            out.depth[static_cast<size_t>(y) * out.width + x] =
                n > 0 ? sum / static_cast<float>(n) : 0.0f;
        }
    });
    return out;
}

DepthImage BilateralFilterDepth(const DepthImage& depth, int radius, float sigma_px,
                                float sigma_depth) {
    DepthImage out = depth;
    const float inv_s = -0.5f / (sigma_px * sigma_px), inv_d = -0.5f / (sigma_depth * sigma_depth);
    std::vector<float> spatial(static_cast<size_t>((2 * radius + 1) * (2 * radius + 1)));
    for (int dy = -radius; dy <= radius; ++dy)
        for (int dx = -radius; dx <= radius; ++dx)
            spatial[static_cast<size_t>((dy + radius) * (2 * radius + 1) + dx + radius)] =
                std::exp(static_cast<float>(dx * dx + dy * dy) * inv_s);
    tbb::parallel_for(0, depth.height, [&](int y) {
        for (int x = 0; x < depth.width; ++x) {
            const float c = depth.At(x, y);
            if (c <= 0) continue;
            float sum = 0, wsum = 0;
            for (int dy = -radius; dy <= radius; ++dy) {
                const int yy = y + dy;
                if (yy < 0 || yy >= depth.height) continue;
                for (int dx = -radius; dx <= radius; ++dx) {
                    const int xx = x + dx;
                    if (xx < 0 || xx >= depth.width) continue;
                    const float d = depth.At(xx, yy);
                    if (d <= 0) continue;
                    const float w = spatial[static_cast<size_t>((dy + radius) * (2 * radius + 1) +
                                                                dx + radius)] *
                                    std::exp((d - c) * (d - c) * inv_d);
                    sum += w * d;
                    wsum += w;
                }
            }
            out.depth[static_cast<size_t>(y) * depth.width + x] = sum / wsum;
        }
    });
    return out;
}

void ComputeNormals(SurfaceMap& map, const Eigen::Vector3f& eye) {
    const float nan = std::numeric_limits<float>::quiet_NaN();
    const int w = map.width, h = map.height;
    map.normals.assign(map.vertices.size(), Eigen::Vector3f::Constant(nan));
    tbb::parallel_for(1, h - 1, [&](int y) {
        for (int x = 1; x < w - 1; ++x) {
            const size_t i = static_cast<size_t>(y) * w + x;
            const Eigen::Vector3f& c = map.vertices[i];
            const Eigen::Vector3f& l = map.vertices[i - 1];
            const Eigen::Vector3f& r = map.vertices[i + 1];
            const Eigen::Vector3f& t = map.vertices[i - w];
            const Eigen::Vector3f& b = map.vertices[i + w];
            if (std::isnan(c.x()) || std::isnan(l.x()) || std::isnan(r.x()) || std::isnan(t.x()) ||
                std::isnan(b.x()))
                continue;
            Eigen::Vector3f n = (r - l).cross(b - t);
            const float len = n.norm();
            if (!(len > 0)) continue;
            n /= len;
            if (n.dot(eye - c) < 0) n = -n;
            map.normals[i] = n;
        }
    });
}

SurfaceMap DepthToSurface(const DepthImage& depth, const Intrinsics& k) {
    SurfaceMap map;
    map.width = depth.width;
    map.height = depth.height;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    map.vertices.assign(depth.depth.size(), Eigen::Vector3f::Constant(nan));
    const float ifx = static_cast<float>(1.0 / k.fx), ify = static_cast<float>(1.0 / k.fy);
    const float cx = static_cast<float>(k.cx), cy = static_cast<float>(k.cy);
    for (int y = 0; y < depth.height; ++y) {
        for (int x = 0; x < depth.width; ++x) {
            const float d = depth.At(x, y);
            if (d <= 0) continue;
            map.vertices[static_cast<size_t>(y) * depth.width + x] = Eigen::Vector3f(
                (static_cast<float>(x) - cx) * ifx * d, (static_cast<float>(y) - cy) * ify * d, d);
        }
    }
    ComputeNormals(map, Eigen::Vector3f::Zero());
    return map;
}

SurfaceMap DownsampleSurface(const SurfaceMap& map) {
    SurfaceMap out;
    out.width = map.width / 2;
    out.height = map.height / 2;
    const float nan = std::numeric_limits<float>::quiet_NaN();
    out.vertices.assign(static_cast<size_t>(out.width) * out.height,
                        Eigen::Vector3f::Constant(nan));
    out.normals = out.vertices;
    const bool smooth = map.smooth_normals.size() == map.normals.size();
    if (smooth) out.smooth_normals = out.vertices;
    tbb::parallel_for(0, out.height, [&](int y) {
        for (int x = 0; x < out.width; ++x) {
            Eigen::Vector3f v = Eigen::Vector3f::Zero(), n = Eigen::Vector3f::Zero(),
                            sn = Eigen::Vector3f::Zero();
            // The reference is the block's medoid, not its first valid vertex (which would hand
            // edge blocks to the surface in the top-left corner; see DownsampleDepth).
            size_t idx[4];
            int m = 0;
            for (int c = 0; c < 4; ++c) {
                const size_t i =
                    static_cast<size_t>(2 * y + (c >> 1)) * map.width + 2 * x + (c & 1);
                if (map.Valid(i)) idx[m++] = i;
            }
            Eigen::Vector3f ref = Eigen::Vector3f::Zero();
            float best = std::numeric_limits<float>::infinity();
            for (int a = 0; a < m; ++a) {
                float cost = 0;
                for (int b = 0; b < m; ++b)
                    cost += (map.vertices[idx[a]] - map.vertices[idx[b]]).squaredNorm();
                if (cost < best) {
                    best = cost;
                    ref = map.vertices[idx[a]];
                }
            }
            int cnt = 0;
            for (int c = 0; c < m; ++c) {
                const size_t i = idx[c];
                if ((map.vertices[i] - ref).squaredNorm() > 0.03f * 0.03f) continue;
                v += map.vertices[i];
                n += map.normals[i];
                if (smooth) sn += map.smooth_normals[i];
                ++cnt;
            }
            if (cnt == 0 || !(n.norm() > 0)) continue;
            const size_t o = static_cast<size_t>(y) * out.width + x;
            out.vertices[o] = v / static_cast<float>(cnt);
            out.normals[o] = n.normalized();
            if (smooth) out.smooth_normals[o] = sn.norm() > 0 ? sn.normalized() : out.normals[o];
        }
    });
    return out;
}

}  // namespace utto::recon
