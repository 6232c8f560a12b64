// utto: depth-only open-vocabulary 3D segmentation. One binary, one file per subcommand.
#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "heap.hpp"
#include "interrupt.hpp"
#include "utto/core/error.hpp"
#include "utto/core/version.hpp"

int main(int argc, char** argv) {
    utto::app::ConfigureHeap();
    utto::app::RemoveOutputsOnInterrupt();
    CLI::App app{
        "utto: depth-only open-vocabulary 3D segmentation with uncertainty-guided test-time "
        "optimisation"};
    app.set_version_flag("--version", utto::core::kVersion);
    app.require_subcommand(1);
    app.fallthrough();  // global flags may also follow the subcommand
    utto::app::GlobalOptions global;
    app.add_flag("-q,--quiet", global.quiet, "No progress or summaries on the terminal");
    app.add_option("--threads", global.threads, "Worker threads (0 = all cores)")
        ->check(CLI::NonNegativeNumber);

    // One line per subcommand (apps/utto/cmd_<name>.cpp).
    utto::app::RegisterTtaPlan(app, global);
    utto::app::RegisterRefine(app, global);
    utto::app::RegisterEncodeText(app, global);
    utto::app::RegisterSynth(app, global);
    utto::app::RegisterEval(app, global);
    utto::app::RegisterRun(app, global);
    utto::app::RegisterTable(app, global);
    utto::app::RegisterReconstruct(app, global);
    utto::app::RegisterEvalRecon(app, global);
    utto::app::RegisterPhi(app, global);
    utto::app::RegisterSegment(app, global);
    utto::app::RegisterFuse2d(app, global);
    utto::app::RegisterTrainBackbone(app, global);
    utto::app::RegisterGround(app, global);
    utto::app::RegisterEvalGround(app, global);
    utto::app::RegisterView(app, global);
    utto::app::RegisterOcr(app, global);
    utto::app::RegisterPrivacy(app, global);
    utto::app::RegisterPrivacySweep(app, global);

    spdlog::set_pattern("%^[%l]%$ %v");
    try {
        app.parse(argc, argv);
    } catch (const CLI::ParseError& e) {
        return app.exit(e) == 0 ? 0 : 2;  // --help and --version exit 0, a bad command line 2
    } catch (const utto::core::Error& e) {
        spdlog::error("{}", e.what());
        return 2;
    } catch (const std::exception& e) {
        spdlog::error("unexpected failure: {}", e.what());
        return 3;
    }
    return 0;
}
