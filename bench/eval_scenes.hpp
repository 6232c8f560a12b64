#pragma once
// The evaluation benchmarks' scene: labelled points on the surface of a box room.

#include <cstdint>
#include <random>
#include <vector>

#include "utto/core/types.hpp"

namespace utto::bench {

constexpr int kEvalVertices = 1000000;

// A point on the surface of a 6 x 5 x 3 m room, sampled by area; its NYU40 label depends on the
// surface and on a 0.5 m grid cell (walls carry pictures, doors, windows; the floor furniture).
inline int LabelAt(float x, float y, float z) {
    static const int kObjects[] = {3,  4,  5,  6,  7,  8,  9,  10, 11, 12,
                                   14, 16, 24, 28, 33, 34, 36, 39, 13, 0};
    const int cell =
        static_cast<int>(x * 2) * 131 + static_cast<int>(y * 2) * 31 + static_cast<int>(z * 2) * 7;
    if (z < 0.01f) return cell % 5 == 0 ? kObjects[cell % 20] : 2;
    if (z > 2.99f) return 22;
    return cell % 4 == 0 ? kObjects[(cell / 4) % 20] : 1;
}

/// `n` points on the surface of a 6 x 5 x 3 m room, with NYU40 labels; `noise` of them relabelled
/// at random.
inline core::Points3f SampleRoom(uint32_t seed, int n, std::vector<int32_t>* labels, double noise) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    core::Points3f p(n, 3);
    labels->resize(n);
    const float area[6] = {30, 30, 18, 18, 15, 15};  // floor, ceiling, 2 long walls, 2 short walls
    for (int i = 0; i < n; ++i) {
        float a = u(rng) * 126.0f;
        int f = 0;
        while (f < 5 && a > area[f]) a -= area[f++];
        const float s = u(rng), t = u(rng);
        float x = 0, y = 0, z = 0;
        switch (f) {
            case 0:
                x = 6 * s, y = 5 * t, z = 0;
                break;
            case 1:
                x = 6 * s, y = 5 * t, z = 3;
                break;
            case 2:
                x = 6 * s, y = 0, z = 3 * t;
                break;
            case 3:
                x = 6 * s, y = 5, z = 3 * t;
                break;
            case 4:
                x = 0, y = 5 * s, z = 3 * t;
                break;
            default:
                x = 6, y = 5 * s, z = 3 * t;
                break;
        }
        p.row(i) << x, y, z;
        int label = LabelAt(x, y, z);
        if (u(rng) < noise) label = static_cast<int>(u(rng) * 41.0f) % 41;
        (*labels)[static_cast<size_t>(i)] = label;
    }
    return p;
}

}  // namespace utto::bench
