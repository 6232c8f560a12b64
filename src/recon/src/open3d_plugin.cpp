// The entry point of the Open3D plugin module (open3d_bridge.hpp).
#include "open3d_bridge.hpp"

extern "C" __attribute__((visibility("default"))) const utto::recon::open3d_bridge::Plugin*
utto_open3d_plugin_v1() {
    namespace bridge = utto::recon::open3d_bridge;
    static const bridge::Plugin table{bridge::kAbi, bridge::OptimiseFragmentPoses,
                                      bridge::ExtractMesh};
    return &table;
}
