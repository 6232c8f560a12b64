#pragma once
// Procedural indoor rooms: a floor outline (rectangle or L), walls with doors and windows cut in,
// an optional ceiling and furniture of the ScanNet20 categories at real-world sizes, placed
// without interpenetration. The same options give the same room, byte for byte.

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "utto/core/types.hpp"
#include "utto/synth/text_items.hpp"

namespace utto::synth {

enum class RoomType { kBedroom, kOffice, kLivingRoom, kKitchen, kBathroom };

/// Lower-case name ("bedroom", "office", "living_room", "kitchen", "bathroom").
std::string_view RoomTypeName(RoomType type);
/// Inverse of RoomTypeName; empty when `name` is none of them.
std::optional<RoomType> ParseRoomType(std::string_view name);

/// The newest room generator version. 1: furniture of the ScanNet20 categories only; 2: the same
/// rooms with the clutter real scans hold (things on tops, shelves, floors and walls, and small
/// furniture ScanNet20 does not score), drawn from a stream of their own: the shell and the
/// furniture are generator 1's, vertex for vertex, and every ScanNet20 label with them.
inline constexpr int kLatestGenerator = 2;

struct RoomOptions {
    uint64_t seed = 0;
    int generator = kLatestGenerator;  ///< 1 or 2: see kLatestGenerator
    std::optional<RoomType> type;      ///< empty: drawn from the seed
    double max_edge_m = 0.1;           ///< faces are subdivided so no grid edge is longer
    double ceiling_probability = 0.5;  ///< chance that the room has a ceiling (NYU40 22)
    double l_shape_probability = 0.3;  ///< chance of an L-shaped outline (not for bathrooms)
    int min_other_classes = 5;         ///< ScanNet20 classes besides wall and floor to guarantee
    /// Text-bearing items (text_items.hpp) added to the furnished room, kinds in turn: cards,
    /// booklets and keyboards on tables, desks or counters, posters and door plates on walls. They
    /// draw from a generator of their own: the rest of the room is the room without them.
    int text_items = 0;
    double text_relief_mm = 0.0;  ///< how far their glyphs stand out (0: print only, flat mesh)
    /// Throws ConfigError naming the field and the bound.
    void Validate() const;
};

/// How a surface answers a structured-light sensor (SensorNoise): matte returns everywhere; dark
/// (black leather, dark wood) absorbs, returning only towards frontal views; specular (glass,
/// screens, mirrors, steel) returns only close to its normal.
enum class Material { kMatte, kDark, kSpecular };

/// Lower-case name ("matte", "dark", "specular").
std::string_view MaterialName(Material material);

/// One instance of the room: furniture, a wall, the floor, a door... with its oriented box.
struct RoomObject {
    int instance = 0;                 ///< unique in the room, >= 1; the mesh's "instance" scalar
    int label = 0;                    ///< NYU40 id; the mesh's "label" scalar
    std::string category;             ///< a ScanNet raw category of that NYU40 id ("office chair")
    Eigen::Vector3d center{0, 0, 0};  ///< box centre, world frame
    Eigen::Vector3d size{0, 0, 0};    ///< extents along the box's local x, y (front), z
    double yaw = 0.0;                 ///< rotation of the local frame about +Z (radians)
    bool structural = false;          ///< floor, wall, ceiling, door or window
    Material material = Material::kMatte;  ///< generator 2 draws dark and specular surfaces
};

struct Room {
    uint64_t seed = 0;
    int generator = kLatestGenerator;  ///< the version that drew it
    RoomType type = RoomType::kBedroom;
    bool l_shaped = false;
    bool has_ceiling = false;
    double height = 0.0;                   ///< floor to ceiling, metres
    std::vector<Eigen::Vector2d> outline;  ///< floor polygon, counter-clockwise, z = 0
    core::Scene mesh;                  ///< triangles with "label"/"instance" per vertex and face
    std::vector<RoomObject> objects;   ///< ordered by instance id
    std::vector<TextItem> text_items;  ///< each also in `objects` (same instance)
    int attempts = 1;                  ///< layouts drawn until the class guarantee held
};

/// Generates the room for `options` (deterministic in options.seed).
Room GenerateRoom(const RoomOptions& options);

/// The material of every instance id of `room`, indexed by instance (0: none, matte).
std::vector<Material> InstanceMaterials(const Room& room);

/// True when (x, y) lies inside the polygon (even-odd rule).
bool InsidePolygon(const std::vector<Eigen::Vector2d>& polygon, double x, double y);

}  // namespace utto::synth
