// OptimiseFragmentPoses, host side: converts to the plain arrays of the Open3D boundary
// (open3d_bridge.hpp) and back.
#include <algorithm>

#include "open3d_bridge.hpp"
#include "utto/recon/fragment_registration.hpp"

namespace utto::recon {

std::vector<Eigen::Isometry3d> OptimiseFragmentPoses(const std::vector<core::Scene>& clouds,
                                                     const std::vector<Eigen::Isometry3d>& initial,
                                                     const FragmentConfig& config,
                                                     PoseGraphSummary& summary) {
    std::vector<open3d_bridge::Cloud> plain_clouds;
    plain_clouds.reserve(clouds.size());
    for (const core::Scene& s : clouds) {
        plain_clouds.push_back({s.positions.data(), s.HasNormals() ? s.normals.data() : nullptr,
                                static_cast<int64_t>(s.positions.rows())});
    }
    std::vector<open3d_bridge::Pose> plain_initial(initial.size());
    for (size_t i = 0; i < initial.size(); ++i)
        std::copy_n(initial[i].matrix().data(), 16, plain_initial[i].data());
    const std::vector<open3d_bridge::Pose> optimised =
        open3d_bridge::Load().optimise_fragment_poses(plain_clouds, plain_initial, config, summary);
    std::vector<Eigen::Isometry3d> poses(optimised.size());
    for (size_t i = 0; i < optimised.size(); ++i)
        std::copy_n(optimised[i].data(), 16, poses[i].matrix().data());
    return poses;
}

}  // namespace utto::recon
