#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <random>
#include <vector>

#include "utto/core/error.hpp"
#include "utto/core/normals.hpp"

namespace utto {
namespace {

// An open-topped room seen from inside (floor, four walls, no ceiling) with a cabinet (a box with
// no bottom) and a sofa-like box 4 cm from a wall (no back either: a scan never sees it), sampled
// on a grid with jitter; every sample carries the normal pointing to the side a sensor in the room
// sees.
struct Sampled {
    core::Points3f positions;
    core::Points3f truth;
    std::vector<int> part;  // 0 floor, 1 walls, 2 cabinet, 3 box by the wall
};

Sampled AnalyticRoom(double step, uint32_t seed) {
    std::mt19937 rng(seed);
    std::normal_distribution<double> jitter(0.0, 0.002);
    std::vector<Eigen::Vector3d> p, nrm;
    std::vector<int> part;
    // A rectangle from `o` spanned by u, v (lengths lu, lv), with outward normal n.
    auto patch = [&](Eigen::Vector3d o, Eigen::Vector3d u, double lu, Eigen::Vector3d v, double lv,
                     Eigen::Vector3d n, int which) {
        for (double a = step / 2; a < lu; a += step) {
            for (double b = step / 2; b < lv; b += step) {
                p.push_back(o + a * u + b * v + n * jitter(rng));
                nrm.push_back(n);
                part.push_back(which);
            }
        }
    };
    const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY(),
                          z = Eigen::Vector3d::UnitZ();
    const double w = 4.0, d = 3.0, h = 2.5;
    patch({0, 0, 0}, x, w, y, d, z, 0);
    patch({0, 0, 0}, y, d, z, h, x, 1);   // x = 0, facing +x
    patch({w, 0, 0}, y, d, z, h, -x, 1);  // x = w
    patch({0, 0, 0}, x, w, z, h, y, 1);   // y = 0
    patch({0, d, 0}, x, w, z, h, -y, 1);  // y = d
    auto box = [&](Eigen::Vector3d lo, Eigen::Vector3d hi, int which, bool back) {
        const Eigen::Vector3d s = hi - lo;
        patch({lo.x(), lo.y(), hi.z()}, x, s.x(), y, s.y(), z, which);
        patch(lo, y, s.y(), z, s.z(), -x, which);
        patch({hi.x(), lo.y(), lo.z()}, y, s.y(), z, s.z(), x, which);
        patch(lo, x, s.x(), z, s.z(), -y, which);
        if (back) patch({lo.x(), hi.y(), lo.z()}, x, s.x(), z, s.z(), y, which);
    };
    box({1.0, 1.0, 0.0}, {1.6, 1.5, 0.9}, 2, true);
    box({2.0, 2.1, 0.0}, {3.6, 2.96, 0.8}, 3, false);  // 4 cm from the wall y = d
    Sampled s;
    s.positions.resize(static_cast<int64_t>(p.size()), 3);
    s.truth.resize(static_cast<int64_t>(p.size()), 3);
    for (size_t i = 0; i < p.size(); ++i) {
        s.positions.row(static_cast<int64_t>(i)) = p[i].cast<float>().transpose();
        s.truth.row(static_cast<int64_t>(i)) = nrm[i].cast<float>().transpose();
    }
    s.part = part;
    return s;
}

// Share of the points of `which` whose estimated normal points to the truth's side.
double Agreement(const Sampled& s, const core::Points3f& est, int which) {
    int64_t total = 0, agree = 0;
    for (int64_t i = 0; i < est.rows(); ++i) {
        if (s.part[static_cast<size_t>(i)] != which) continue;
        ++total;
        agree += est.row(i).dot(s.truth.row(i)) > 0.0f ? 1 : 0;
    }
    return total > 0 ? static_cast<double>(agree) / static_cast<double>(total) : 0.0;
}

// Share of the floor and wall points whose normal is within 18 degrees of the plane's, up to sign
// (all but the corners, where PCA sees two planes).
double PlaneFit(const Sampled& s, const core::Points3f& est) {
    int64_t total = 0, fit = 0;
    for (int64_t i = 0; i < est.rows(); ++i) {
        if (s.part[static_cast<size_t>(i)] > 1) continue;
        ++total;
        fit += std::abs(est.row(i).dot(s.truth.row(i))) > 0.95f ? 1 : 0;
    }
    return static_cast<double>(fit) / static_cast<double>(std::max<int64_t>(total, 1));
}

TEST(Normals, PointCloudNormalsOfAnOpenRoomPointToWhereTheSensorWas) {
    const Sampled s = AnalyticRoom(0.03, 5);
    bool oriented = false;
    core::NormalOrientationReport report;
    const core::NormalOrientationOptions options;
    const core::Points3f est =
        core::EstimateNormals(s.positions, core::Faces3i(), 16, &oriented, &options, &report);
    EXPECT_TRUE(oriented);
    EXPECT_GE(report.voxel, 0.02);
    for (int64_t i = 0; i < est.rows(); ++i) ASSERT_NEAR(est.row(i).norm(), 1.0f, 1e-4f);
    EXPECT_GE(PlaneFit(s, est), 0.93);      // PCA finds the plane; only the sign is in question
    EXPECT_GE(Agreement(s, est, 0), 0.99);  // floor up
    EXPECT_GE(Agreement(s, est, 1), 0.99);  // walls inwards
    EXPECT_GE(Agreement(s, est, 2), 0.95);  // the cabinet outwards
    EXPECT_GE(Agreement(s, est, 3), 0.95);  // the box by the wall outwards
}

TEST(Normals, WithoutOrientationTheSignsAreLeftAsPcaGivesThem) {
    const Sampled s = AnalyticRoom(0.05, 7);
    bool oriented = true;
    const core::Points3f est =
        core::EstimateNormals(s.positions, core::Faces3i(), 16, &oriented, nullptr);
    EXPECT_FALSE(oriented);
    EXPECT_GE(PlaneFit(s, est), 0.9);
    int64_t down = 0, floor = 0;  // PCA's signs on the floor: both, not all up
    for (int64_t i = 0; i < est.rows(); ++i) {
        if (s.part[static_cast<size_t>(i)] != 0) continue;
        ++floor;
        down += est(i, 2) < 0.0f ? 1 : 0;
    }
    EXPECT_GT(down, 0);
    EXPECT_LT(down, floor);
}

TEST(Normals, PcaNormalsFromGivenListsAreEstimateNormalsUnoriented) {
    const Sampled s = AnalyticRoom(0.05, 7);
    bool oriented = true;
    const core::Points3f est =
        core::EstimateNormals(s.positions, core::Faces3i(), 16, &oriented, nullptr);
    const core::KnnLists knn = core::KnnSelf(s.positions.data(), s.positions.rows(), 3, 16);
    EXPECT_EQ(core::PcaNormals(s.positions, knn), est);
    core::KnnLists short_lists = knn;
    short_lists.num_queries -= 1;
    EXPECT_THROW((void)core::PcaNormals(s.positions, short_lists), core::Error);
}

TEST(Normals, SmoothingReversesAWrongRayVoteAmongDecidedNeighbours) {
    // A floor of points whose normals all point down, above a patch of a lower level: each ray vote
    // sees the open top, except the one of the point under a speck 10 cm above the floor, whose
    // run up is shorter than its run down to the lower patch. Its neighbours overrule it.
    core::Points3f p(0, 3);
    std::vector<Eigen::RowVector3f> rows;
    for (int i = 0; i < 30; ++i) {
        for (int j = 0; j < 30; ++j) rows.emplace_back(0.05f * i, 0.05f * j, 0.0f);
    }
    rows.emplace_back(0.75f, 0.75f, 0.1f);  // a speck above the middle of the floor
    for (int i = 12; i < 19; ++i) {
        for (int j = 12; j < 19; ++j) rows.emplace_back(0.05f * i, 0.05f * j, -0.5f);
    }
    p.resize(static_cast<int64_t>(rows.size()), 3);
    for (size_t i = 0; i < rows.size(); ++i) p.row(static_cast<int64_t>(i)) = rows[i];
    core::Points3f n(p.rows(), 3);
    n.rowwise() = Eigen::RowVector3f(0.0f, 0.0f, -1.0f);
    const int k = 8;
    std::vector<int32_t> nb(static_cast<size_t>(p.rows()) * k, -1);
    for (int64_t i = 0; i < p.rows(); ++i) {  // brute-force k nearest
        std::vector<std::pair<float, int32_t>> d;
        for (int64_t j = 0; j < p.rows(); ++j)
            if (j != i) d.emplace_back((p.row(i) - p.row(j)).squaredNorm(), int32_t(j));
        std::partial_sort(d.begin(), d.begin() + k, d.end());
        for (int j = 0; j < k; ++j) nb[static_cast<size_t>(i * k + j)] = d[size_t(j)].second;
    }
    core::NormalOrientationOptions o;
    o.voxel = 0.04;
    o.max_run = 1.0;
    const core::NormalOrientationReport r =
        core::OrientNormalsTowardsFreeSpace(p, nb, k, 0.05, &n, o);
    for (int64_t i = 0; i < 900; ++i) ASSERT_GT(n(i, 2), 0.0f) << i;
    EXPECT_EQ(r.undecided, 0);
    EXPECT_GE(r.overruled, 1);
    o.smoothing_rounds = -1;
    EXPECT_THROW(core::OrientNormalsTowardsFreeSpace(p, nb, k, 0.05, &n, o), core::ConfigError);
}

TEST(Normals, TinyAndDegenerateCloudsGiveUnitNormals) {
    for (const int64_t n : {1, 2, 5}) {
        core::Points3f p(n, 3);
        for (int64_t i = 0; i < n; ++i) p.row(i) << 0.1f * float(i), 0.0f, 0.0f;
        bool oriented = false;
        const core::Points3f est = core::EstimateNormals(p, core::Faces3i(), 16, &oriented);
        ASSERT_EQ(est.rows(), n);
        for (int64_t i = 0; i < n; ++i) EXPECT_NEAR(est.row(i).norm(), 1.0f, 1e-5f);
    }
    core::Points3f same(50, 3);  // every point at one place
    same.rowwise() = Eigen::RowVector3f(1.0f, 2.0f, 3.0f);
    bool oriented = false;
    const core::Points3f est = core::EstimateNormals(same, core::Faces3i(), 16, &oriented);
    for (int64_t i = 0; i < est.rows(); ++i) EXPECT_NEAR(est.row(i).norm(), 1.0f, 1e-5f);
    EXPECT_EQ(core::EstimateNormals(core::Points3f(0, 3), core::Faces3i(), 16, &oriented).rows(),
              0);
}

}  // namespace
}  // namespace utto
