#include "utto/plugin/plugin.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <filesystem>
#include <map>
#include <mutex>
#include <system_error>

#include "utto/core/error.hpp"

namespace utto::plugin {
namespace fs = std::filesystem;

std::vector<std::string> SearchPath() {
    const char* env = std::getenv("UTTO_PLUGIN_DIR");
    if (env != nullptr && *env != '\0') return {env};
    std::vector<std::string> dirs;
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) {
        dirs.push_back(exe.parent_path().string());
        dirs.push_back((exe.parent_path().parent_path() / "lib" / "utto").string());
    }
    dirs.emplace_back(UTTO_BUILD_PLUGIN_DIR);
    return dirs;
}

void* Entry(const Module& module) {
    static std::mutex mutex;
    static std::map<std::string, void*> entries;
    const std::lock_guard<std::mutex> lock(mutex);
    if (const auto it = entries.find(module.name + ":" + module.entry); it != entries.end())
        return it->second;
    const std::string file = "lib" + module.name + ".so";
    std::string searched;
    for (const std::string& dir : SearchPath()) {
        const fs::path path = fs::path(dir) / file;
        searched += (searched.empty() ? "" : ", ") + dir;
        std::error_code ec;
        if (!fs::is_regular_file(path, ec)) continue;
        void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
        if (handle == nullptr) {
            const char* why = dlerror();
            throw core::FileError(path.string(), "plugin",
                                  "cannot be loaded (" + std::string(why ? why : "dlopen failed") +
                                      "); it holds " + module.provides);
        }
        void* entry = dlsym(handle, module.entry.c_str());
        if (entry == nullptr)
            throw core::FileError(
                path.string(), "plugin",
                "has no entry point " + module.entry + " (a module of another utto version?)");
        entries.emplace(module.name + ":" + module.entry, entry);
        return entry;
    }
    throw core::FileError(file, "plugin",
                          "not found (looked in " + searched + "); it holds " + module.provides +
                              ": build it (cmake --build <build> --target " + module.name +
                              ") or set UTTO_PLUGIN_DIR to the folder that has it");
}

void ThrowAbiMismatch(const Module& module, int found, int expected) {
    throw core::FileError("lib" + module.name + ".so", "plugin",
                          "built for another utto version (interface " + std::to_string(found) +
                              ", this build expects " + std::to_string(expected) +
                              "): rebuild the target " + module.name);
}

}  // namespace utto::plugin
