// Fuzz target: eval::io::ReadScanNetAggregation's JSON files. The first input byte picks which of
// the two files (segs.json or aggregation.json) is the fuzz input; the other one, the mesh and the
// label TSV are fixed and valid. Accepted labels have one id per mesh vertex.
#include "fuzz_input.hpp"
#include "utto/core/error.hpp"
#include "utto/eval/io/ground_truth.hpp"

namespace {

constexpr const char* kMesh =
    "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\nproperty float "
    "z\n"
    "end_header\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n";
constexpr const char* kSegs = R"({"segIndices": [0, 0, 7, 7]})";
constexpr const char* kAggregation =
    R"({"segGroups": [{"label": "wall", "segments": [0]}, {"label": "chair", "segments": [7]}]})";
constexpr const char* kTsv = "id\traw_category\tnyu40id\n1\twall\t1\n2\tchair\t5\n";

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const std::string mesh = utto::fuzz::WriteInput(kMesh, "scene0000_00_vh_clean_2.ply");
    static const std::string tsv = utto::fuzz::WriteInput(kTsv, "labels.combined.tsv");
    if (size == 0) return 0;
    const bool fuzz_segs = (data[0] & 1) != 0;
    const std::string segs_name = "scene0000_00_vh_clean_2.0.010000.segs.json";
    const std::string agg_name = "scene0000_00.aggregation.json";
    utto::fuzz::WriteInput(data + 1, size - 1, fuzz_segs ? segs_name : agg_name);
    utto::fuzz::WriteInput(fuzz_segs ? kAggregation : kSegs, fuzz_segs ? agg_name : segs_name);
    try {
        const utto::eval::io::LabelledVertices v =
            utto::eval::io::ReadScanNetAggregation(mesh, tsv, "nyu40id");
        FUZZ_CHECK(v.labels.size() == 4 && v.positions.rows() == 4);
    } catch (const utto::core::Error&) {
    }
    return 0;
}
