#pragma once
// Cleanup of a process's unfinished outputs (atomic_file.hpp), for an interrupted run.

namespace utto::io {

/// Removes every staging folder (StagedOutputDir) and temporary file (WriteFileAtomic) of this
/// process that is not yet committed or renamed; the app calls it when interrupted.
void RemoveUncommittedOutputs();

}  // namespace utto::io
