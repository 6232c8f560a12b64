// The host side of the Open3D plugin module: loads libutto_open3d.so on first use.
#include "open3d_bridge.hpp"
#include "utto/plugin/plugin.hpp"

namespace utto::recon::open3d_bridge {

const Plugin& Load() {
    static const Plugin& table = plugin::LoadTable<Plugin>(
        {"utto_open3d", "utto_open3d_plugin_v1",
         "the Open3D pieces of reconstruction (fragment registration, pose graph, meshing)"},
        kAbi);
    return table;
}

}  // namespace utto::recon::open3d_bridge
