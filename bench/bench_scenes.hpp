#pragma once
// Scenes shared by the benchmarks.

#include "utto/synth/room.hpp"

namespace utto::bench {

/// Validation room 7 with its mesh subdivided (max_edge_m shrunk by 10% steps) until it has at
/// least 150k vertices; generated once per process.
inline const synth::Room& Room150k() {
    static const synth::Room room = [] {
        synth::RoomOptions o;
        o.seed = 7;
        o.generator = 1;  // the rooms the recorded results were measured on
        for (;; o.max_edge_m *= 0.9) {
            synth::Room r = synth::GenerateRoom(o);
            if (r.mesh.NumVertices() >= 150000) return r;
        }
    }();
    return room;
}

/// Room150k()'s geometry: positions and faces, no labels (what `utto segment` is given).
inline core::Scene Room150kGeometry() {
    const core::Scene& mesh = Room150k().mesh;
    core::Scene geometry;
    geometry.positions = mesh.positions;
    geometry.faces = mesh.faces;
    return geometry;
}

}  // namespace utto::bench
