#include "utto/recon/fragment_registration.hpp"

#include <omp.h>
#include <open3d/geometry/KDTreeSearchParam.h>
#include <open3d/geometry/PointCloud.h>
#include <open3d/pipelines/registration/CorrespondenceChecker.h>
#include <open3d/pipelines/registration/Feature.h>
#include <open3d/pipelines/registration/GlobalOptimization.h>
#include <open3d/pipelines/registration/PoseGraph.h>
#include <open3d/pipelines/registration/Registration.h>
#include <open3d/pipelines/registration/TransformationEstimation.h>
#include <open3d/utility/Logging.h>
#include <open3d/utility/Random.h>

#include <cstdlib>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>

#include "open3d_bridge.hpp"
#include "utto/core/error.hpp"

namespace utto::recon {

namespace o3g = open3d::geometry;
namespace o3r = open3d::pipelines::registration;

namespace {

// Open3D's registration runs OpenMP loops whose per-thread results are merged in the order the
// threads arrive (RANSAC's draws from one shared generator, ICP's sums of normal equations): with
// more than one OpenMP thread two runs on the same input give poses that differ in the last bits,
// and the re-integrated mesh with them. One OpenMP thread makes the poses depend on the input
// alone, whatever --threads is (docs/reliability.md#determinism). Open3D sizes its parallel
// regions from OMP_NUM_THREADS when that is set (and from the core count otherwise), so both the
// variable and the runtime's setting are pinned while registration runs, then restored.
class SingleOpenMpThread {
  public:
    SingleOpenMpThread() : threads_(omp_get_max_threads()) {
        if (const char* v = std::getenv("OMP_NUM_THREADS")) variable_ = std::string(v);
        ::setenv("OMP_NUM_THREADS", "1", 1);
        omp_set_num_threads(1);
    }
    ~SingleOpenMpThread() {
        omp_set_num_threads(threads_);
        if (variable_)
            ::setenv("OMP_NUM_THREADS", variable_->c_str(), 1);
        else
            ::unsetenv("OMP_NUM_THREADS");
    }
    SingleOpenMpThread(const SingleOpenMpThread&) = delete;
    SingleOpenMpThread& operator=(const SingleOpenMpThread&) = delete;

  private:
    int threads_;
    std::optional<std::string> variable_;
};

struct Prepared {
    std::shared_ptr<o3g::PointCloud> fine;    ///< for ICP
    std::shared_ptr<o3g::PointCloud> coarse;  ///< for FPFH + RANSAC
    std::shared_ptr<o3r::Feature> fpfh;
};

Prepared Prepare(const core::Scene& s, const FragmentConfig& cfg) {
    Prepared p;
    if (s.positions.rows() < 100) {  // a fragment whose frames were (nearly) all lost
        p.fine = std::make_shared<o3g::PointCloud>();
        p.coarse = std::make_shared<o3g::PointCloud>();
        p.fpfh = std::make_shared<o3r::Feature>();
        return p;
    }
    o3g::PointCloud pc;
    pc.points_.reserve(static_cast<size_t>(s.positions.rows()));
    for (Eigen::Index i = 0; i < s.positions.rows(); ++i) {
        pc.points_.push_back(s.positions.row(i).transpose().cast<double>());
        if (s.HasNormals()) pc.normals_.push_back(s.normals.row(i).transpose().cast<double>());
    }
    if (!pc.HasNormals())
        pc.EstimateNormals(o3g::KDTreeSearchParamHybrid(cfg.registration_voxel, 30));
    p.fine = pc.VoxelDownSample(cfg.icp_distances.back());
    p.fine->NormalizeNormals();
    p.coarse = pc.VoxelDownSample(cfg.registration_voxel);
    p.coarse->NormalizeNormals();
    // A fragment whose frames were (nearly) all lost: no features (the pair keeps odometry);
    // Open3D 0.16 FPFH also crashes on such tiny clouds.
    if (p.coarse->points_.size() < 100 || !p.coarse->HasNormals()) {
        p.fpfh = std::make_shared<o3r::Feature>();
        return p;
    }
    p.fpfh = o3r::ComputeFPFHFeature(*p.coarse,
                                     o3g::KDTreeSearchParamHybrid(cfg.registration_voxel * 5, 100));
    return p;
}

/// Multi-scale point-to-plane ICP of source onto target from `init`; returns the finest result.
o3r::RegistrationResult MultiScaleIcp(const Prepared& src, const Prepared& dst,
                                      const Eigen::Matrix4d& init, const FragmentConfig& cfg) {
    Eigen::Matrix4d t = init;
    o3r::RegistrationResult result(t);
    for (double d : cfg.icp_distances) {
        result = o3r::RegistrationICP(*src.fine, *dst.fine, d, t,
                                      o3r::TransformationEstimationPointToPlane(),
                                      o3r::ICPConvergenceCriteria(1e-6, 1e-6, 20));
        t = result.transformation_;
    }
    return result;
}

struct Edge {
    int source, target;
    Eigen::Matrix4d transformation;
    bool uncertain;
};

o3r::PoseGraph BuildGraph(const std::vector<Prepared>& prepared,
                          const std::vector<Eigen::Isometry3d>& poses,
                          const std::vector<Edge>& edges, const FragmentConfig& cfg) {
    o3r::PoseGraph graph;
    for (const auto& p : poses) graph.nodes_.emplace_back(p.matrix());
    for (const Edge& e : edges) {
        Eigen::Matrix6d info =
            o3r::GetInformationMatrixFromPointClouds(*prepared[static_cast<size_t>(e.source)].fine,
                                                     *prepared[static_cast<size_t>(e.target)].fine,
                                                     cfg.icp_distances.back(), e.transformation);
        if (!(info.trace() > 0))
            info = Eigen::Matrix6d::Identity();  // an empty fragment: a weak edge
        graph.edges_.emplace_back(e.source, e.target, e.transformation, info, e.uncertain, 1.0);
    }
    return graph;
}

void Optimise(o3r::PoseGraph& graph, const FragmentConfig& cfg) {
    o3r::GlobalOptimization(
        graph, o3r::GlobalOptimizationLevenbergMarquardt(),
        o3r::GlobalOptimizationConvergenceCriteria(),
        o3r::GlobalOptimizationOption(cfg.icp_distances.back(), cfg.edge_prune_threshold,
                                      cfg.preference_loop_closure, 0));
}

}  // namespace

namespace {

std::vector<Eigen::Isometry3d> OptimisePoses(const std::vector<core::Scene>& clouds,
                                             const std::vector<Eigen::Isometry3d>& initial,
                                             const FragmentConfig& config,
                                             PoseGraphSummary& summary) {
    config.Validate();
    summary = PoseGraphSummary{};
    summary.fragments = static_cast<int>(clouds.size());
    if (clouds.size() != initial.size())
        throw core::Error("OptimiseFragmentPoses: clouds and poses differ in number");
    if (clouds.size() < 2) return initial;
    open3d::utility::SetVerbosityLevel(open3d::utility::VerbosityLevel::Error);
    open3d::utility::random::Seed(config.seed);
    std::vector<Prepared> prepared;
    for (const core::Scene& s : clouds) prepared.push_back(Prepare(s, config));
    const int n = static_cast<int>(clouds.size());

    // Tracked odometry from fragment i to fragment j, and whether an ICP result stays within the
    // correction bound of it: over one fragment the tracker drifts by centimetres, while ICP
    // between two fragments can slide along a direction their overlap leaves free (SynthRooms
    // seed 97: 55 cm at frame 200, a 2.3 cm ATE without fragments turned into 25.9 cm).
    const auto tracked = [&](int i, int j) {
        return Eigen::Matrix4d(
            (initial[static_cast<size_t>(j)].inverse() * initial[static_cast<size_t>(i)]).matrix());
    };
    // Whether an edge takes ICP's result `r` for the pair i -> j: enough overlap, and for odometry
    // a correction within the bound (a refusal is counted).
    const auto takes = [&](const o3r::RegistrationResult& r, int i, int j, bool odometry) {
        if (!(r.fitness_ > 0.05)) return false;
        if (!odometry) return true;
        const Eigen::Matrix4d d = tracked(i, j).inverse() * r.transformation_;
        const double angle = Eigen::AngleAxisd(Eigen::Matrix3d(d.topLeftCorner<3, 3>())).angle();
        const bool near = d.topRightCorner<3, 1>().norm() <= config.odometry_max_correction_m &&
                          angle <= config.odometry_max_correction_deg * std::numbers::pi / 180.0;
        summary.odometry_corrections_refused += near ? 0 : 1;
        return near;
    };
    std::vector<Edge> edges;
    for (int i = 0; i < n; ++i) {
        for (int j = i + 1; j < n; ++j) {
            const auto& src = prepared[static_cast<size_t>(i)];
            const auto& dst = prepared[static_cast<size_t>(j)];
            // Maps points of fragment i into fragment j: T = pose_j^-1 pose_i (Open3D's
            // convention).
            const Eigen::Matrix4d odo = tracked(i, j);
            if (src.fine->points_.size() < 100 || dst.fine->points_.size() < 100) {
                if (j == i + 1) {  // keep the chain connected: the tracked odometry as it is
                    edges.push_back({i, j, odo, false});
                    ++summary.odometry_edges;
                }
                continue;
            }
            if (j == i + 1) {
                const auto r = MultiScaleIcp(src, dst, odo, config);
                edges.push_back(
                    {i, j, takes(r, i, j, true) ? Eigen::Matrix4d(r.transformation_) : odo, false});
                ++summary.odometry_edges;
                continue;
            }
            o3r::CorrespondenceCheckerBasedOnEdgeLength length_check(0.9);
            o3r::CorrespondenceCheckerBasedOnDistance distance_check(config.registration_voxel *
                                                                     1.5);
            const auto coarse = o3r::RegistrationRANSACBasedOnFeatureMatching(
                *src.coarse, *dst.coarse, *src.fpfh, *dst.fpfh, true,
                config.registration_voxel * 1.5, o3r::TransformationEstimationPointToPoint(false),
                3, {length_check, distance_check},
                o3r::RANSACConvergenceCriteria(config.ransac_iterations, config.ransac_confidence));
            if (coarse.fitness_ <= 0) continue;
            const auto fine = MultiScaleIcp(src, dst, coarse.transformation_, config);
            if (fine.fitness_ < config.loop_min_fitness) continue;
            edges.push_back({i, j, Eigen::Matrix4d(fine.transformation_), true});
            ++summary.loop_candidates;
        }
    }
    std::vector<Eigen::Isometry3d> poses = initial;
    o3r::PoseGraph graph = BuildGraph(prepared, poses, edges, config);
    Optimise(graph, config);
    for (int i = 0; i < n; ++i)
        poses[static_cast<size_t>(i)].matrix() = graph.nodes_[static_cast<size_t>(i)].pose_;

    // Refinement: re-register every surviving edge from the optimised poses, optimise again.
    std::vector<Edge> refined;
    for (const auto& e : graph.edges_) {
        const Eigen::Matrix4d init = (poses[static_cast<size_t>(e.target_node_id_)].inverse() *
                                      poses[static_cast<size_t>(e.source_node_id_)])
                                         .matrix();
        const auto r =
            MultiScaleIcp(prepared[static_cast<size_t>(e.source_node_id_)],
                          prepared[static_cast<size_t>(e.target_node_id_)], init, config);
        const int si = e.source_node_id_, ti = e.target_node_id_;
        const Eigen::Matrix4d fallback = e.uncertain_ ? init : tracked(si, ti);
        refined.push_back(
            {si, ti,
             takes(r, si, ti, !e.uncertain_) ? Eigen::Matrix4d(r.transformation_) : fallback,
             e.uncertain_});
    }
    graph = BuildGraph(prepared, poses, refined, config);
    Optimise(graph, config);
    for (const auto& e : graph.edges_) summary.loop_edges_kept += e.uncertain_ ? 1 : 0;
    for (int i = 0; i < n; ++i)
        poses[static_cast<size_t>(i)].matrix() = graph.nodes_[static_cast<size_t>(i)].pose_;
    return poses;
}

}  // namespace

namespace open3d_bridge {

std::vector<Pose> OptimiseFragmentPoses(const std::vector<Cloud>& clouds,
                                        const std::vector<Pose>& initial,
                                        const FragmentConfig& config, PoseGraphSummary& summary) {
    std::vector<core::Scene> scenes(clouds.size());
    for (size_t i = 0; i < clouds.size(); ++i) {
        scenes[i].positions =
            Eigen::Map<const core::Points3f>(clouds[i].positions, clouds[i].rows, 3);
        if (clouds[i].normals)
            scenes[i].normals =
                Eigen::Map<const core::Points3f>(clouds[i].normals, clouds[i].rows, 3);
    }
    std::vector<Eigen::Isometry3d> poses(initial.size());
    for (size_t i = 0; i < initial.size(); ++i)
        poses[i].matrix() = Eigen::Map<const Eigen::Matrix4d>(initial[i].data());
    const SingleOpenMpThread one_thread;
    const std::vector<Eigen::Isometry3d> optimised = OptimisePoses(scenes, poses, config, summary);
    std::vector<Pose> out(optimised.size());
    for (size_t i = 0; i < optimised.size(); ++i)
        Eigen::Map<Eigen::Matrix4d>(out[i].data()) = optimised[i].matrix();
    return out;
}

}  // namespace open3d_bridge
}  // namespace utto::recon
