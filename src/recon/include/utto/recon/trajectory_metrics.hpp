#pragma once
// Trajectory accuracy: closed-form alignment (Umeyama 1991 / Horn 1987) and ATE / RPE as in the
// TUM RGB-D benchmark (docs/method.md §1.8).

#include <Eigen/Geometry>
#include <vector>

namespace utto::recon {

/// The similarity (or rigid motion when with_scale is false) T minimising
/// sum ||target_i - T source_i||^2; columns of the 3xN matrices are corresponding points.
struct Alignment {
    Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();
    Eigen::Vector3d translation = Eigen::Vector3d::Zero();
    double scale = 1.0;
};
Alignment UmeyamaAlignment(const Eigen::Matrix3Xd& source, const Eigen::Matrix3Xd& target,
                           bool with_scale);

struct TrajectoryErrors {
    int64_t pairs = 0;    ///< frames with both poses
    double ate_rmse = 0;  ///< m, after SE(3) alignment of positions
    double ate_mean = 0, ate_max = 0;
    double rpe_trans_rmse = 0;  ///< m, between consecutive evaluated frames
    double rpe_rot_rmse_deg = 0;
    Eigen::Isometry3d alignment =
        Eigen::Isometry3d::Identity();  ///< maps the estimate onto the reference
    /// Standard deviation of the reference positions along their second principal axis (m): under
    /// a few centimetres the positions (a short or straight walk) leave the rotation about the
    /// walk's line to noise, and `alignment` may turn the scene about it.
    double position_spread = 0;
    /// The rigid motion that best maps the estimated poses onto the reference ones as a whole:
    /// Umeyama on each camera centre and the tips of its axes at 1 m, so orientations count too.
    Eigen::Isometry3d pose_alignment = Eigen::Isometry3d::Identity();
    /// What maps a reconstruction into the reference frame: `pose_alignment` when the positions
    /// span under kMinAlignmentSpread (`mesh_alignment_by_poses`), else `alignment`.
    Eigen::Isometry3d mesh_alignment = Eigen::Isometry3d::Identity();
    bool mesh_alignment_by_poses = false;
};

/// Below this `position_spread` (m) a reconstruction is mapped into the reference frame by
/// `pose_alignment` rather than by the ATE's `alignment`.
inline constexpr double kMinAlignmentSpread = 0.05;

/// ATE after aligning `estimate` to `reference` (rigid, no scale) and RPE over consecutive pairs;
/// entries where `valid` is false are skipped. All three vectors have one entry per frame.
TrajectoryErrors EvaluateTrajectory(const std::vector<Eigen::Isometry3d>& estimate,
                                    const std::vector<Eigen::Isometry3d>& reference,
                                    const std::vector<bool>& valid);

}  // namespace utto::recon
