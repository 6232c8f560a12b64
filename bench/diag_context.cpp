// The object context of a scene (not a benchmark, not shipped): voxelises a PLY as the built-in
// backbone does (2 cm, normals estimated from the voxel centroids), then prints the patches the
// context takes as structure and the largest objects left, with their statistics.
//
//   diag_context SCENE.ply [OBJECTS=12]
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <tuple>

#include "utto/core/normals.hpp"
#include "utto/io/ply.hpp"
#include "utto/models/context_features.hpp"
#include "utto/models/voxel_grid.hpp"
using namespace utto;
int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: diag_context SCENE.ply [OBJECTS]\n");
        return 2;
    }
    const int show = argc > 2 ? std::atoi(argv[2]) : 12;
    const core::Scene scene = io::ReadPly(argv[1]);
    const core::Points3f none = core::Points3f::Zero(scene.positions.rows(), 3);
    const models::VoxelGrid g = models::Voxelize(scene.positions, none, 0.02f);
    bool oriented = false;
    const core::Points3f normals =
        core::EstimateNormals(g.centroids, core::Faces3i(), 16, &oriented, nullptr);
    std::vector<float> z(static_cast<size_t>(g.NumVoxels()));
    for (int64_t v = 0; v < g.NumVoxels(); ++v) z[size_t(v)] = g.centroids(v, 2);
    std::sort(z.begin(), z.end());
    const float zf = z[size_t(0.02 * double(z.size() - 1))];
    const float zt = z[size_t(0.98 * double(z.size() - 1))];
    const core::MatrixXfR f = models::ComputeContextFeatures(g, normals, zf, zt, {});
    // Group voxels by their patch or object statistics (equal rows of the same columns).
    using Key = std::tuple<float, float, float, float, float>;
    std::map<Key, int> patches, objects;
    std::map<Key, std::pair<float, float>> flags;
    for (int64_t v = 0; v < g.NumVoxels(); ++v) {
        const Key p{f(v, 0), f(v, 2), f(v, 3), f(v, 4), f(v, 5)};
        ++patches[p];
        flags[p] = {f(v, 7), f(v, 8)};
        if (f(v, 7) == 0.0f && f(v, 8) == 0.0f)
            ++objects[{f(v, 9), f(v, 10), f(v, 11), f(v, 12), f(v, 13)}];
    }
    std::printf("%lld voxels, floor %.2f, top %.2f m\nstructure patches:\n",
                (long long)g.NumVoxels(), zf, zt);
    for (const auto& [k, n] : patches) {
        const auto [wall, flat] = flags[k];
        if (wall == 0.0f && flat == 0.0f) continue;
        std::printf("  %s %6d voxels, z %.2f-%.2f, extent %.2f x %.2f\n",
                    wall > 0 ? "wall " : "floor/ceiling", n, std::get<1>(k), std::get<2>(k),
                    std::get<3>(k), std::get<4>(k));
    }
    std::vector<std::pair<int, Key>> big;
    for (const auto& [k, n] : objects) big.emplace_back(n, k);
    std::sort(big.rbegin(), big.rend());
    std::printf("%zu objects; the largest:\n", big.size());
    for (int i = 0; i < std::min<int>(show, int(big.size())); ++i) {
        const auto& [n, k] = big[size_t(i)];
        std::printf("  %6d voxels, z %.2f-%.2f, extent %.2f x %.2f\n", n, std::get<1>(k),
                    std::get<2>(k), std::get<3>(k), std::get<4>(k));
    }
    return 0;
}
