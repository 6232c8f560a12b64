// The committed built-in backbone on SynthRooms VALIDATION seeds (0-9999, never used in
// training): per-point argmax over the ScanNet20 prototypes is far above chance and floor and
// walls are mostly right; the result is deterministic.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "utto/models/backbone.hpp"
#include "utto/pipelines/backbone_training_data.hpp"

namespace utto::pipelines {
namespace {

TEST(BuiltinBackboneValidation, FarAboveChanceOnValidationSeeds) {
    const auto bb = models::MakeBackbone("builtin");
    const MatrixXfR protos = BuiltinScanNet20Prototypes();
    ASSERT_EQ(protos.rows(), 20);
    for (uint64_t seed : {uint64_t{3}, uint64_t{7}}) {
        LabelledPoints pts = RoomVertices(seed);
        Augment(0.7, 1.05, Eigen::Vector3d(0.3, -0.2, 0.0), &pts);  // a TTA-like view
        const PointAccuracy a = BackboneAccuracy(*bb, pts, protos);
        std::printf("validation seed %llu: accuracy %.3f over %lld labelled points, wall %.3f, "
                    "floor %.3f\n",
                    static_cast<unsigned long long>(seed), a.accuracy,
                    static_cast<long long>(a.labelled), a.per_class[0], a.per_class[1]);
        EXPECT_GT(a.accuracy, 2.0 * 0.05 * 4.0) << "seed " << seed;  // > 8x uniform chance
        EXPECT_GT(a.per_class[0], 0.6) << "wall, seed " << seed;
        EXPECT_GT(a.per_class[1], 0.8) << "floor, seed " << seed;
    }
}

TEST(BuiltinBackboneValidation, Deterministic) {
    const auto bb = models::MakeBackbone("builtin");
    const LabelledPoints pts = RoomVertices(5);
    EXPECT_EQ(bb->Embed(pts.positions, pts.normals), bb->Embed(pts.positions, pts.normals));
}

}  // namespace
}  // namespace utto::pipelines
