// Fragment registration's odometry edges against an analytic case: two fragments holding the same
// room corner (three orthogonal 1 m planes, 1 cm spacing) whose tracked poses say they lie 6 cm
// apart. ICP between them finds the corner again (a 6 cm correction): refused under the 5 cm bound
// (the tracked odometry is kept), taken under a 20 cm bound. Loop closure: a walk that leaves the
// corner and comes back to it with drift.
#include <gtest/gtest.h>

#include "utto/core/error.hpp"
#include "utto/recon/fragment_registration.hpp"

namespace {

using namespace utto;

core::Scene Corner() {
    constexpr int n = 100;
    core::Scene s;
    s.positions.resize(3 * n * n, 3);
    s.normals.resize(3 * n * n, 3);
    Eigen::Index r = 0;
    for (int axis = 0; axis < 3; ++axis) {
        for (int a = 0; a < n; ++a) {
            for (int b = 0; b < n; ++b, ++r) {
                Eigen::Vector3f p = Eigen::Vector3f::Zero(), nrm = Eigen::Vector3f::Zero();
                p((axis + 1) % 3) = 0.01f * static_cast<float>(a) + 0.005f;
                p((axis + 2) % 3) = 0.01f * static_cast<float>(b) + 0.005f;
                nrm(axis) = 1.0f;
                s.positions.row(r) = p.transpose();
                s.normals.row(r) = nrm.transpose();
            }
        }
    }
    return s;
}

// Offset of fragment 1 from fragment 0 after optimisation (m).
double Separation(const recon::FragmentConfig& cfg, recon::PoseGraphSummary& summary) {
    Eigen::Isometry3d second = Eigen::Isometry3d::Identity();
    second.translation() = Eigen::Vector3d(0.06, 0.0, 0.0);
    const std::vector<Eigen::Isometry3d> poses = recon::OptimiseFragmentPoses(
        {Corner(), Corner()}, {Eigen::Isometry3d::Identity(), second}, cfg, summary);
    return (poses[0].inverse() * poses[1]).translation().norm();
}

TEST(FragmentRegistration, OdometryCorrectionIsBounded) {
    recon::FragmentConfig bounded, loose;
    loose.odometry_max_correction_m = 0.2;
    recon::PoseGraphSummary s;
    EXPECT_NEAR(Separation(bounded, s), 0.06, 1e-3);  // the tracked odometry
    EXPECT_EQ(s.odometry_edges, 1);
    EXPECT_EQ(s.odometry_corrections_refused, 2);  // the first pass and the refinement
    EXPECT_LT(Separation(loose, s), 0.005);        // ICP's corner
    EXPECT_EQ(s.odometry_corrections_refused, 0);
    recon::FragmentConfig bad;
    bad.odometry_max_correction_deg = 0.0;
    EXPECT_THROW(bad.Validate(), utto::core::ConfigError);
}

// Three fragments: the corner, another place 3 m away, and the corner again, which the tracked
// poses put `drift` off. The spatial search pairs the first and the last (their cells overlap
// under the tracked poses); ICP from the tracked relative pose finds the corner, and the pose
// graph pulls the revisit onto the first fragment.
struct Revisit {
    std::vector<Eigen::Isometry3d> poses;
    recon::PoseGraphSummary summary;
};

Revisit WalkBack(const Eigen::Vector3d& drift, const recon::FragmentConfig& cfg) {
    Eigen::Isometry3d away = Eigen::Isometry3d::Identity(), back = Eigen::Isometry3d::Identity();
    away.translation() = Eigen::Vector3d(3.0, 0.0, 0.0);
    back.translation() = drift;
    Revisit r;
    r.poses =
        recon::OptimiseFragmentPoses({Corner(), Corner(), Corner()},
                                     {Eigen::Isometry3d::Identity(), away, back}, cfg, r.summary);
    return r;
}

TEST(FragmentRegistration, SpatialLoopClosurePullsARevisitBack) {
    const recon::FragmentConfig cfg;
    const Revisit r = WalkBack(Eigen::Vector3d(0.04, -0.03, 0.0), cfg);
    EXPECT_EQ(r.summary.loop_pairs_tested, 1);  // 0 -> 2 only: fragment 1 lies elsewhere
    EXPECT_EQ(r.summary.loop_candidates, 1);
    EXPECT_EQ(r.summary.loop_edges_kept, 1);
    EXPECT_LT((r.poses[0].inverse() * r.poses[2]).translation().norm(), 0.005);
}

TEST(FragmentRegistration, SpatialLoopBeyondTheCorrectionBoundIsRejected) {
    recon::FragmentConfig cfg;
    cfg.loop_max_correction_m = 0.03;  // the 5 cm drift is beyond it
    const Revisit r = WalkBack(Eigen::Vector3d(0.04, -0.03, 0.0), cfg);
    EXPECT_EQ(r.summary.loop_pairs_tested, 1);
    EXPECT_EQ(r.summary.loop_candidates, 0);
    EXPECT_EQ(r.summary.loop_rejected_distance, 1);
    EXPECT_NEAR((r.poses[0].inverse() * r.poses[2]).translation().norm(), 0.05, 1e-3);
}

// A walker standing at the corner for six fragments: for each fragment the earlier ones form one
// visit of the place, which gives one loop candidate (its best), not one per fragment.
TEST(FragmentRegistration, OneLoopCandidatePerVisit) {
    const std::vector<core::Scene> clouds(6, Corner());
    const std::vector<Eigen::Isometry3d> poses(6, Eigen::Isometry3d::Identity());
    recon::PoseGraphSummary s;
    recon::OptimiseFragmentPoses(clouds, poses, recon::FragmentConfig{}, s);
    EXPECT_EQ(s.loop_pairs_tested, 4);  // fragments 2, 3, 4, 5 each with one earlier visit
    EXPECT_EQ(s.loop_candidates, 4);
}

TEST(FragmentRegistration, NoLoopCandidatesBetweenFragmentsApart) {
    recon::FragmentConfig cfg;
    const Revisit r = WalkBack(Eigen::Vector3d(6.0, 0.0, 0.0), cfg);
    EXPECT_EQ(r.summary.loop_pairs_tested, 0);
    cfg.loop_search = "bogus";
    EXPECT_THROW(cfg.Validate(), utto::core::ConfigError);
}

}  // namespace
