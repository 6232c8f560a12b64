// Fragment registration's odometry edges against an analytic case: two fragments holding the same
// room corner (three orthogonal 1 m planes, 1 cm spacing) whose tracked poses say they lie 6 cm
// apart. ICP between them finds the corner again (a 6 cm correction): refused under the 5 cm bound
// (the tracked odometry is kept), taken under a 20 cm bound.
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

}  // namespace
