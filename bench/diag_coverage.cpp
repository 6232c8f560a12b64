// Diagnosis harness for the completeness bound (F@5cm against the whole reference; not part of
// the product): how much of a SynthRooms reference mesh 300 frames can see at all, with perfect
// poses. For one room it prints the share of the reference's area that synth::ScannedSurface
// keeps (seen by some frame, within the sensor's 0.4-4.5 m, not hidden, under 85 deg of
// incidence) for
//   - the default scan (`utto synth`'s walk and planned views),
//   - the default walk's positions with the view spinning 2, 3 or 4 turns over the scan (pitch
//     between -35 and +5 deg, a period of 1.5 turns),
//   - spins on the spot: K centres (the free floor points farthest from each other, 0.5 m clear of
//     furniture footprints and 0.6 m of the walls), 300 / K frames each, two turns at 1.4 m, the
//     first looking 35 deg down, the second 5 deg up; and the same with 900 frames per centre (a
//     bound that ignores the frame budget).
// Tracking and driving between the centres are not considered: this bounds recall, it does not
// say that such a scan can be tracked (README, "SynthRooms").
//
//   diag_coverage SEED [SEED ...]
//   DIAG_OUT=DIR diag_coverage SEED ...     also writes DIR/gt_SEED.ply and DIR/spins4_SEED.ply
//   (four
//                                           centres) for `utto eval-recon --align none`
//   SPINS_ONLY=1 diag_coverage SEED ...     only the default scan and the spinning walk
//   NODDING_OUT=DIR diag_coverage SEED ...  instead: 3 and 4 centres, one turn each, nodding twice
//   a
//                                           turn between -35 and +5 deg (DIR/nodK_SEED.ply,
//                                           DIR/gt_SEED.ply)
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "utto/io/ply.hpp"
#include "utto/synth/scanned_surface.hpp"
#include "utto/synth/synth.hpp"

namespace {

using namespace utto;

double Area(const core::Scene& m) {
    double a = 0;
    for (Eigen::Index f = 0; f < m.faces.rows(); ++f) {
        const Eigen::Vector3d p0 = m.positions.row(m.faces(f, 0)).transpose().cast<double>();
        const Eigen::Vector3d p1 = m.positions.row(m.faces(f, 1)).transpose().cast<double>();
        const Eigen::Vector3d p2 = m.positions.row(m.faces(f, 2)).transpose().cast<double>();
        a += 0.5 * (p1 - p0).cross(p2 - p0).norm();
    }
    return a;
}

double SegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                       const Eigen::Vector2d& b) {
    const Eigen::Vector2d ab = b - a;
    const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    return (p - (a + t * ab)).norm();
}

// Free floor points on a 10 cm grid: inside the outline, 0.6 m from the walls, 0.5 m outside
// every non-structural object's footprint.
std::vector<Eigen::Vector2d> FreePoints(const synth::Room& room) {
    Eigen::Vector2d lo = room.outline.front(), hi = lo;
    for (const auto& p : room.outline) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    std::vector<Eigen::Vector2d> out;
    for (double x = lo.x(); x <= hi.x(); x += 0.1)
        for (double y = lo.y(); y <= hi.y(); y += 0.1) {
            const Eigen::Vector2d p(x, y);
            if (!synth::InsidePolygon(room.outline, x, y)) continue;
            double wall = 1e9;
            for (size_t i = 0; i < room.outline.size(); ++i)
                wall = std::min(wall, SegmentDistance(p, room.outline[i],
                                                      room.outline[(i + 1) % room.outline.size()]));
            if (wall < 0.6) continue;
            bool clear = true;
            for (const auto& o : room.objects) {
                if (o.structural) continue;
                const Eigen::Rotation2Dd r(-o.yaw);
                const Eigen::Vector2d local = r * (p - o.center.head<2>());
                const Eigen::Vector2d outside =
                    (local.cwiseAbs() - 0.5 * o.size.head<2>()).cwiseMax(0.0);
                if (outside.norm() < 0.5) clear = false;
            }
            if (clear) out.push_back(p);
        }
    return out;
}

// K points spread by farthest-point sampling, starting from the one nearest the centroid.
std::vector<Eigen::Vector2d> Centres(const std::vector<Eigen::Vector2d>& free, int k) {
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const auto& p : free) mean += p;
    mean /= static_cast<double>(free.size());
    size_t best = 0;
    for (size_t i = 0; i < free.size(); ++i)
        if ((free[i] - mean).norm() < (free[best] - mean).norm()) best = i;
    std::vector<Eigen::Vector2d> out{free[best]};
    while (static_cast<int>(out.size()) < k) {
        double far = -1;
        size_t pick = 0;
        for (size_t i = 0; i < free.size(); ++i) {
            double d = 1e9;
            for (const auto& c : out) d = std::min(d, (free[i] - c).norm());
            if (d > far) far = d, pick = i;
        }
        out.push_back(free[pick]);
    }
    return out;
}

// One turn per centre, the camera nodding twice a turn between -35 and +5 deg.
std::vector<Eigen::Isometry3d> NoddingSpins(const std::vector<Eigen::Vector2d>& centres,
                                            int frames_each) {
    std::vector<Eigen::Isometry3d> poses;
    for (const auto& c : centres)
        for (int i = 0; i < frames_each; ++i) {
            const double s = static_cast<double>(i) / frames_each;
            Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
            pose.linear() = synth::LookRotation(
                2 * M_PI * s, (-15.0 - 20.0 * std::cos(4 * M_PI * s)) * M_PI / 180.0, 0.0);
            pose.translation() = Eigen::Vector3d(c.x(), c.y(), 1.4);
            poses.push_back(pose);
        }
    return poses;
}

std::vector<Eigen::Isometry3d> Spins(const std::vector<Eigen::Vector2d>& centres, int frames_each) {
    std::vector<Eigen::Isometry3d> poses;
    for (const auto& c : centres)
        for (int i = 0; i < frames_each; ++i) {
            const double s = static_cast<double>(i) / frames_each;  // two turns
            Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
            pose.linear() =
                synth::LookRotation(4 * M_PI * s, (s < 0.5 ? -35.0 : 5.0) * M_PI / 180.0, 0.0);
            pose.translation() = Eigen::Vector3d(c.x(), c.y(), 1.4);
            poses.push_back(pose);
        }
    return poses;
}

}  // namespace

int main(int argc, char** argv) {
    if (argc < 2) {
        std::fprintf(stderr, "usage: diag_coverage SEED [SEED ...]\n");
        return 2;
    }
    const render::PinholeIntrinsics camera;
    for (int a = 1; a < argc; ++a) {
        const uint64_t seed = std::strtoull(argv[a], nullptr, 10);
        synth::RoomOptions ro;
        ro.seed = seed;
        const synth::Room room = synth::GenerateRoom(ro);
        const double total = Area(room.mesh);
        const auto share = [&](const std::vector<Eigen::Isometry3d>& poses) {
            return Area(synth::ScannedSurface(room.mesh, poses, camera)) / total;
        };
        const synth::Trajectory walk =
            synth::MakeTrajectory(room, synth::TrajectoryOptions{}, seed);
        std::printf("seed %llu %s, %.1f m2: default scan %.3f",
                    static_cast<unsigned long long>(seed),
                    std::string(synth::RoomTypeName(room.type)).c_str(), total, share(walk.poses));
        const auto free = FreePoints(room);
        if (free.empty()) {
            std::printf(", no free floor point\n");
            continue;
        }
        // The default walk's positions, the view spinning: `turns` turns over the scan, pitch
        // between -35 and +5 deg, a period of 1.5 turns (so each direction is seen high and low).
        for (double turns : {2.0, 3.0, 4.0}) {
            std::vector<Eigen::Isometry3d> spin = walk.poses;
            const double n = static_cast<double>(spin.size());
            for (size_t i = 0; i < spin.size(); ++i) {
                const double yaw = 2 * M_PI * turns * static_cast<double>(i) / n;
                const double pitch =
                    (-15.0 - 20.0 * std::cos(2 * M_PI * turns / 1.5 * static_cast<double>(i) / n)) *
                    M_PI / 180.0;
                spin[i].linear() = synth::LookRotation(yaw, pitch, 0.0);
            }
            std::printf(", walk spinning %.0f turns %.3f", turns, share(spin));
        }
        if (const char* dir = std::getenv("NODDING_OUT")) {
            const auto free_points = FreePoints(room);
            for (int k : {3, 4}) {
                const core::Scene seen = synth::ScannedSurface(
                    room.mesh, NoddingSpins(Centres(free_points, k), 300 / k), camera);
                std::printf(", nodding %d %.3f", k, Area(seen) / total);
                io::WritePly(std::string(dir) + "/nod" + std::to_string(k) + "_" +
                                 std::to_string(seed) + ".ply",
                             seen);
            }
            io::WritePly(std::string(dir) + "/gt_" + std::to_string(seed) + ".ply", room.mesh);
            std::printf("\n");
            std::fflush(stdout);
            continue;
        }
        if (std::getenv("SPINS_ONLY")) {
            std::printf("\n");
            std::fflush(stdout);
            continue;
        }
        for (int k : {1, 2, 3, 4})
            std::printf(", %d spin%s %.3f (900 each %.3f)", k, k > 1 ? "s" : "",
                        share(Spins(Centres(free, k), 300 / k)),
                        share(Spins(Centres(free, k), 900)));
        // With DIAG_OUT=DIR: the reference and the part the four-centre spins see, for
        // `utto eval-recon --mesh DIR/spins4_SEED.ply --ref DIR/gt_SEED.ply --align none`.
        if (const char* dir = std::getenv("DIAG_OUT")) {
            const std::string tag = std::to_string(seed) + ".ply";
            io::WritePly(std::string(dir) + "/spins4_" + tag,
                         synth::ScannedSurface(room.mesh, Spins(Centres(free, 4), 75), camera));
            io::WritePly(std::string(dir) + "/gt_" + tag, room.mesh);
        }
        std::printf("\n");
        std::fflush(stdout);
    }
    return 0;
}
