// Writes a planted scene of N vertices (random points in a 6 x 4 x 0.5 m slab, normals +Z) as a
// binary PLY, for end-to-end runs of `utto tta-plan` / `utto refine` at a chosen size.
// Usage: make_planted_scene N OUT.ply
#include <cstdio>
#include <cstdlib>

#include "../tests/support/planted.hpp"
#include "utto/io/ply.hpp"

int main(int argc, char** argv) {
    if (argc != 3) {
        std::fprintf(stderr, "usage: %s N OUT.ply\n", argv[0]);
        return 1;
    }
    const auto n = std::strtoll(argv[1], nullptr, 10);
    const utto::testing::PlantedScene p = utto::testing::MakePlantedScene(n, 20, 8, 1);
    utto::io::WritePly(argv[2], p.scene);
    return 0;
}
