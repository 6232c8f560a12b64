#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "../common/data_dir.hpp"
#include "utto/core/error.hpp"
#include "utto/render/depth_renderer.hpp"
#include "utto/synth/labels.hpp"
#include "utto/synth/room.hpp"
#include "utto/synth/trajectory.hpp"

namespace {

using namespace utto::synth;

constexpr int kSeeds = 20;

const Room& CachedRoom(uint64_t seed, int generator = kLatestGenerator) {
    static std::map<std::pair<uint64_t, int>, Room> cache;
    auto it = cache.find({seed, generator});
    if (it == cache.end()) {
        RoomOptions o;
        o.seed = seed;
        o.generator = generator;
        it = cache.emplace(std::make_pair(seed, generator), GenerateRoom(o)).first;
    }
    return it->second;
}

// Point in the object's local box frame.
Eigen::Vector3d Local(const RoomObject& o, const Eigen::Vector3f& p) {
    const Eigen::Vector3d d = p.cast<double>() - o.center;
    const double c = std::cos(o.yaw), s = std::sin(o.yaw);
    return {c * d.x() + s * d.y(), -s * d.x() + c * d.y(), d.z()};
}

bool StrictlyInside(const RoomObject& o, const Eigen::Vector3f& p, double shrink) {
    const Eigen::Vector3d l = Local(o, p);
    return std::abs(l.x()) < 0.5 * o.size.x() - shrink &&
           std::abs(l.y()) < 0.5 * o.size.y() - shrink &&
           std::abs(l.z()) < 0.5 * o.size.z() - shrink;
}

TEST(RoomGenerator, SameSeedSameRoomOtherSeedOtherRoom) {
    RoomOptions o;
    o.seed = 12345;
    const Room a = GenerateRoom(o), b = GenerateRoom(o);
    ASSERT_EQ(a.mesh.positions.rows(), b.mesh.positions.rows());
    EXPECT_TRUE(a.mesh.positions == b.mesh.positions);
    EXPECT_TRUE(a.mesh.faces == b.mesh.faces);
    EXPECT_EQ(a.mesh.scalars.at("label"), b.mesh.scalars.at("label"));
    o.seed = 12346;
    const Room c = GenerateRoom(o);
    EXPECT_FALSE(a.mesh.positions.rows() == c.mesh.positions.rows() &&
                 a.mesh.positions == c.mesh.positions);
}

TEST(RoomGenerator, EveryRoomHasFloorWallsAndFiveOtherScanNet20Classes) {
    std::set<RoomType> types;
    for (uint64_t seed = 0; seed < kSeeds; ++seed) {
        const Room& room = CachedRoom(seed, 1);  // generator 2 adds clutter only (test below)
        types.insert(room.type);
        std::set<int> labels;
        for (double l : room.mesh.face_scalars.at("label")) labels.insert(static_cast<int>(l));
        EXPECT_TRUE(labels.count(nyu40::kFloor)) << "seed " << seed;
        EXPECT_TRUE(labels.count(nyu40::kWall)) << "seed " << seed;
        int others = 0;
        for (int l : labels) {
            EXPECT_TRUE(nyu40::IsScanNet20(l) || l == nyu40::kCeiling)
                << "seed " << seed << " label " << l;
            others += nyu40::IsScanNet20(l) && l != nyu40::kFloor && l != nyu40::kWall ? 1 : 0;
        }
        EXPECT_GE(others, 5) << "seed " << seed << " (" << RoomTypeName(room.type) << ")";
        // Real sizes: 3-8 m sides, 2.5-3 m high.
        EXPECT_GE(room.height, 2.5);
        EXPECT_LE(room.height, 3.0);
    }
    EXPECT_EQ(types.size(), 5U) << "all five room types within " << kSeeds << " seeds";
}

TEST(RoomGenerator, VertexAndFaceLabelsAgreeAndInstancesAreObjects) {
    const Room& room = CachedRoom(3);
    const auto& vl = room.mesh.scalars.at("label");
    const auto& vi = room.mesh.scalars.at("instance");
    const auto& fl = room.mesh.face_scalars.at("label");
    const auto& fi = room.mesh.face_scalars.at("instance");
    std::map<int, int> instance_label;
    for (const RoomObject& o : room.objects) instance_label[o.instance] = o.label;
    for (Eigen::Index f = 0; f < room.mesh.faces.rows(); ++f) {
        for (int k = 0; k < 3; ++k) {
            const auto v = static_cast<size_t>(room.mesh.faces(f, k));
            ASSERT_EQ(vl[v], fl[static_cast<size_t>(f)]);
            ASSERT_EQ(vi[v], fi[static_cast<size_t>(f)]);
        }
        ASSERT_EQ(instance_label.at(static_cast<int>(fi[static_cast<size_t>(f)])),
                  static_cast<int>(fl[static_cast<size_t>(f)]));
    }
}

// Generator 2 draws generator 1's room and adds clutter after it: the first vertices, faces and
// objects are generator 1's exactly, and nothing added carries a ScanNet20 label.
TEST(RoomGenerator, GeneratorTwoIsGeneratorOneWithClutterOutsideScanNet20) {
    std::set<std::string> categories;
    int added = 0;
    for (uint64_t seed = 0; seed < kSeeds; ++seed) {
        const Room& a = CachedRoom(seed, 1);
        const Room& b = CachedRoom(seed, 2);
        EXPECT_EQ(a.generator, 1);
        EXPECT_EQ(b.generator, 2);
        const Eigen::Index n = a.mesh.positions.rows(), f = a.mesh.faces.rows();
        ASSERT_GE(b.mesh.positions.rows(), n) << "seed " << seed;
        EXPECT_TRUE(b.mesh.positions.topRows(n) == a.mesh.positions) << "seed " << seed;
        EXPECT_TRUE(b.mesh.faces.topRows(f) == a.mesh.faces) << "seed " << seed;
        const auto& la = a.mesh.scalars.at("label");
        const auto& lb = b.mesh.scalars.at("label");
        for (Eigen::Index v = 0; v < b.mesh.positions.rows(); ++v) {
            if (v < n)
                ASSERT_EQ(lb[size_t(v)], la[size_t(v)]) << "seed " << seed << " vertex " << v;
            else
                ASSERT_FALSE(nyu40::IsScanNet20(static_cast<int>(lb[size_t(v)])))
                    << "seed " << seed << " vertex " << v;
        }
        ASSERT_GE(b.objects.size(), a.objects.size());
        for (size_t k = 0; k < b.objects.size(); ++k) {
            const RoomObject& o = b.objects[k];
            if (k < a.objects.size()) {
                EXPECT_EQ(o.instance, a.objects[k].instance);
                EXPECT_EQ(o.category, a.objects[k].category);
                EXPECT_TRUE(o.center == a.objects[k].center);
                continue;
            }
            EXPECT_FALSE(nyu40::IsScanNet20(o.label)) << "seed " << seed << " " << o.category;
            EXPECT_FALSE(o.structural);
            categories.insert(o.category);
            ++added;
        }
    }
    EXPECT_GE(added, 8 * kSeeds) << "clutter objects in " << kSeeds << " rooms";
    EXPECT_GE(categories.size(), 18U) << "clutter categories in " << kSeeds << " rooms";
}

// max_edge_m sets the reference mesh's vertex spacing only: a finer grid draws the same objects
// (the layout's draws do not depend on it) with about twice the vertices per halving and edges no
// longer than the grid's cell diagonals.
TEST(RoomGenerator, MaxEdgeSetsTheSpacingNotTheRoom) {
    for (uint64_t seed = 0; seed < 3; ++seed) {
        const Room& coarse = CachedRoom(seed);
        RoomOptions o;
        o.seed = seed;
        o.max_edge_m = 0.05;
        const Room fine = GenerateRoom(o);
        ASSERT_EQ(fine.objects.size(), coarse.objects.size()) << "seed " << seed;
        for (size_t k = 0; k < fine.objects.size(); ++k) {
            EXPECT_EQ(fine.objects[k].category, coarse.objects[k].category);
            EXPECT_TRUE(fine.objects[k].center == coarse.objects[k].center);
            EXPECT_TRUE(fine.objects[k].size == coarse.objects[k].size);
        }
        EXPECT_GE(fine.mesh.positions.rows(), 2 * coarse.mesh.positions.rows()) << "seed " << seed;
        const auto& l = fine.mesh.scalars.at("label");
        const auto& lc = coarse.mesh.scalars.at("label");
        EXPECT_EQ(std::set<double>(l.begin(), l.end()), std::set<double>(lc.begin(), lc.end()));
        std::vector<double> edges;
        const auto& f = fine.mesh.faces;
        for (Eigen::Index t = 0; t < f.rows(); ++t)
            for (int j = 0; j < 3; ++j)
                edges.push_back(
                    (fine.mesh.positions.row(f(t, j)) - fine.mesh.positions.row(f(t, (j + 1) % 3)))
                        .norm());
        std::nth_element(edges.begin(), edges.begin() + edges.size() / 2, edges.end());
        EXPECT_LE(edges[edges.size() / 2], 0.05 * std::sqrt(2.0) + 1e-6) << "seed " << seed;
    }
}

// Generator 1's surfaces are all matte; generator 2's windows, monitors, televisions and mirrors
// are specular, and InstanceMaterials indexes every object's material by its instance id.
TEST(RoomGenerator, MaterialsByGeneratorAndInstance) {
    int dark = 0, specular = 0;
    for (uint64_t seed = 0; seed < kSeeds; ++seed) {
        for (const RoomObject& o : CachedRoom(seed, 1).objects)
            EXPECT_EQ(o.material, Material::kMatte) << "seed " << seed << " " << o.category;
        const Room& room = CachedRoom(seed, 2);
        const std::vector<Material> m = InstanceMaterials(room);
        ASSERT_FALSE(m.empty());
        EXPECT_EQ(m[0], Material::kMatte);  // instance 0: no object
        for (const RoomObject& o : room.objects) {
            ASSERT_LT(static_cast<size_t>(o.instance), m.size());
            EXPECT_EQ(m[static_cast<size_t>(o.instance)], o.material);
            if (o.label == nyu40::kWindow || o.category == "monitor" || o.category == "tv" ||
                o.label == nyu40::kMirror) {
                EXPECT_EQ(o.material, Material::kSpecular) << "seed " << seed << " " << o.category;
            }
            if (o.structural && o.label != nyu40::kWindow) {
                EXPECT_EQ(o.material, Material::kMatte) << "seed " << seed << " " << o.category;
            }
            dark += o.material == Material::kDark ? 1 : 0;
            specular += o.material == Material::kSpecular ? 1 : 0;
        }
    }
    EXPECT_GT(dark, kSeeds);  // about one piece of furniture in eight
    EXPECT_GT(specular, kSeeds);
    EXPECT_EQ(MaterialName(Material::kDark), "dark");
}

// What stands on a bookshelf's or tv stand's inner boards lies inside its box by design.
bool OnItsShelves(const RoomObject& thing, const RoomObject& furniture) {
    return (thing.label == nyu40::kBooks || thing.label == nyu40::kBox) &&
           (furniture.label == nyu40::kBookshelf || furniture.category == "tv stand");
}

TEST(RoomGenerator, FurnitureStaysInItsBoxInsideTheRoomAndNeverInterpenetrates) {
    for (int generator = 1; generator <= kLatestGenerator; ++generator)
        for (uint64_t seed = 0; seed < kSeeds; ++seed) {
            const Room& room = CachedRoom(seed, generator);
            std::map<int, std::vector<Eigen::Vector3f>> verts;
            const auto& vi = room.mesh.scalars.at("instance");
            for (Eigen::Index v = 0; v < room.mesh.positions.rows(); ++v) {
                verts[static_cast<int>(vi[static_cast<size_t>(v)])].push_back(
                    room.mesh.positions.row(v));
            }
            std::vector<const RoomObject*> furniture;
            for (const RoomObject& o : room.objects) {
                if (!o.structural) furniture.push_back(&o);
            }
            for (const RoomObject* a : furniture) {
                for (const Eigen::Vector3f& p : verts[a->instance]) {
                    const Eigen::Vector3d l = Local(*a, p);
                    ASSERT_LE(std::abs(l.x()), 0.5 * a->size.x() + 1e-3)
                        << "seed " << seed << " " << a->category;
                    ASSERT_LE(std::abs(l.y()), 0.5 * a->size.y() + 1e-3)
                        << "seed " << seed << " " << a->category;
                    ASSERT_LE(std::abs(l.z()), 0.5 * a->size.z() + 1e-3)
                        << "seed " << seed << " " << a->category;
                    ASSERT_TRUE(InsidePolygon(room.outline, p.x(), p.y()))
                        << "seed " << seed << " " << a->category;
                    ASSERT_GE(p.z(), -1e-4F);
                    ASSERT_LE(p.z(), room.height);
                }
                for (const RoomObject* b : furniture) {
                    if (a == b || OnItsShelves(*a, *b)) continue;
                    for (const Eigen::Vector3f& p : verts[a->instance]) {
                        ASSERT_FALSE(StrictlyInside(*b, p, 2e-3))
                            << "generator " << generator << " seed " << seed << ": " << a->category
                            << " " << a->instance << " inside " << b->category << " "
                            << b->instance;
                    }
                }
            }
        }
}

// Looking at the centre of every door and window from inside the room sees that door or window,
// not wall: the openings are cut into the walls.
TEST(RoomGenerator, DoorsAndWindowsAreCutIntoWalls) {
    int openings = 0;
    for (uint64_t seed = 0; seed < 10; ++seed) {
        const Room& room = CachedRoom(seed);
        const utto::render::DepthRenderer renderer(room.mesh);
        for (const RoomObject& o : room.objects) {
            if (o.label != nyu40::kDoor && o.label != nyu40::kWindow) continue;
            const Eigen::Vector2d front(-std::sin(o.yaw), std::cos(o.yaw));  // into the room
            const Eigen::Vector2d eye = o.center.head<2>() + 1.0 * front;
            const double z = o.label == nyu40::kDoor ? 1.5 : o.center.z();
            Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
            pose.linear() = LookRotation(std::atan2(-front.y(), -front.x()), 0.0, 0.0);
            pose.translation() = Eigen::Vector3d(eye.x(), eye.y(), z);
            utto::render::PinholeIntrinsics k;
            k.width = k.height = 9;
            k.fx = k.fy = 20.0;
            k.cx = k.cy = 4.0;
            const utto::render::DepthFrame f = renderer.Render(pose, k);
            // The centre pixel may see a closer object (furniture may stand in front of a window
            // below its sill, a curtain); it must never be the wall.
            EXPECT_NE(f.label[4 * 9 + 4], nyu40::kWall)
                << "seed " << seed << " instance " << o.instance;
            EXPECT_GT(f.depth[4 * 9 + 4], 0.0F)
                << "seed " << seed << " " << o.category << " " << o.instance << " yaw " << o.yaw
                << " c " << o.center.transpose();
            openings += f.label[4 * 9 + 4] == o.label ? 1 : 0;
        }
    }
    EXPECT_GE(openings, 15);
}

// The object categories are ScanNet raw categories whose nyu40id (scannetv2-labels.combined.tsv)
// is the label the generator gave.
TEST(RoomGenerator, CategoriesMapToTheirNyu40IdInScanNetLabels) {
    UTTO_REQUIRE_DATA("labels/openscene/scannetv2-labels.combined.tsv");
    const std::string dir = utto::testing::DataDir();
    std::ifstream in(dir + "/labels/openscene/scannetv2-labels.combined.tsv");
    ASSERT_TRUE(in) << "ScanNet label table under " << dir << " (set UTTO_DATA_DIR)";
    std::map<std::string, int> nyu40_of;
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
        std::vector<std::string> cols;
        std::stringstream ss(line);
        std::string c;
        while (std::getline(ss, c, '\t')) cols.push_back(c);
        if (cols.size() > 4 && !cols[4].empty()) nyu40_of.emplace(cols[2], std::stoi(cols[4]));
    }
    ASSERT_GT(nyu40_of.size(), 500U);
    std::set<std::string> seen;
    for (uint64_t seed = 0; seed < kSeeds; ++seed) {
        for (const RoomObject& o : CachedRoom(seed).objects) {
            ASSERT_TRUE(nyu40_of.count(o.category)) << o.category;
            EXPECT_EQ(nyu40_of.at(o.category), o.label) << o.category;
            seen.insert(o.category);
        }
    }
    EXPECT_GE(seen.size(), 20U);
}

TEST(RoomGenerator, OptionsAreValidated) {
    RoomOptions o;
    o.max_edge_m = 0.0;
    EXPECT_THROW(GenerateRoom(o), utto::core::ConfigError);
    o = RoomOptions{};
    o.ceiling_probability = 1.5;
    EXPECT_THROW(o.Validate(), utto::core::ConfigError);
    for (const int g : {0, kLatestGenerator + 1}) {
        o = RoomOptions{};
        o.generator = g;
        try {
            o.Validate();
            ADD_FAILURE() << "generator " << g << " accepted";
        } catch (const utto::core::ConfigError& e) {
            EXPECT_NE(std::string(e.what()).find("room.generator"), std::string::npos) << e.what();
        }
    }
    o = RoomOptions{};
    o.type = RoomType::kBathroom;
    o.seed = 99;
    EXPECT_EQ(GenerateRoom(o).type, RoomType::kBathroom);
}

}  // namespace
