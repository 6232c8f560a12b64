// Validation of the built-in backbone (not a benchmark, not shipped): per-point argmax
// over the ScanNet20 prototypes (identity view) on each SynthRooms validation seed's whole room
// (its mesh vertices) and on the part its default 300-frame scan sees (RoomScanSamples at 2 cm,
// no noise): point accuracy and the mean of the per-class accuracies over the classes present.
//
//   diag_backbone BACKBONE SEED [SEED ...]     e.g. diag_backbone builtin 0 1 2 3 4 5 6 7 8 9
//                                              (builtin:FILE for other weights)
#include <cstdio>
#include <cstdlib>

#include "utto/models/backbone.hpp"
#include "utto/training/backbone_training_data.hpp"
using namespace utto;
int main(int argc, char** argv) {
    if (argc < 3) {
        std::fprintf(stderr, "usage: diag_backbone BACKBONE SEED [SEED ...]\n");
        return 2;
    }
    const auto bb = models::MakeBackbone(argv[1]);
    const core::MatrixXfR protos = training::BuiltinScanNet20Prototypes();
    double s1 = 0, s2 = 0, m1 = 0, m2 = 0;
    int n = 0;
    for (int a = 2; a < argc; ++a) {
        const uint64_t seed = std::strtoull(argv[a], nullptr, 10);
        const auto full = training::BackboneAccuracy(*bb, training::RoomVertices(seed), protos);
        const auto part =
            training::BackboneAccuracy(*bb, training::RoomScanSamples(seed, 0.02, 0.0, 7), protos);
        const double full_class = training::MeanClassAccuracy(full),
                     part_class = training::MeanClassAccuracy(part);
        std::printf("seed %llu: whole %.3f (class %.3f), scanned part %.3f (class %.3f)\n",
                    static_cast<unsigned long long>(seed), full.accuracy, full_class, part.accuracy,
                    part_class);
        s1 += full.accuracy;
        s2 += part.accuracy;
        m1 += full_class;
        m2 += part_class;
        ++n;
    }
    std::printf("mean: whole %.3f (class %.3f), scanned part %.3f (class %.3f)\n", s1 / n, m1 / n,
                s2 / n, m2 / n);
}
