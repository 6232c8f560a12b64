#include "utto/recon/dense_tracker.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "utto/core/error.hpp"
#include "utto/core/stopwatch.hpp"
#include "utto/recon/raycast.hpp"
#include "utto/recon/se3.hpp"

namespace utto::recon {
void TrackerConfig::Validate() const {
    tsdf.Validate();
    icp.Validate();
    if (max_tracking_width < 16)
        throw core::ConfigError("tracker.max_tracking_width = " +
                                std::to_string(max_tracking_width) + ": must be >= 16");
    if (!(max_velocity_change > 0))
        throw core::ConfigError("tracker.max_velocity_change: must be > 0");
    if (!(max_angular_velocity_change_deg > 0))
        throw core::ConfigError("tracker.max_angular_velocity_change_deg: must be > 0");
    if (!(velocity_update_limit >= 0))
        throw core::ConfigError("tracker.velocity_update_limit = " +
                                std::to_string(velocity_update_limit) + ": must be >= 0 (0: off)");
    if (!(angular_velocity_update_limit_deg >= 0))
        throw core::ConfigError("tracker.angular_velocity_update_limit_deg = " +
                                std::to_string(angular_velocity_update_limit_deg) +
                                ": must be >= 0 (0: off)");
    if (!(restart_jump >= 0))
        throw core::ConfigError("tracker.restart_jump = " + std::to_string(restart_jump) +
                                ": must be >= 0 (0: off)");
    if (!(hold_release_rmse == 0 || hold_release_rmse >= 1))
        throw core::ConfigError("tracker.hold_release_rmse = " + std::to_string(hold_release_rmse) +
                                ": must be 0 (off) or >= 1");
}

nlohmann::json TrackerConfig::ToJson() const {
    return {{"tsdf", tsdf.ToJson()},
            {"icp", icp.ToJson()},
            {"max_tracking_width", max_tracking_width},
            {"constant_velocity", constant_velocity},
            {"bilateral_radius", bilateral_radius},
            {"max_velocity_change", max_velocity_change},
            {"max_angular_velocity_change_deg", max_angular_velocity_change_deg},
            {"velocity_update_limit", velocity_update_limit},
            {"angular_velocity_update_limit_deg", angular_velocity_update_limit_deg},
            {"hold_release_rmse", hold_release_rmse},
            {"restart_jump", restart_jump},
            {"reacquire", reacquire}};
}

DenseTracker::DenseTracker(const TrackerConfig& config, const Intrinsics& intrinsics)
    : config_(config), k_(intrinsics), volume_(config.tsdf) {
    config_.Validate();
    k_.Validate();
    while ((k_.width >> base_level_) > config_.max_tracking_width) ++base_level_;
    k_track_ = k_.Downsampled(base_level_);
}

std::vector<DepthImage> DenseTracker::TrackingDepthPyramid(const DepthImage& depth) const {
    DepthImage d = depth;
    for (int l = 0; l < base_level_; ++l) d = DownsampleDepth(d);
    if (config_.bilateral_radius > 0) d = BilateralFilterDepth(d, config_.bilateral_radius);
    std::vector<DepthImage> pyramid{std::move(d)};
    for (size_t l = 1; l < config_.icp.iterations.size(); ++l)
        pyramid.push_back(DownsampleDepth(pyramid.back()));
    return pyramid;
}

FrameResult DenseTracker::Process(const DepthImage& depth) {
    if (depth.width != k_.width || depth.height != k_.height)
        throw core::Error("DenseTracker: depth image is " + std::to_string(depth.width) + "x" +
                          std::to_string(depth.height) + ", intrinsics are " +
                          std::to_string(k_.width) + "x" + std::to_string(k_.height));
    FrameResult result;
    core::Stopwatch clock;
    const std::vector<DepthImage> pyramid = TrackingDepthPyramid(depth);
    if (history_.empty()) {
        result.tracked = true;
    } else {
        Eigen::Isometry3d predicted = history_.back();
        if (config_.constant_velocity && history_.size() >= 2) {
            predicted = PredictConstantVelocity(history_[history_.size() - 2], history_.back());
        }
        std::vector<SurfaceMap> frame;
        for (size_t l = 0; l < pyramid.size(); ++l)
            frame.push_back(DepthToSurface(pyramid[l], k_track_.Downsampled(static_cast<int>(l))));
        // Frames lost since the last tracked one widen the allowed step from its pose.
        IcpConfig icp = config_.icp;
        icp.max_step_translation *= 1.0 + lost_;
        icp.max_step_rotation_deg *= 1.0 + lost_;
        result.pose =
            AlignPointToPlane(frame, model_, k_track_, model_pose_, predicted, icp, result.icp);
        // Try again from the last pose when the fit from the prediction failed (the velocity may
        // be what is wrong) or landed more than restart_jump from it: the fit may then sit in a
        // neighbouring basin of the cost. On SynthRooms seed 54 (frame 86: a wall with a slatted
        // radiator) ICP from a prediction 0.3 cm off converged 4.9 cm sideways (rmse 3.39 mm),
        // while from the last pose it found the true pose (3.32 mm); the frames after kept the
        // error as velocity. A far fit gives way only to one with a lower rmse.
        // After lost frames the restart is from the last tracked pose, not from the last
        // (predicted) one.
        const Eigen::Isometry3d& restart =
            config_.reacquire && lost_ > 0 ? model_pose_ : history_.back();
        if (!predicted.isApprox(restart)) {
            const bool failed = !result.icp.success;
            const bool far =
                !failed && config_.restart_jump > 0 &&
                (predicted.inverse() * result.pose).translation().norm() > config_.restart_jump;
            if (failed || far) {
                IcpSummary s;
                const Eigen::Isometry3d pose =
                    AlignPointToPlane(frame, model_, k_track_, model_pose_, restart, icp, s);
                if (failed || (s.success && s.rmse < result.icp.rmse)) {
                    if (far) s.message = "restarted from the last pose";
                    result.pose = pose;
                    result.icp = s;
                }
            }
        }
        bool released = false;
        if (result.icp.success && result.icp.degenerate_directions > 0 &&
            config_.hold_release_rmse > 0 && free_rmse_ > 0 &&
            result.icp.rmse > config_.hold_release_rmse * free_rmse_) {
            IcpConfig unguarded = icp;
            unguarded.degeneracy_ratio = 0.0;
            IcpSummary s;
            const Eigen::Isometry3d pose =
                AlignPointToPlane(frame, model_, k_track_, model_pose_, predicted, unguarded, s);
            if (s.success && s.rmse < result.icp.rmse) {
                s.message = "hold released";
                result.pose = pose;
                result.icp = s;
                released = true;
            }
        }
        // Hand-held motion is smooth: a step that departs from the predicted one by more than
        // the allowed change of velocity is a wrong convergence (a slide along a plane).
        if (result.icp.success && config_.constant_velocity && history_.size() >= 2) {
            const auto implausible = [&](const Eigen::Isometry3d& jump) {
                return jump.translation().norm() > config_.max_velocity_change * (1.0 + lost_) ||
                       RotationAngle(jump) >
                           config_.max_angular_velocity_change_deg * (1.0 + lost_) * M_PI / 180.0;
            };
            const Eigen::Isometry3d jump = predicted.inverse() * result.pose;
            // After lost frames a step plausible from the last tracked pose is accepted too.
            const bool still =
                config_.reacquire && lost_ > 0 && !implausible(model_pose_.inverse() * result.pose);
            if (implausible(jump) && !still) {
                result.icp.success = false;
                result.icp.message = "implausible change of velocity (" +
                                     std::to_string(jump.translation().norm()) + " m, " +
                                     std::to_string(RotationAngle(jump) * 180 / M_PI) + " deg)";
            }
        }
        result.tracked = result.icp.success;
        if (result.tracked && result.icp.degenerate_directions == 0 && !released)
            free_rmse_ = result.icp.rmse;
        // Lost: keep the prediction (the motion goes on), fuse nothing, track the next frame.
        if (!result.tracked) result.pose = predicted;
        // Found again after lost frames: the velocity is the mean motion since the last tracked
        // frame, not the step from the last prediction.
        if (result.tracked && lost_ > 0 && config_.reacquire) {
            const double gap = lost_ + 1.0;
            history_.assign({Interpolate(model_pose_, result.pose, (gap - 1.0) / gap)});
        }
        // The velocity follows a tracked step by at most the update limits: one wrong fit (a
        // released hold, a slide along a plane) must not become the motion of the frames after
        // it, which directions held at the prediction keep.
        if (result.tracked && lost_ == 0 && history_.size() >= 2 &&
            (config_.velocity_update_limit > 0 || config_.angular_velocity_update_limit_deg > 0)) {
            history_.assign(
                {LimitVelocityChange(history_[history_.size() - 2], history_.back(), result.pose,
                                     config_.velocity_update_limit,
                                     config_.angular_velocity_update_limit_deg * M_PI / 180.0,
                                     &result.velocity_limited)});
        }
        lost_ = result.tracked ? 0 : lost_ + 1;
    }
    result.seconds_track = clock.Seconds();
    history_.push_back(result.pose);
    if (history_.size() > 2) history_.erase(history_.begin());
    if (!result.tracked) return result;

    clock.Restart();
    volume_.Integrate(depth, k_, result.pose);
    result.integrated = true;
    result.seconds_integrate = clock.Lap();

    model_.clear();
    model_.push_back(RaycastSeeded(volume_, k_track_, result.pose, pyramid[0]));
    for (size_t l = 1; l < pyramid.size(); ++l) model_.push_back(DownsampleSurface(model_.back()));
    model_pose_ = result.pose;
    result.seconds_raycast = clock.Seconds();
    return result;
}

}  // namespace utto::recon
