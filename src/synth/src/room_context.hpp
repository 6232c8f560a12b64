#pragma once
// Private to the room generator: the state shared by the shell and the furnishing steps.

#include <Eigen/Geometry>
#include <vector>

#include "furniture.hpp"
#include "layout.hpp"
#include "utto/synth/mesh_builder.hpp"
#include "utto/synth/room.hpp"

namespace utto::synth::detail {

/// The inner boards of one object (bookshelf, tv stand), local heights lowest first.
struct ShelfLevels {
    int instance = 0;
    std::vector<double> z;
};

struct WindowRef {
    int wall = 0;
    Opening opening;
};

struct RoomContext {
    /// The room's one generator. Draw once per statement: C++ leaves the evaluation order of one
    /// call's arguments to the compiler, so two draws passed to one call give the same seed other
    /// rooms under other compilers. The four places that once did so now draw in statements of
    /// their own, last argument first (the order GCC gave them), so the rooms stayed what they
    /// were; tests/synth/test_room_hashes.cpp pins them.
    core::Rng& rng;
    MeshBuilder& mb;
    Layout& layout;
    Room& room;
    int next_instance = 1;
    std::vector<WindowRef> windows;
    std::vector<ShelfLevels> shelves;  ///< filled by Add for objects with inner boards

    /// Draws `kind` at footprint pose `pose`, base height z0, and records the object.
    int Add(Kind kind, const Pose2& pose, double z0, const Eigen::Vector3d& size);
    /// Places `kind` against a wall (occupying its box) and draws it; false when it does not fit.
    bool AddAgainstWall(Kind kind, double clearance = 0.05, double z0 = 0.0, double gap = 0.01,
                        Pose2* placed = nullptr, Eigen::Vector3d* size_out = nullptr);
    /// Places `kind` in free space with a yaw multiple of 90 degrees; false when it does not fit.
    bool AddFree(Kind kind, double clearance, Pose2* placed = nullptr,
                 Eigen::Vector3d* size_out = nullptr);
    /// Draws a kind at an explicit box if it fits (occupying it); false otherwise.
    bool AddIfFits(Kind kind, const Obb& box, double clearance);
};

/// Adds `count` text items (kinds in turn) with glyphs `relief_m` high to the furnished room,
/// drawing from `rng` only; an item that finds no place is left out.
void AddTextItems(RoomContext& ctx, int count, double relief_m, core::Rng& rng);

/// The oriented box of a room object (its footprint, yaw and z interval).
Obb ObjectBox(const RoomObject& o);

/// Adds the clutter of generator 2 to the furnished room: small furniture ScanNet20 does not
/// score (nightstands, dressers, computer towers, stools), things on tops and shelves (books,
/// boxes, monitors, keyboards, lamps, bottles, plants, televisions, microwaves), on the floor
/// (backpacks, boxes, shoes, suitcases, baskets, clothes) and on walls (whiteboards, mirrors,
/// towels, wall shelves), each labelled with the NYU40 id ScanNet gives it. Draws from `rng` only.
void AddClutter(RoomContext& ctx, core::Rng& rng);

/// Draws the outline and height for a room type into ctx.room.
std::vector<Eigen::Vector2d> DrawOutline(core::Rng& rng, RoomType type, double l_shape_probability,
                                         bool* l_shaped);
/// Cuts doors and windows into the walls, draws floor, walls, openings and (optionally) the
/// ceiling, places curtains beside windows and reserves the space in front of the openings.
void BuildShell(RoomContext& ctx, bool ceiling, double curtain_probability);

}  // namespace utto::synth::detail
