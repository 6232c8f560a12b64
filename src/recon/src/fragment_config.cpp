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
    if (loop_search != "spatial" && loop_search != "all")
        throw core::ConfigError("fragments.loop_search = '" + loop_search +
                                "': expected spatial or all");
    if (!(loop_cell > 0)) throw core::ConfigError("fragments.loop_cell: must be > 0");
    if (!(loop_min_overlap > 0 && loop_min_overlap <= 1))
        throw core::ConfigError("fragments.loop_min_overlap: must be in (0, 1]");
    if (loop_max_partners < 1) throw core::ConfigError("fragments.loop_max_partners: must be >= 1");
    if (!(loop_max_correction_m > 0))
        throw core::ConfigError("fragments.loop_max_correction_m: must be > 0");
    if (!(loop_max_correction_deg > 0))
        throw core::ConfigError("fragments.loop_max_correction_deg: must be > 0");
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
            {"loop_search", loop_search},
            {"loop_cell", loop_cell},
            {"loop_min_overlap", loop_min_overlap},
            {"loop_max_partners", loop_max_partners},
            {"loop_max_correction_m", loop_max_correction_m},
            {"loop_max_correction_deg", loop_max_correction_deg},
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
            {"loop_pairs_tested", loop_pairs_tested},
            {"loop_candidates", loop_candidates},
            {"loop_rejected_fitness", loop_rejected_fitness},
            {"loop_rejected_distance", loop_rejected_distance},
            {"loop_edges_kept", loop_edges_kept},
            {"seconds",
             {{"prepare", seconds_prepare},
              {"odometry", seconds_odometry},
              {"loops", seconds_loops},
              {"optimise", seconds_optimise},
              {"refine", seconds_refine}}}};
}

std::string PoseGraphSummary::BriefReport() const {
    std::ostringstream s;
    s << fragments << " fragments, " << odometry_edges << " odometry edges, " << loop_edges_kept
      << "/" << loop_candidates << " loop closures kept (" << loop_pairs_tested << " pairs tested)";
    if (!message.empty()) s << " (" << message << ")";
    return s.str();
}

}  // namespace utto::recon
