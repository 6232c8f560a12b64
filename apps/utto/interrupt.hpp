#pragma once
// SIGINT and SIGTERM: nothing half-written is left behind.

namespace utto::app {

/// Installs handlers for SIGINT and SIGTERM. On either, a watcher thread removes the staging
/// folders and temporary files not yet committed (io::RemoveUncommittedOutputs) and exits with
/// 128 + the signal number, as a shell reports a process killed by it.
void RemoveOutputsOnInterrupt();

}  // namespace utto::app
