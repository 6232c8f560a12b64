#include "utto/io/atomic_file.hpp"

#include <unistd.h>

#include <atomic>
#include <chrono>
#include <fstream>
#include <mutex>
#include <set>
#include <thread>

#include "utto/core/error.hpp"
#include "utto/io/uncommitted_outputs.hpp"

namespace utto::io {
namespace fs = std::filesystem;

namespace {
std::string UniqueSuffix() {
    static std::atomic<int> counter{0};
    return std::to_string(::getpid()) + "-" + std::to_string(counter.fetch_add(1));
}

// Staging folders and temporary files not yet committed, for RemoveUncommittedOutputs.
std::mutex& PendingMutex() {
    static std::mutex m;
    return m;
}
std::set<fs::path>& Pending() {
    static std::set<fs::path> pending;
    return pending;
}
// Set by RemoveUncommittedOutputs: the process is exiting and starts no new output.
bool& Interrupted() {
    static bool interrupted = false;
    return interrupted;
}
// With the pending lock held: once interrupted, the calling writer waits for the exit instead of
// creating a file or folder that the cleanup might already have passed.
void WaitIfInterrupted(std::unique_lock<std::mutex>& lock) {
    if (!Interrupted()) return;
    lock.unlock();
    for (;;) std::this_thread::sleep_for(std::chrono::hours(1));
}
void AddPending(const fs::path& p) {
    std::unique_lock lock(PendingMutex());
    WaitIfInterrupted(lock);
    Pending().insert(p);
}
// create_directories under the pending lock, so that no folder reappears after the cleanup.
void CreateFolders(const fs::path& p) {
    std::unique_lock lock(PendingMutex());
    WaitIfInterrupted(lock);
    fs::create_directories(p);
}
void DropPending(const fs::path& p) {
    const std::lock_guard lock(PendingMutex());
    Pending().erase(p);
}
}  // namespace

void RemoveUncommittedOutputs() {
    const std::lock_guard lock(PendingMutex());
    Interrupted() = true;
    // A writer that registered its file before this call may create it inside a folder while the
    // folder is being removed (remove_all then fails on a non-empty folder): remove again until
    // every pending path is gone. New files wait (AddPending), so this ends; at most about 1 s.
    for (int attempt = 0; attempt < 200; ++attempt) {
        bool left = false;
        for (const fs::path& p : Pending()) {
            std::error_code ec;
            fs::remove_all(p, ec);
            left = left || fs::exists(p, ec);
        }
        if (!left) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    }
    Pending().clear();
}

void WriteFileAtomic(const std::string& path, const std::function<void(std::ostream&)>& write) {
    const fs::path target(path);
    if (target.has_parent_path() && !fs::exists(target.parent_path())) {
        throw core::FileError(path, "path", "parent folder does not exist");
    }
    const std::string tmp = path + ".tmp-" + UniqueSuffix();
    AddPending(tmp);
    try {
        std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
        if (!out) throw core::FileError(path, "open", "cannot create temporary file " + tmp);
        write(out);
        out.flush();
        if (!out) throw core::FileError(path, "write", "write failed (disk full?)");
        out.close();
        fs::rename(tmp, target);
        DropPending(tmp);
    } catch (...) {
        std::error_code ec;
        fs::remove(tmp, ec);
        DropPending(tmp);
        throw;
    }
}

void WriteTextAtomic(const std::string& path, const std::string& text) {
    WriteFileAtomic(path, [&](std::ostream& out) {
        out.write(text.data(), static_cast<std::streamsize>(text.size()));
    });
}

StagedOutputDir::StagedOutputDir(fs::path destination) : destination_(std::move(destination)) {
    if (destination_.empty())
        throw core::Error("--out: expected a folder path, got an empty string");
    if (fs::exists(destination_) && !fs::is_directory(destination_)) {
        throw core::FileError(destination_.string(), "--out", "exists and is not a folder");
    }
    fs::path parent = fs::absolute(destination_).parent_path();
    std::error_code ec;
    if (!fs::exists(parent)) fs::create_directories(parent, ec);
    if (ec)
        throw core::FileError(destination_.string(), "--out",
                              "cannot create the parent folder: " + ec.message());
    staging_ = parent / ("." + fs::absolute(destination_).filename().string() + ".staging-" +
                         UniqueSuffix());
    AddPending(staging_);
    if (!fs::create_directories(staging_, ec) || ec) {
        DropPending(staging_);
        throw core::FileError(destination_.string(), "--out",
                              "cannot create the staging folder " + staging_.string() + ": " +
                                  (ec ? ec.message() : "it exists"));
    }
}

StagedOutputDir::~StagedOutputDir() {
    if (!committed_) {
        std::error_code ec;
        fs::remove_all(staging_, ec);
    }
    DropPending(staging_);
}

std::string StagedOutputDir::Path(const std::string& name) const {
    const fs::path p = staging_ / name;
    if (p.has_parent_path()) CreateFolders(p.parent_path());
    return p.string();
}

std::string StagedOutputDir::Folder(const std::string& name) const {
    const fs::path p = staging_ / name;
    CreateFolders(p);
    return p.string();
}

std::string StagedOutputDir::FinalPath(const std::string& name) const {
    return (destination_ / name).string();
}

void StagedOutputDir::Commit() {
    if (!fs::exists(destination_)) {
        fs::rename(staging_, destination_);
        committed_ = true;
        return;
    }
    for (const auto& entry : fs::recursive_directory_iterator(staging_)) {
        if (!entry.is_regular_file()) continue;
        const fs::path rel = fs::relative(entry.path(), staging_);
        const fs::path dst = destination_ / rel;
        if (dst.has_parent_path()) fs::create_directories(dst.parent_path());
        fs::rename(entry.path(), dst);
    }
    std::error_code ec;
    fs::remove_all(staging_, ec);
    committed_ = true;
}

}  // namespace utto::io
