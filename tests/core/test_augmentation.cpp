#include <gtest/gtest.h>

#include "utto/core/augmentation.hpp"
#include "utto/core/error.hpp"

namespace utto {
namespace {

TEST(Augmentation, IdentityFirstAndDeterministic) {
    core::TtaPlanOptions opt;
    opt.views = 8;
    opt.seed = 3;
    const auto a = core::MakeTtaPlan(opt, {1.0, 2.0, 0.0});
    const auto b = core::MakeTtaPlan(opt, {1.0, 2.0, 0.0});
    ASSERT_EQ(a.size(), 8u);
    EXPECT_TRUE(a[0].Matrix().isApprox(Eigen::Matrix4d::Identity(), 1e-15));
    for (size_t m = 0; m < a.size(); ++m) {
        EXPECT_EQ(a[m].Matrix(), b[m].Matrix());
        EXPECT_GE(a[m].scale, 0.9);
        EXPECT_LE(a[m].scale, 1.1);
        EXPECT_EQ(a[m].flip_x, m % 2 == 1);
    }
    opt.seed = 4;
    const auto c = core::MakeTtaPlan(opt, {1.0, 2.0, 0.0});
    EXPECT_NE(a[1].yaw, c[1].yaw);
}

TEST(Augmentation, MatrixMatchesDefinitionAndInverts) {
    core::TtaPlanOptions opt;
    opt.views = 6;
    const Eigen::Vector3d center(0.5, -1.0, 0.0);
    for (const core::Augmentation& a : core::MakeTtaPlan(opt, center)) {
        const Eigen::Matrix4d m = a.Matrix();
        const Eigen::Vector3d p(0.3, 2.0, 1.5);
        Eigen::Vector3d f = p - center;
        if (a.flip_x) f.x() = -f.x();
        const Eigen::Vector3d expected =
            center + a.scale * (Eigen::AngleAxisd(a.yaw, Eigen::Vector3d::UnitZ()) * f);
        EXPECT_TRUE((m * p.homogeneous()).head<3>().isApprox(expected, 1e-12));
        EXPECT_TRUE((m.inverse() * m).isApprox(Eigen::Matrix4d::Identity(), 1e-12));
        const double det = m.topLeftCorner<3, 3>().determinant();
        EXPECT_NEAR(det, (a.flip_x ? -1.0 : 1.0) * std::pow(a.scale, 3), 1e-12);
        EXPECT_NEAR((m * center.homogeneous()).head<3>().norm(), center.norm(),
                    1e-12);  // fixed point
        EXPECT_DOUBLE_EQ(m(3, 3), 1.0);
        EXPECT_NEAR(m(2, 2), a.scale, 1e-12);  // z is only scaled: gravity is preserved
    }
}

TEST(Augmentation, AppliedSceneMapsBackExactly) {
    core::Scene s;
    s.positions.resize(3, 3);
    s.positions << 0, 0, 0, 1, 0, 0, 0, 1, 0;
    s.normals.resize(3, 3);
    s.normals << 0, 0, 1, 0, 0, 1, 0, 0, 1;
    s.faces.resize(1, 3);
    s.faces << 0, 1, 2;
    core::Augmentation a;
    a.yaw = 0.7;
    a.scale = 1.05;
    a.flip_x = true;
    const core::Scene t = core::ApplyAugmentation(s, a);
    const Eigen::Matrix4d inv = a.Matrix().inverse();
    for (int v = 0; v < 3; ++v) {
        const Eigen::Vector3d back =
            (inv * t.positions.row(v).cast<double>().transpose().homogeneous()).head<3>();
        EXPECT_TRUE(back.isApprox(s.positions.row(v).cast<double>().transpose(), 1e-6) ||
                    back.norm() < 1e-6);
        EXPECT_NEAR(t.normals.row(v).norm(), 1.0, 1e-6);
    }
    // Mirroring reverses the winding, so the geometric face normal still agrees with the vertex
    // normal.
    const Eigen::Vector3f e1 = t.positions.row(t.faces(0, 1)) - t.positions.row(t.faces(0, 0));
    const Eigen::Vector3f e2 = t.positions.row(t.faces(0, 2)) - t.positions.row(t.faces(0, 0));
    EXPECT_GT(e1.cross(e2).dot(t.normals.row(0).transpose()), 0.0f);
}

TEST(Augmentation, ValidateNamesTheField) {
    core::TtaPlanOptions opt;
    opt.views = 0;
    try {
        opt.Validate();
        FAIL() << "expected ConfigError";
    } catch (const core::ConfigError& e) {
        EXPECT_NE(std::string(e.what()).find("tta.views"), std::string::npos);
    }
}

}  // namespace
}  // namespace utto
