// FragmentConfig's and PoseGraphSummary's members: compiled into utto_recon and into the Open3D
// plugin module (which validates the configuration it is given), each its own copy.
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "utto/core/error.hpp"
#include "utto/recon/fragment_registration.hpp"

namespace utto::recon {

void FragmentConfig::Validate() const {
    if (frames_per_fragment < 2)
        throw core::ConfigError("fragments.frames_per_fragment = " +
                                std::to_string(frames_per_fragment) + ": must be >= 2");
    if (!(fragment_voxel > 0)) throw core::ConfigError("fragments.fragment_voxel: must be > 0");
    if (!(registration_voxel > 0))
        throw core::ConfigError("fragments.registration_voxel: must be > 0");
    if (icp_distances.empty())
        throw core::ConfigError("fragments.icp_distances: must name at least one scale");
    for (double d : icp_distances)
        if (!(d > 0))
            throw core::ConfigError("fragments.icp_distances: every distance must be > 0");
    if (loop_min_fitness < 0 || loop_min_fitness > 1)
        throw core::ConfigError("fragments.loop_min_fitness: must be in [0, 1]");
    if (ransac_iterations < 1) throw core::ConfigError("fragments.ransac_iterations: must be >= 1");
    if (!(odometry_max_correction_m > 0))
        throw core::ConfigError("fragments.odometry_max_correction_m: must be > 0");
    if (!(odometry_max_correction_deg > 0))
        throw core::ConfigError("fragments.odometry_max_correction_deg: must be > 0");
}

nlohmann::json FragmentConfig::ToJson() const {
    return {{"frames_per_fragment", frames_per_fragment},
            {"fragment_voxel", fragment_voxel},
            {"registration_voxel", registration_voxel},
            {"icp_distances", icp_distances},
            {"loop_min_fitness", loop_min_fitness},
            {"ransac_iterations", ransac_iterations},
            {"ransac_confidence", ransac_confidence},
            {"edge_prune_threshold", edge_prune_threshold},
            {"preference_loop_closure", preference_loop_closure},
            {"seed", seed},
            {"odometry_max_correction_m", odometry_max_correction_m},
            {"odometry_max_correction_deg", odometry_max_correction_deg}};
}

nlohmann::json PoseGraphSummary::ToJson() const {
    return {{"fragments", fragments},
            {"odometry_edges", odometry_edges},
            {"odometry_corrections_refused", odometry_corrections_refused},
            {"loop_candidates", loop_candidates},
            {"loop_edges_kept", loop_edges_kept}};
}

std::string PoseGraphSummary::BriefReport() const {
    std::ostringstream s;
    s << fragments << " fragments, " << odometry_edges << " odometry edges, " << loop_edges_kept
      << "/" << loop_candidates << " loop closures kept";
    if (!message.empty()) s << " (" << message << ")";
    return s.str();
}

}  // namespace utto::recon
