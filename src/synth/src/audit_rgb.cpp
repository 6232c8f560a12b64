#include "utto/synth/audit_rgb.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include "utto/core/error.hpp"
#include "utto/core/random.hpp"

namespace utto::synth {

render::PinholeIntrinsics AuditRgbIntrinsics(const render::PinholeIntrinsics& depth) {
    return depth.Resized(2 * depth.width, 2 * depth.height);
}

render::Rgb8Image RenderAuditRgb(const Room& room, const render::DepthRenderer& renderer,
                                 const Eigen::Isometry3d& pose,
                                 const render::PinholeIntrinsics& intrinsics, int samples) {
    if (samples < 1 || samples > 4)
        throw core::ConfigError("audit RGB: samples = " + std::to_string(samples) +
                                ": must be in [1, 4]");
    const int kSamples = samples;
    const render::PinholeIntrinsics k2 =
        intrinsics.Resized(kSamples * intrinsics.width, kSamples * intrinsics.height);
    const render::DepthFrame f = renderer.Render(pose, k2);
    std::map<int, const TextItem*> items;
    for (const TextItem& t : room.text_items) items[t.instance] = &t;
    auto albedo = [&](int instance) {
        const uint64_t h = core::Mix64(static_cast<uint64_t>(instance) * 0x9E3779B97F4A7C15ULL);
        return std::array<double, 3>{90.0 + double(h & 0x7F), 90.0 + double((h >> 8) & 0x7F),
                                     90.0 + double((h >> 16) & 0x7F)};
    };
    render::Rgb8Image out;
    out.width = intrinsics.width;
    out.height = intrinsics.height;
    out.rgb.assign(static_cast<size_t>(out.width) * static_cast<size_t>(out.height) * 3, 0);
    std::vector<double> sum(out.rgb.size(), 0.0);
    for (int v = 0; v < f.height; ++v) {
        for (int u = 0; u < f.width; ++u) {
            const size_t i = static_cast<size_t>(v) * static_cast<size_t>(f.width) + size_t(u);
            std::array<double, 3> c{40.0, 40.0, 44.0};  // nothing hit: a dark background
            if (f.depth[i] > 0.0f) {
                const double shade = 0.35 + 0.65 * double(f.cos_incidence[i]);
                std::array<double, 3> a = albedo(f.instance[i]);
                if (const auto it = items.find(f.instance[i]); it != items.end()) {
                    const double z = f.depth[i];
                    const Eigen::Vector3d ray((u - k2.cx) / k2.fx, (v - k2.cy) / k2.fy, 1.0);
                    const std::array<uint8_t, 3> rgb = it->second->ColourAt(pose * (z * ray));
                    a = {double(rgb[0]), double(rgb[1]), double(rgb[2])};
                }
                for (int ch = 0; ch < 3; ++ch) c[size_t(ch)] = a[size_t(ch)] * shade;
            }
            const size_t o = (static_cast<size_t>(v / kSamples) * size_t(out.width) +
                              static_cast<size_t>(u / kSamples)) *
                             3;
            for (int ch = 0; ch < 3; ++ch) sum[o + size_t(ch)] += c[size_t(ch)];
        }
    }
    for (size_t i = 0; i < sum.size(); ++i)
        out.rgb[i] = static_cast<uint8_t>(
            std::clamp(std::lround(sum[i] / double(kSamples * kSamples)), 0L, 255L));
    return out;
}

}  // namespace utto::synth
