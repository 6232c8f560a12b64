// ObservableSurface on hand-made rooms whose hidden faces are known: a box's cap resting on the
// floor, a box's side flush against a wall and a small box shut inside a bigger one go; the floor,
// the walls and the outer faces stay. A generated room keeps most of its area.
#include <gtest/gtest.h>

#include <algorithm>

#include "utto/core/error.hpp"
#include "utto/synth/mesh_builder.hpp"
#include "utto/synth/observable_surface.hpp"

namespace {

using namespace utto::synth;

// A 4 x 4 x 2.5 m room (floor, four walls facing in) with boxes; labels tell the parts apart.
Room BoxRoom() {
    Room room;
    room.height = 2.5;
    room.outline = {{0, 0}, {4, 0}, {4, 4}, {0, 4}};
    MeshBuilder mb(0.25);
    mb.SetLabel(2, 1);
    mb.AddQuad({0, 0, 0}, {4, 0, 0}, {0, 4, 0}, {0, 0, 1});
    mb.SetLabel(1, 2);
    mb.AddQuad({0, 0, 0}, {4, 0, 0}, {0, 0, 2.5}, {0, 1, 0});
    mb.AddQuad({4, 0, 0}, {0, 4, 0}, {0, 0, 2.5}, {-1, 0, 0});
    mb.AddQuad({0, 4, 0}, {4, 0, 0}, {0, 0, 2.5}, {0, -1, 0});
    mb.AddQuad({0, 0, 0}, {0, 4, 0}, {0, 0, 2.5}, {1, 0, 0});
    mb.SetLabel(3, 3);
    mb.AddBox({1.0, 1.0, 0.0}, {1.6, 1.6, 0.8}, true);  // with a bottom cap on the floor
    mb.SetLabel(4, 4);
    mb.AddBox({2.5, 3.5, 0.2}, {3.5, 4.0, 1.0}, true);  // its +y side flush with the wall y = 4
    mb.SetLabel(5, 5);
    mb.AddBox({2.0, 0.5, 0.0}, {2.6, 1.1, 0.55}, false);  // a closed cabinet ...
    mb.SetLabel(6, 6);
    mb.AddBox({2.1, 0.6, 0.05}, {2.5, 1.0, 0.45}, true);  // ... with a box shut inside (10 cm gaps)
    room.mesh = mb.Build();
    return room;
}

// Faces of `label` whose normal is `n`, in the input and in the output.
std::pair<int, int> Count(const utto::core::Scene& in, const utto::core::Scene& out, int label,
                          const Eigen::Vector3f& n) {
    auto count = [&](const utto::core::Scene& s) {
        int c = 0;
        for (Eigen::Index f = 0; f < s.faces.rows(); ++f) {
            if (static_cast<int>(s.face_scalars.at("label")[static_cast<size_t>(f)]) != label)
                continue;
            const Eigen::Vector3f a = s.positions.row(s.faces(f, 0)),
                                  b = s.positions.row(s.faces(f, 1)),
                                  c3 = s.positions.row(s.faces(f, 2));
            c += (b - a).cross(c3 - a).normalized().dot(n) > 0.99f ? 1 : 0;
        }
        return c;
    };
    return {count(in), count(out)};
}

TEST(ObservableSurface, DropsHiddenFacesKeepsVisibleOnes) {
    const Room room = BoxRoom();
    std::vector<int64_t> kept;
    const utto::core::Scene out = ObservableSurface(room, {}, &kept);
    EXPECT_EQ(out.faces.rows(), static_cast<Eigen::Index>(kept.size()));
    const Eigen::Vector3f up(0, 0, 1), down(0, 0, -1), py(0, 1, 0), my(0, -1, 0);
    auto gone = [&](int label, const Eigen::Vector3f& n) {
        const auto [a, b] = Count(room.mesh, out, label, n);
        EXPECT_GT(a, 0) << label;
        EXPECT_EQ(b, 0) << "label " << label << " normal " << n.transpose();
    };
    auto stays = [&](int label, const Eigen::Vector3f& n) {
        const auto [a, b] = Count(room.mesh, out, label, n);
        EXPECT_GT(a, 0) << label;
        EXPECT_EQ(b, a) << "label " << label << " normal " << n.transpose();
    };
    gone(3, down);  // cap on the floor
    stays(3, up);
    stays(3, my);
    gone(4, py);  // flush with the wall
    stays(4, my);
    stays(4, down);  // 0.2 m above the floor: seen from the side, under it
    gone(6, up);     // inside the cabinet
    gone(6, my);
    stays(5, up);
    stays(1, py);  // the walls
    // The floor: faces wholly under a box standing on it (the capped box, the cabinet) go,
    // faces clear of both footprints stay.
    auto in_box = [](const Eigen::Vector3f& p, float x0, float y0, float x1, float y1, float m) {
        return p.x() >= x0 - m && p.x() <= x1 + m && p.y() >= y0 - m && p.y() <= y1 + m;
    };
    for (Eigen::Index f = 0; f < room.mesh.faces.rows(); ++f) {
        if (room.mesh.face_scalars.at("label")[static_cast<size_t>(f)] != 2) continue;
        int under = 0, clear = 0;
        for (int k = 0; k < 3; ++k) {
            const Eigen::Vector3f p = room.mesh.positions.row(room.mesh.faces(f, k));
            under +=
                in_box(p, 1.0f, 1.0f, 1.6f, 1.6f, 1e-4f) || in_box(p, 2.0f, 0.5f, 2.6f, 1.1f, 1e-4f)
                    ? 1
                    : 0;
            clear += !in_box(p, 1.0f, 1.0f, 1.6f, 1.6f, 0.01f) &&
                             !in_box(p, 2.0f, 0.5f, 2.6f, 1.1f, 0.01f)
                         ? 1
                         : 0;
        }
        const bool kept_f = std::find(kept.begin(), kept.end(), f) != kept.end();
        if (under == 3) {
            EXPECT_FALSE(kept_f) << "floor face " << f;
        }
        if (clear == 3) {
            EXPECT_TRUE(kept_f) << "floor face " << f;
        }
    }
    // Vertex scalars follow their vertices.
    ASSERT_EQ(out.scalars.at("label").size(), static_cast<size_t>(out.NumVertices()));
    for (Eigen::Index f = 0; f < out.faces.rows(); ++f)
        EXPECT_EQ(out.scalars.at("label")[static_cast<size_t>(out.faces(f, 0))],
                  out.face_scalars.at("label")[static_cast<size_t>(f)]);
}

TEST(ObservableSurface, GeneratedRoomKeepsMostOfItsFacesAndValidates) {
    RoomOptions ro;
    ro.seed = 3;
    const Room room = GenerateRoom(ro);
    const utto::core::Scene out = ObservableSurface(room);
    EXPECT_GT(out.faces.rows(), room.mesh.faces.rows() / 2);
    EXPECT_LT(out.faces.rows(), room.mesh.faces.rows());
    ObservableOptions bad;
    bad.max_angle_deg = 90.0;
    EXPECT_THROW(ObservableSurface(room, bad), utto::core::ConfigError);
}

}  // namespace
