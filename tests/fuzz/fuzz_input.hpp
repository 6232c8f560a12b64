#pragma once
// Shared by the fuzz targets. The readers take paths, so each input is written to a file in memory
// (/dev/shm, one folder per process). A reader may reject an input only with utto::Error; any
// other exception, a sanitizer report or a broken invariant (FUZZ_CHECK) is a finding.

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace utto::fuzz {

/// The per-process folder that holds the inputs; removed at exit.
inline const std::filesystem::path& InputDir() {
    static const std::filesystem::path dir = [] {
        const std::filesystem::path base = std::filesystem::is_directory("/dev/shm")
                                               ? "/dev/shm"
                                               : std::filesystem::temp_directory_path();
        std::filesystem::path d = base / ("utto-fuzz-" + std::to_string(::getpid()));
        std::filesystem::create_directories(d);
        std::atexit([] { std::filesystem::remove_all(InputDir()); });
        return d;
    }();
    return dir;
}

/// Writes `size` bytes to InputDir()/name and returns the path.
inline std::string WriteInput(const uint8_t* data, size_t size, const std::string& name) {
    const std::string path = (InputDir() / name).string();
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
    return path;
}

inline std::string WriteInput(const std::string& bytes, const std::string& name) {
    return WriteInput(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), name);
}

}  // namespace utto::fuzz

/// An invariant of an accepted input; aborts (a finding) when it does not hold.
#define FUZZ_CHECK(cond)                                                                       \
    do {                                                                                       \
        if (!(cond)) {                                                                         \
            std::fprintf(stderr, "%s:%d: FUZZ_CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
            std::abort();                                                                      \
        }                                                                                      \
    } while (false)
