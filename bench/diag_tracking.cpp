// Diagnosis harness for the SynthRooms tracking failures (not part of the
// product): on a stretch of a SynthRooms scan it separates a bias of the point-to-plane cost (the
// ICP walks away from the ground truth) from a convergence problem (the ICP stops short of it),
// and a bias of the TSDF model from one of the ICP, by aligning each frame
//   - against a TSDF fused at the ground-truth poses, ray-cast at the previous true pose, and
//   - against an exact model (the reference mesh rendered at the previous true pose),
// each started at the true pose, at the true constant-velocity prediction and at predictions
// that carry only part of the true step (the tracker's velocity had decayed). Also runs the real
// tracker on the same depth and prints its per-frame step error.
//
//   diag_tracking SEED FIRST LAST [noise 0|1] [track_width 320|640] [bilateral radius]
//                 [iterations e.g. 6,6,10] [frames 300]
// Prints one line per frame: errors in cm of the final pose against the true pose.
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>

#include "utto/recon/dense_tracker.hpp"
#include "utto/recon/icp.hpp"
#include "utto/recon/raycast.hpp"
#include "utto/recon/se3.hpp"
#include "utto/recon/surface_maps.hpp"
#include "utto/synth/synth.hpp"

namespace {

using namespace utto;

recon::DepthImage Sensor(const render::DepthRenderer& r, const Eigen::Isometry3d& pose,
                         const render::PinholeIntrinsics& k, bool noise, uint64_t seed,
                         uint64_t f) {
    synth::SensorNoise sn;
    sn.enabled = noise;
    std::vector<float> d = synth::ApplySensorNoise(r.Render(pose, k), sn, seed, f);
    for (float& z : d)
        z = z > 5.0f ? 0.0f : std::round(z * 1000.0f) / 1000.0f;  // PNG mm, max_depth 5
    return recon::DepthImage{k.width, k.height, std::move(d)};
}

/// The tracker's finest tracking depth: `base` halvings, then the bilateral pre-filter (as
/// DenseTracker does).
recon::DepthImage TrackingDepth(const recon::DepthImage& full, int base, int bilateral) {
    recon::DepthImage d = full;
    for (int l = 0; l < base; ++l) d = recon::DownsampleDepth(d);
    return bilateral > 0 ? recon::BilateralFilterDepth(d, bilateral) : d;
}

std::vector<recon::SurfaceMap> FramePyramid(const recon::DepthImage& full, int base, int bilateral,
                                            size_t levels, const recon::Intrinsics& kt) {
    std::vector<recon::DepthImage> dp{TrackingDepth(full, base, bilateral)};
    for (size_t l = 1; l < levels; ++l) dp.push_back(recon::DownsampleDepth(dp.back()));
    std::vector<recon::SurfaceMap> out;
    for (size_t l = 0; l < levels; ++l)
        out.push_back(recon::DepthToSurface(dp[l], kt.Downsampled(static_cast<int>(l))));
    return out;
}

std::vector<recon::SurfaceMap> ModelPyramid(recon::SurfaceMap m, size_t levels) {
    std::vector<recon::SurfaceMap> out{std::move(m)};
    for (size_t l = 1; l < levels; ++l) out.push_back(recon::DownsampleSurface(out.back()));
    return out;
}

/// The pose `frac` of the way along the true step from `prev` to `cur` (constant-velocity style).
Eigen::Isometry3d Partial(const Eigen::Isometry3d& prev, const Eigen::Isometry3d& step,
                          double frac) {
    const Eigen::AngleAxisd aa(step.linear());
    Eigen::Isometry3d s = Eigen::Isometry3d::Identity();
    s.linear() = Eigen::AngleAxisd(frac * aa.angle(), aa.axis()).toRotationMatrix();
    s.translation() = frac * step.translation();
    return prev * s;
}

/// Error of `est` against `gt` in cm, in the true camera frame: "norm(x,y,z)".
std::string Err(const Eigen::Isometry3d& est, const Eigen::Isometry3d& gt) {
    const Eigen::Isometry3d e = gt.inverse() * est;
    char b[96];
    std::snprintf(b, sizeof b, "%5.2f(%+5.2f,%+5.2f,%+5.2f)", 100 * e.translation().norm(),
                  100 * e.translation().x(), 100 * e.translation().y(), 100 * e.translation().z());
    return b;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 4) {
        std::fprintf(stderr,
                     "usage: diag_tracking SEED FIRST LAST [noise] [track_width] [bilateral] [its] "
                     "[frames]\n");
        return 1;
    }
    const uint64_t seed = std::strtoull(argv[1], nullptr, 10);
    const int first = std::atoi(argv[2]), last = std::atoi(argv[3]);
    const bool noise = argc > 4 ? std::atoi(argv[4]) != 0 : false;
    const int track_width = argc > 5 ? std::atoi(argv[5]) : 320;
    const int bilateral = argc > 6 ? std::atoi(argv[6]) : 2;
    recon::TrackerConfig tc;
    tc.max_tracking_width = track_width;
    tc.bilateral_radius = bilateral;
    if (argc > 7) {
        tc.icp.iterations.clear();
        std::stringstream ss(argv[7]);
        for (std::string t; std::getline(ss, t, ',');) tc.icp.iterations.push_back(std::stoi(t));
    }
    // Optional ICP overrides for ablations: DIAG_GATE (finest gate, m), DIAG_DEPTH_WEIGHT (m, 0 =
    // off).
    if (const char* e = std::getenv("DIAG_GATE")) tc.icp.min_distance = std::atof(e);
    if (const char* e = std::getenv("DIAG_DEPTH_WEIGHT"))
        tc.icp.depth_weight_reference = std::atof(e);
    synth::TrajectoryOptions to;
    to.frames = argc > 8 ? std::atoi(argv[8]) : 300;

    synth::RoomOptions ro;
    ro.seed = seed;
    const synth::Room room = synth::GenerateRoom(ro);
    const synth::Trajectory traj = synth::MakeTrajectory(room, to, seed);
    const render::DepthRenderer renderer(room.mesh);
    const render::PinholeIntrinsics kc;
    const recon::Intrinsics k{kc.fx, kc.fy, kc.cx, kc.cy, kc.width, kc.height};
    int base = 0;
    while ((k.width >> base) > track_width) ++base;
    const recon::Intrinsics kt = k.Downsampled(base);
    const render::PinholeIntrinsics kct = kc.Resized(kt.width, kt.height);
    const size_t levels = tc.icp.iterations.size();
    std::printf("seed %llu frames %d..%d noise %d width %d bilateral %d skip %d\n",
                static_cast<unsigned long long>(seed), first, last, noise ? 1 : 0, kt.width,
                bilateral, traj.frame_skip);
    std::printf(
        "frame step_cm | tracker_step_err | OWN: from_true_step from_cv from_0 | TSDF: from_gt "
        "from_cv from_0.5 from_0 | EXACT: from_gt from_cv from_0.5 "
        "from_0\n");

    recon::DenseTracker tracker(tc, k);
    recon::TsdfVolume gt_volume(tc.tsdf);
    Eigen::Isometry3d prev_est = Eigen::Isometry3d::Identity();
    recon::DepthImage prev_seed;
    Eigen::Isometry3d prev_raw = Eigen::Isometry3d::Identity(), prev2_raw = prev_raw;
    for (int f = 0; f <= last; ++f) {
        const Eigen::Isometry3d& gt = traj.poses[static_cast<size_t>(f)];
        const recon::DepthImage depth =
            Sensor(renderer, gt, kc, noise, seed, static_cast<uint64_t>(f));
        const auto frame = FramePyramid(depth, base, bilateral, levels, kt);
        // (a') The tracker's own model (its TSDF ray-cast at its previous pose, seeded by the
        // previous frame, as in DenseTracker::Process), started at the tracker's previous pose
        // times the true step and at the tracker's own prediction.
        std::string own;
        if (f >= first && f >= 2 && !prev_seed.depth.empty()) {
            const auto own_model = ModelPyramid(
                recon::RaycastSeeded(tracker.volume(), kt, prev_raw, prev_seed), levels);
            const Eigen::Isometry3d true_step =
                traj.poses[static_cast<size_t>(f - 1)].inverse() * gt;
            const Eigen::Isometry3d target = prev_raw * true_step;
            const Eigen::Isometry3d cv = recon::PredictConstantVelocity(prev2_raw, prev_raw);
            for (const Eigen::Isometry3d& s : {target, cv, prev_raw}) {
                recon::IcpSummary sum;
                const Eigen::Isometry3d out =
                    recon::AlignPointToPlane(frame, own_model, kt, prev_raw, s, tc.icp, sum);
                char q[48];
                std::snprintf(q, sizeof q, "[%.2fmm %lld] ", 1000 * sum.rmse,
                              static_cast<long long>(sum.inliers));
                own += Err(out, target) + (sum.success ? " " : "F") + q;
            }
            own += "| ";
        }
        const recon::FrameResult r = tracker.Process(depth);
        const Eigen::Isometry3d est = traj.poses[0] * r.pose;  // the tracker starts at identity
        const Eigen::Isometry3d jump =
            recon::PredictConstantVelocity(prev2_raw, prev_raw).inverse() * r.pose;
        if (f >= first)
            std::printf("    jump from prediction %.2f cm\n", 100 * jump.translation().norm());
        prev_seed = TrackingDepth(depth, base, bilateral);
        prev2_raw = prev_raw;
        prev_raw = r.pose;
        if (f >= first && f >= 2) {
            std::printf("    drift %s\n", Err(est, gt).c_str());
            const Eigen::Isometry3d& g1 = traj.poses[static_cast<size_t>(f - 1)];
            const Eigen::Isometry3d& g2 = traj.poses[static_cast<size_t>(f - 2)];
            const Eigen::Isometry3d step = g1.inverse() * gt;
            const Eigen::Isometry3d cv = recon::PredictConstantVelocity(g2, g1);
            // Model 1: the TSDF fused at true poses, ray-cast at the previous true pose seeded by
            // the previous frame (as the tracker does). Model 2: the mesh rendered there.
            const recon::DepthImage seed_depth =
                TrackingDepth(Sensor(renderer, g1, kc, noise, seed, static_cast<uint64_t>(f - 1)),
                              base, bilateral);
            const auto tsdf_model =
                ModelPyramid(recon::RaycastSeeded(gt_volume, kt, g1, seed_depth), levels);
            render::DepthFrame exact = renderer.Render(g1, kct);
            recon::SurfaceMap em =
                recon::DepthToSurface(recon::DepthImage{kt.width, kt.height, exact.depth}, kt);
            for (size_t i = 0; i < em.vertices.size(); ++i) {
                if (!em.Valid(i)) continue;
                em.vertices[i] = (g1 * em.vertices[i].cast<double>()).cast<float>();
                em.normals[i] = (g1.linear() * em.normals[i].cast<double>()).cast<float>();
            }
            const auto exact_model = ModelPyramid(std::move(em), levels);
            std::string line;
            char b[64];
            std::snprintf(b, sizeof b, "%3d %5.2f | ", f, 100 * step.translation().norm());
            line += b;
            const Eigen::Isometry3d est_step = prev_est.inverse() * est;
            line += Err(g1 * est_step, gt) + (r.tracked ? " " : "L") + "| " + own;
            for (const auto* model : {&tsdf_model, &exact_model}) {
                for (double frac : {-1.0, 1.0, 0.5, 0.0}) {
                    const Eigen::Isometry3d start = frac < 0 ? gt : Partial(g1, step, frac);
                    const Eigen::Isometry3d s = frac == 1.0 ? cv : start;
                    recon::IcpSummary sum;
                    const Eigen::Isometry3d out =
                        recon::AlignPointToPlane(frame, *model, kt, g1, s, tc.icp, sum);
                    line += Err(out, gt) + (sum.success ? " " : "F") + " ";
                }
                line += "| ";
            }
            std::printf("%s\n", line.c_str());
        }
        gt_volume.Integrate(depth, k, gt);
        prev_est = est;
    }
    return 0;
}
