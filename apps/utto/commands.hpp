#pragma once
// Each subcommand lives in its own cmd_<name>.cpp and registers itself on the root app here.

#include <CLI/CLI.hpp>

namespace utto::app {

/// Options shared by every subcommand.
struct GlobalOptions {
    bool quiet = false;  ///< no progress or summaries on the terminal
    int threads = 0;     ///< worker threads; 0 = all cores
};

// One declaration per subcommand: void Register<Name>(CLI::App& app, const GlobalOptions& global);
void RegisterTtaPlan(CLI::App& app, const GlobalOptions& global);
void RegisterRefine(CLI::App& app, const GlobalOptions& global);
void RegisterEncodeText(CLI::App& app, const GlobalOptions& global);
void RegisterSynth(CLI::App& app, const GlobalOptions& global);
void RegisterEval(CLI::App& app, const GlobalOptions& global);
void RegisterRun(CLI::App& app, const GlobalOptions& global);
void RegisterTable(CLI::App& app, const GlobalOptions& global);
void RegisterReconstruct(CLI::App& app, const GlobalOptions& global);
void RegisterEvalRecon(CLI::App& app, const GlobalOptions& global);
void RegisterPhi(CLI::App& app, const GlobalOptions& global);
void RegisterSegment(CLI::App& app, const GlobalOptions& global);
void RegisterFuse2d(CLI::App& app, const GlobalOptions& global);
void RegisterTrainBackbone(CLI::App& app, const GlobalOptions& global);
void RegisterGround(CLI::App& app, const GlobalOptions& global);
void RegisterEvalGround(CLI::App& app, const GlobalOptions& global);
void RegisterView(CLI::App& app, const GlobalOptions& global);
void RegisterOcr(CLI::App& app, const GlobalOptions& global);
void RegisterPrivacy(CLI::App& app, const GlobalOptions& global);
void RegisterPrivacySweep(CLI::App& app, const GlobalOptions& global);

}  // namespace utto::app
