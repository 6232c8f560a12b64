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
#include <tbb/parallel_for.h>

#include <cstdlib>
#include <nlohmann/json.hpp>
#include <numbers>
#include <optional>
#include <sstream>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

#include "open3d_bridge.hpp"
#include "utto/core/error.hpp"
#include "utto/core/stopwatch.hpp"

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

/// Runs f(k) for k in [0, n) side by side on TBB's threads, each call with one OpenMP thread: the
/// OpenMP thread count is a per-thread setting, so SingleOpenMpThread's pin does not reach TBB's
/// workers, whose Open3D loops would otherwise merge partial sums in arrival order.
template <typename F>
void ForEachSingleThreaded(size_t n, const F& f) {
    tbb::parallel_for(size_t{0}, n, [&](size_t k) {
        const int before = omp_get_max_threads();
        omp_set_num_threads(1);
        f(k);
        omp_set_num_threads(before);
    });
}

struct Prepared {
    std::shared_ptr<o3g::PointCloud> fine;    ///< for ICP
    std::shared_ptr<o3g::PointCloud> coarse;  ///< for FPFH + RANSAC
    std::shared_ptr<o3r::Feature> fpfh;
};

Prepared Prepare(const core::Scene& s, const FragmentConfig& cfg, bool features) {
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
    // FPFH only for the all-pairs search, and not for a fragment whose frames were (nearly) all
    // lost (the pair keeps odometry; Open3D 0.16 FPFH also crashes on such tiny clouds).
    if (!features || p.coarse->points_.size() < 100 || !p.coarse->HasNormals()) {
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
    std::vector<Eigen::Matrix6d> info(edges.size());
    ForEachSingleThreaded(edges.size(), [&](size_t k) {
        const Edge& e = edges[k];
        info[k] =
            o3r::GetInformationMatrixFromPointClouds(*prepared[static_cast<size_t>(e.source)].fine,
                                                     *prepared[static_cast<size_t>(e.target)].fine,
                                                     cfg.icp_distances.back(), e.transformation);
        if (!(info[k].trace() > 0))
            info[k] = Eigen::Matrix6d::Identity();  // an empty fragment: a weak edge
    });
    for (size_t k = 0; k < edges.size(); ++k)
        graph.edges_.emplace_back(edges[k].source, edges[k].target, edges[k].transformation,
                                  info[k], edges[k].uncertain, 1.0);
    return graph;
}

void Optimise(o3r::PoseGraph& graph, const FragmentConfig& cfg) {
    o3r::GlobalOptimization(
        graph, o3r::GlobalOptimizationLevenbergMarquardt(),
        o3r::GlobalOptimizationConvergenceCriteria(),
        o3r::GlobalOptimizationOption(cfg.icp_distances.back(), cfg.edge_prune_threshold,
                                      cfg.preference_loop_closure, 0));
}

/// Whether the rigid motion `d` is within `metres` and `degrees`.
bool Within(const Eigen::Matrix4d& d, double metres, double degrees) {
    const double angle = Eigen::AngleAxisd(Eigen::Matrix3d(d.topLeftCorner<3, 3>())).angle();
    return d.topRightCorner<3, 1>().norm() <= metres && angle <= degrees * std::numbers::pi / 180.0;
}

std::vector<std::pair<int, int>> AllPairs(int n) {
    std::vector<std::pair<int, int>> pairs;
    for (int i = 0; i < n; ++i)
        for (int j = i + 2; j < n; ++j) pairs.emplace_back(i, j);
    return pairs;
}

/// Non-adjacent fragment pairs that overlap in space under the tracked poses: each fragment's
/// coarse cloud marks the world cells (loop_cell) it occupies; a pair's overlap is the share of
/// the smaller fragment's cells the other occupies too. Each fragment keeps, of the earlier
/// fragments at or over loop_min_overlap, the best of each visit (a run of consecutive fragments),
/// the loop_max_partners visits of the largest overlap (ties to the earlier fragment). Linear in
/// the fragments where a cell is seen by a bounded number of them: one hash of cells to the
/// fragments occupying them.
std::vector<std::pair<int, int>> SpatialPairs(const std::vector<Prepared>& prepared,
                                              const std::vector<Eigen::Isometry3d>& poses,
                                              const FragmentConfig& cfg) {
    const auto n = static_cast<int>(prepared.size());
    std::unordered_map<int64_t, std::vector<int>> owners;
    std::vector<int> cells(static_cast<size_t>(n), 0);
    for (int f = 0; f < n; ++f) {
        std::unordered_set<int64_t> mine;
        for (const Eigen::Vector3d& p : prepared[static_cast<size_t>(f)].coarse->points_) {
            const Eigen::Vector3d w = poses[static_cast<size_t>(f)] * p;
            const auto c = [&](int a) {
                return static_cast<int64_t>(std::floor(w(a) / cfg.loop_cell)) & 0x1FFFFF;
            };
            mine.insert((c(0) << 42) | (c(1) << 21) | c(2));
        }
        cells[static_cast<size_t>(f)] = static_cast<int>(mine.size());
        for (int64_t key : mine) owners[key].push_back(f);
    }
    std::vector<std::unordered_map<int, int>> shared(static_cast<size_t>(n));  // later -> earlier
    for (const auto& [key, fs] : owners)
        for (size_t a = 0; a < fs.size(); ++a)
            for (size_t b = 0; b < a; ++b)
                if (fs[a] - fs[b] >= 2) ++shared[static_cast<size_t>(fs[a])][fs[b]];
    std::vector<std::pair<int, int>> pairs;
    for (int j = 0; j < n; ++j) {
        std::vector<std::pair<int, double>> over;  // earlier fragment, overlap
        for (const auto& [i, count] : shared[static_cast<size_t>(j)]) {
            const int smaller =
                std::min(cells[static_cast<size_t>(i)], cells[static_cast<size_t>(j)]);
            const double overlap = smaller > 0 ? static_cast<double>(count) / smaller : 0.0;
            if (overlap >= cfg.loop_min_overlap) over.emplace_back(i, overlap);
        }
        // One partner per visit: a run of consecutive earlier fragments is one pass of the place
        // and gives its best-overlapping fragment, so that the fragments just before j (which
        // overlap it most) do not crowd out the revisits of earlier rounds.
        std::sort(over.begin(), over.end());
        std::vector<std::pair<double, int>> best;  // -overlap, fragment: one per visit
        for (size_t a = 0; a < over.size(); ++a) {
            const bool same_visit = a > 0 && over[a].first == over[a - 1].first + 1;
            if (same_visit && -best.back().first >= over[a].second) continue;
            if (same_visit) best.pop_back();
            best.emplace_back(-over[a].second, over[a].first);
        }
        std::sort(best.begin(), best.end());
        if (best.size() > static_cast<size_t>(cfg.loop_max_partners))
            best.resize(static_cast<size_t>(cfg.loop_max_partners));
        std::vector<int> partners;
        partners.reserve(best.size());
        for (const auto& b : best) partners.push_back(b.second);
        std::sort(partners.begin(), partners.end());
        for (int i : partners) pairs.emplace_back(i, j);
    }
    return pairs;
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
    core::Stopwatch clock;
    // The pairs are registered side by side (each ICP on one thread, its result a function of
    // its inputs alone: the poses do not depend on the thread count).
    std::vector<Prepared> prepared(clouds.size());
    ForEachSingleThreaded(clouds.size(), [&](size_t f) {
        prepared[f] = Prepare(clouds[f], config, config.loop_search == "all");
    });
    summary.seconds_prepare = clock.Lap();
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
        const bool near =
            Within(tracked(i, j).inverse() * r.transformation_, config.odometry_max_correction_m,
                   config.odometry_max_correction_deg);
        summary.odometry_corrections_refused += near ? 0 : 1;
        return near;
    };
    const auto ransac = [&](const Prepared& src, const Prepared& dst) {
        o3r::CorrespondenceCheckerBasedOnEdgeLength length_check(0.9);
        o3r::CorrespondenceCheckerBasedOnDistance distance_check(config.registration_voxel * 1.5);
        return o3r::RegistrationRANSACBasedOnFeatureMatching(
            *src.coarse, *dst.coarse, *src.fpfh, *dst.fpfh, true, config.registration_voxel * 1.5,
            o3r::TransformationEstimationPointToPoint(false), 3, {length_check, distance_check},
            o3r::RANSACConvergenceCriteria(config.ransac_iterations, config.ransac_confidence));
    };
    const auto usable = [&](int i) {
        return prepared[static_cast<size_t>(i)].fine->points_.size() >= 100;
    };
    // ICP for each job (source, target, initial transformation), side by side; jobs whose
    // fragments are (nearly) empty get no result (fitness 0).
    struct Job {
        int source, target;
        Eigen::Matrix4d init;
    };
    const auto register_all = [&](const std::vector<Job>& jobs) {
        std::vector<o3r::RegistrationResult> out(jobs.size());
        ForEachSingleThreaded(jobs.size(), [&](size_t k) {
            const Job& job = jobs[k];
            if (usable(job.source) && usable(job.target))
                out[k] = MultiScaleIcp(prepared[static_cast<size_t>(job.source)],
                                       prepared[static_cast<size_t>(job.target)], job.init, config);
        });
        return out;
    };
    std::vector<Job> odometry_jobs;
    odometry_jobs.reserve(static_cast<size_t>(n));
    for (int i = 0; i + 1 < n; ++i) odometry_jobs.push_back({i, i + 1, tracked(i, i + 1)});
    const std::vector<o3r::RegistrationResult> odometry = register_all(odometry_jobs);
    std::vector<Edge> edges;
    for (int i = 0; i + 1 < n; ++i) {
        // A (nearly) empty fragment keeps the chain connected with the tracked odometry.
        const o3r::RegistrationResult& r = odometry[static_cast<size_t>(i)];
        const bool take = usable(i) && usable(i + 1) && takes(r, i, i + 1, true);
        edges.push_back(
            {i, i + 1, take ? Eigen::Matrix4d(r.transformation_) : tracked(i, i + 1), false});
        ++summary.odometry_edges;
    }
    summary.seconds_odometry = clock.Lap();
    // Loop candidates. Maps points of fragment i into fragment j: T = pose_j^-1 pose_i (Open3D's
    // convention).
    const std::vector<std::pair<int, int>> pairs =
        config.loop_search == "all" ? AllPairs(n) : SpatialPairs(prepared, initial, config);
    std::vector<Job> loop_jobs;
    loop_jobs.reserve(pairs.size());
    for (const auto& [i, j] : pairs) loop_jobs.push_back({i, j, tracked(i, j)});
    const std::vector<o3r::RegistrationResult> spatial =
        config.loop_search == "spatial" ? register_all(loop_jobs)
                                        : std::vector<o3r::RegistrationResult>{};
    for (size_t k = 0; k < pairs.size(); ++k) {
        const auto [i, j] = pairs[k];
        if (!usable(i) || !usable(j)) continue;
        const auto& src = prepared[static_cast<size_t>(i)];
        const auto& dst = prepared[static_cast<size_t>(j)];
        ++summary.loop_pairs_tested;
        o3r::RegistrationResult fine;
        if (config.loop_search == "all") {  // one at a time: RANSAC draws from one generator
            const auto coarse = ransac(src, dst);
            if (coarse.fitness_ <= 0) {
                ++summary.loop_rejected_fitness;
                continue;
            }
            fine = MultiScaleIcp(src, dst, coarse.transformation_, config);
        } else {
            fine = spatial[k];
        }
        if (fine.fitness_ < config.loop_min_fitness) {
            ++summary.loop_rejected_fitness;
            continue;
        }
        if (config.loop_search == "spatial" &&
            !Within(tracked(i, j).inverse() * fine.transformation_, config.loop_max_correction_m,
                    config.loop_max_correction_deg)) {
            ++summary.loop_rejected_distance;
            continue;
        }
        edges.push_back({i, j, Eigen::Matrix4d(fine.transformation_), true});
        ++summary.loop_candidates;
    }
    summary.seconds_loops = clock.Lap();
    std::vector<Eigen::Isometry3d> poses = initial;
    o3r::PoseGraph graph = BuildGraph(prepared, poses, edges, config);
    Optimise(graph, config);
    summary.seconds_optimise = clock.Lap();
    for (int i = 0; i < n; ++i)
        poses[static_cast<size_t>(i)].matrix() = graph.nodes_[static_cast<size_t>(i)].pose_;

    // Refinement: re-register every surviving edge from the optimised poses, optimise again.
    std::vector<Job> refine_jobs;
    refine_jobs.reserve(graph.edges_.size());
    for (const auto& e : graph.edges_) {
        const int si = e.source_node_id_, ti = e.target_node_id_;
        refine_jobs.push_back(
            {si, ti,
             (poses[static_cast<size_t>(ti)].inverse() * poses[static_cast<size_t>(si)]).matrix()});
    }
    const std::vector<o3r::RegistrationResult> again = register_all(refine_jobs);
    std::vector<Edge> refined;
    for (size_t k = 0; k < graph.edges_.size(); ++k) {
        const auto& e = graph.edges_[k];
        const int si = e.source_node_id_, ti = e.target_node_id_;
        const Eigen::Matrix4d fallback = e.uncertain_ ? refine_jobs[k].init : tracked(si, ti);
        const bool take = usable(si) && usable(ti) && takes(again[k], si, ti, !e.uncertain_);
        refined.push_back(
            {si, ti, take ? Eigen::Matrix4d(again[k].transformation_) : fallback, e.uncertain_});
    }
    summary.seconds_refine = clock.Lap();
    graph = BuildGraph(prepared, poses, refined, config);
    Optimise(graph, config);
    summary.seconds_optimise += clock.Lap();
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
