#pragma once
// Ground-truth 2D label maps of a labelled mesh along camera poses, for the fusion tests and
// benchmark: per pixel the class index (in a label set) of the face the ray hits.

#include <Eigen/Geometry>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "utto/eval/label_set.hpp"
#include "utto/recon/camera.hpp"
#include "utto/recon/io/png16.hpp"
#include "utto/render/depth_renderer.hpp"

namespace utto::testing {

/// The renderer's camera for a depth camera's intrinsics.
inline render::PinholeIntrinsics AsPinhole(const recon::Intrinsics& k) {
    render::PinholeIntrinsics p;
    p.width = k.width;
    p.height = k.height;
    p.fx = k.fx;
    p.fy = k.fy;
    p.cx = k.cx;
    p.cy = k.cy;
    return p;
}

/// Writes DIR/{f}.png for every pose f: 16-bit class indices of `set` (65535 where no face was hit
/// or its label is not in the set) of the width x height rendering of `mesh` (face scalar
/// "label"), with the depth camera `depth_k` resized; `corrupt` of the pixels are then replaced by
/// a class drawn uniformly (seeded).
inline void WriteLabelMaps(const core::Scene& mesh, const std::vector<Eigen::Matrix4d>& poses,
                           const recon::Intrinsics& depth_k, int width, int height,
                           const eval::LabelSet& set, const std::filesystem::path& dir,
                           double corrupt = 0.0, uint32_t seed = 1) {
    std::filesystem::create_directories(dir);
    const render::DepthRenderer renderer(mesh);
    const render::PinholeIntrinsics k = AsPinhole(depth_k).Resized(width, height);
    const std::vector<int> index = set.IndexTable();
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> coin(0.0, 1.0);
    std::uniform_int_distribution<int> any(0, set.NumClasses() - 1);
    for (size_t f = 0; f < poses.size(); ++f) {
        const render::DepthFrame frame = renderer.Render(Eigen::Isometry3d(poses[f]), k);
        recon::io::Image16 img;
        img.width = width;
        img.height = height;
        img.pixels.resize(static_cast<size_t>(width) * static_cast<size_t>(height));
        for (size_t i = 0; i < img.pixels.size(); ++i) {
            const int l = frame.label[i];
            const int c = frame.depth[i] > 0 && l >= 0 && l < static_cast<int>(index.size())
                              ? index[static_cast<size_t>(l)]
                              : -1;
            img.pixels[i] = c < 0 ? 65535 : static_cast<uint16_t>(c);
            const double draw = coin(rng);
            const int random_class = any(rng);
            if (draw < corrupt) img.pixels[i] = static_cast<uint16_t>(random_class);
        }
        recon::io::WritePng16((dir / (std::to_string(f) + ".png")).string(), img);
    }
}

}  // namespace utto::testing
