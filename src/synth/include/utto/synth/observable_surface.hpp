#pragma once
// The part of a room's reference mesh that a depth camera somewhere in the room's free space can
// see at all. Procedural furniture has faces no camera reaches: sides flush against a wall or
// another object, faces inside other objects, caps resting on the floor. A face is observable
// when from one of its points some ray within `max_angle_deg` of its normal runs `clearance_m`
// (the sensor's minimum range) without a hit to a point inside the room that is not shut in
// (some horizontal ray or the ray up from it runs over 1 m). This is a property
// of the mesh alone (no trajectory); reconstruction completeness can be scored against it.

#include "utto/core/types.hpp"
#include "utto/synth/room.hpp"

namespace utto::synth {

struct ObservableOptions {
    double clearance_m = 0.45;    ///< free run a ray needs (m), > 0
    double max_angle_deg = 75.0;  ///< rays at most this far from the face normal, in (0, 90)
    /// Throws ConfigError naming the field and the bound.
    void Validate() const;
};

/// The faces of `room.mesh` that pass the test, with their vertices (re-indexed, normals and
/// per-vertex / per-face scalars kept). `kept_faces`, when given, receives their indices.
core::Scene ObservableSurface(const Room& room, const ObservableOptions& options = {},
                              std::vector<int64_t>* kept_faces = nullptr);

}  // namespace utto::synth
