// Diagnosis harness for the fresh-seed ATE failures on SynthRooms (not part of the product):
// how well each frame of a SynthRooms scan constrains point-to-plane tracking, by the view
// planner's own measure (synth::detail::ViewObservability, `all`: the smallest eigenvalue of the
// 6x6 information per ray of a 48x36 noise-free rendering; the planner counts 0.01 as fully
// constrained). A frame below 0.001 ("blank": a wall and the floor, nothing that pins a
// translation along them) is one where the tracker can only dead-reckon that direction.
//
//   diag_views SEED [SEED ...]            one line per seed: blank frames, the longest run of
//                                          them and where it starts
//   VERBOSE=1 diag_views SEED             also one line per frame: index, all, motion, near share
//   FRAMES=1000 diag_views SEED           the scan of that many frames (default 300)
#include <cstdio>
#include <cstdlib>

#include "utto/synth/synth.hpp"
#include "view_planner.hpp"

int main(int argc, char** argv) {
    using namespace utto;
    if (argc < 2) {
        std::fprintf(stderr, "usage: diag_views SEED [SEED ...]\n");
        return 2;
    }
    constexpr double kBlank = 0.001;
    const bool verbose = std::getenv("VERBOSE") != nullptr;
    for (int a = 1; a < argc; ++a) {
        const uint64_t seed = std::strtoull(argv[a], nullptr, 10);
        synth::RoomOptions ro;
        ro.seed = seed;
        const synth::Room room = synth::GenerateRoom(ro);
        synth::TrajectoryOptions to;
        if (const char* f = std::getenv("FRAMES")) to.frames = std::atoi(f);
        const synth::Trajectory scan = synth::MakeTrajectory(room, to, seed);
        const render::DepthRenderer renderer(room.mesh);
        int blank = 0, run = 0, longest = 0, longest_start = -1;
        for (size_t f = 0; f < scan.poses.size(); ++f) {
            const Eigen::Vector3d step =
                f > 0
                    ? Eigen::Vector3d(scan.poses[f].translation() - scan.poses[f - 1].translation())
                    : Eigen::Vector3d::Zero();
            const auto s = synth::detail::ViewObservability(
                renderer, scan.poses[f], 4.0, scan.poses[f].linear().transpose() * step);
            if (verbose) std::printf("%zu %.5f %.5f %.3f\n", f, s.all, s.motion, s.near);
            run = s.all < kBlank ? run + 1 : 0;
            blank += s.all < kBlank ? 1 : 0;
            if (run > longest) longest = run, longest_start = static_cast<int>(f) - run + 1;
        }
        std::printf("seed %llu: %d blank frames of %zu, longest run %d (from frame %d)\n",
                    static_cast<unsigned long long>(seed), blank, scan.poses.size(), longest,
                    longest_start);
        std::fflush(stdout);
    }
    return 0;
}
