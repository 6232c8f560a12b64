#pragma once
// Outputs are never half-written: files go to a temporary name and are renamed when complete,
// and a run's output folder is staged beside its destination and moved into place at the end.

#include <filesystem>
#include <functional>
#include <ostream>
#include <string>
#include <vector>

namespace utto::io {

/// Writes a file through `write` into "<path>.tmp-<pid>" and renames it to `path` on success.
/// On any exception the temporary file is removed and the exception rethrown.
void WriteFileAtomic(const std::string& path, const std::function<void(std::ostream&)>& write);

/// Writes `text` atomically to `path`.
void WriteTextAtomic(const std::string& path, const std::string& text);

/// A run's output folder. Files are written under a staging folder next to the destination;
/// Commit() moves them into the destination (created if missing). If Commit() is never reached
/// the destructor removes the staging folder, so nothing is left under the destination.
class StagedOutputDir {
  public:
    explicit StagedOutputDir(std::filesystem::path destination);
    ~StagedOutputDir();
    StagedOutputDir(const StagedOutputDir&) = delete;
    StagedOutputDir& operator=(const StagedOutputDir&) = delete;

    /// Path in the staging folder for an output file named `name` (relative, may hold folders).
    [[nodiscard]] std::string Path(const std::string& name) const;
    /// Path of a folder `name` in the staging folder, created with its parents.
    [[nodiscard]] std::string Folder(const std::string& name) const;
    /// The destination path that `name` will have after Commit().
    [[nodiscard]] std::string FinalPath(const std::string& name) const;
    /// Moves every staged file into the destination folder.
    void Commit();

  private:
    std::filesystem::path destination_;
    std::filesystem::path staging_;
    bool committed_ = false;
};

}  // namespace utto::io
