// The committed built-in backbone on SynthRooms VALIDATION seeds (0-9999, never used in
// training): per-point argmax over the ScanNet20 prototypes is far above chance and floor and
// walls are mostly right; the result is deterministic.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "utto/eval/label_set.hpp"
#include "utto/models/backbone.hpp"
#include "utto/models/prompt_templates.hpp"
#include "utto/models/text_encoder.hpp"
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
        double mean_class = 0.0;
        int present = 0;
        for (double c : a.per_class) {
            if (!std::isnan(c)) mean_class += c, ++present;
        }
        mean_class /= present;
        std::printf("validation seed %llu: accuracy %.3f over %lld labelled points, mean class "
                    "accuracy %.3f over %d classes, wall %.3f, floor %.3f\n",
                    static_cast<unsigned long long>(seed), a.accuracy,
                    static_cast<long long>(a.labelled), mean_class, present, a.per_class[0],
                    a.per_class[1]);
        // Chance is 1 / 20 (uniform) and about 0.4 (always "wall"); both are far below.
        EXPECT_GT(a.accuracy, 0.6) << "seed " << seed;
        EXPECT_GT(mean_class, 2.0 / 20.0) << "seed " << seed;
        EXPECT_GT(a.per_class[0], 0.6) << "wall, seed " << seed;
        EXPECT_GT(a.per_class[1], 0.9) << "floor, seed " << seed;
    }
}

TEST(BuiltinBackboneValidation, OpenVocabularyCouchForSofa) {
    // The output is a text-space vector: any class name can be compared with it.
    const auto bb = models::MakeBackbone("builtin");
    const MatrixXfR protos = BuiltinScanNet20Prototypes();
    std::vector<std::string> names = eval::BuiltinLabelSet("scannet20").names;
    for (std::string& n : names) {
        if (n == "sofa") n = "couch";
    }
    const MatrixXfR couch =
        models::MakeTextEncoder("builtin")->Encode(names, models::ClipSevenTemplates()).Prototypes();
    const LabelledPoints pts = RoomVertices(3);
    const MatrixXfR e = bb->Embed(pts.positions, pts.normals);
    const MatrixXfR a = e * protos.transpose(), b = e * couch.transpose();
    int64_t same = 0;
    for (Eigen::Index i = 0; i < e.rows(); ++i) {
        Eigen::Index ia = 0, ib = 0;
        a.row(i).maxCoeff(&ia);
        b.row(i).maxCoeff(&ib);
        same += ia == ib ? 1 : 0;
    }
    EXPECT_GT(double(same) / double(e.rows()), 0.95);
}

TEST(BuiltinBackboneValidation, Deterministic) {
    const auto bb = models::MakeBackbone("builtin");
    const LabelledPoints pts = RoomVertices(5);
    EXPECT_EQ(bb->Embed(pts.positions, pts.normals), bb->Embed(pts.positions, pts.normals));
}

}  // namespace
}  // namespace utto::pipelines
