// Fuzz target: the JSON records: io::ReadJson (every run.json, plan.json and scene.json reader
// parses through it) and pipelines::ReadPlanInfo (the plan.json fields `utto refine` reads). An
// accepted plan has at least one view.
#include "fuzz_input.hpp"
#include "utto/core/error.hpp"
#include "utto/io/provenance.hpp"
#include "utto/pipelines/plan_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string path = utto::fuzz::WriteInput(data, size, "plan.json");
    try {
        (void)utto::io::ReadJson(path);
    } catch (const utto::core::Error&) {
    }
    try {
        const utto::pipelines::PlanInfo plan = utto::pipelines::ReadPlanInfo(path);
        FUZZ_CHECK(plan.views > 0);
    } catch (const utto::core::Error&) {
    }
    return 0;
}
