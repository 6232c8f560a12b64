// Fuzz target: the PLY ground-truth readers: eval::io::ReadLabelPly, ReadSynthRoomsGroundTruth and
// ReadMatterportMesh (with a fixed, valid category_mapping.tsv). Accepted labels have one id per
// vertex.
#include "fuzz_input.hpp"
#include "utto/core/error.hpp"
#include "utto/eval/io/ground_truth.hpp"
#include "utto/eval/io/label_files.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    static const std::string tsv = utto::fuzz::WriteInput(
        "index\traw_category\tnyu40id\n1\twall\t1\n2\tfloor\t2\n3\tchair\t5\n4\tlamp\t\n",
        "category_mapping.tsv");
    const std::string path = utto::fuzz::WriteInput(data, size, "labels.ply");
    try {
        const utto::eval::io::LabelledVertices v = utto::eval::io::ReadLabelPly(path, "label");
        FUZZ_CHECK(!v.labels.empty());
        FUZZ_CHECK(v.positions.rows() == static_cast<int64_t>(v.labels.size()));
    } catch (const utto::core::Error&) {
    }
    try {
        const utto::eval::io::LabelledVertices v = utto::eval::io::ReadSynthRoomsGroundTruth(path);
        FUZZ_CHECK(v.positions.rows() == static_cast<int64_t>(v.labels.size()));
    } catch (const utto::core::Error&) {
    }
    try {
        const utto::eval::io::LabelledVertices v = utto::eval::io::ReadMatterportMesh(path, tsv);
        FUZZ_CHECK(v.positions.rows() == static_cast<int64_t>(v.labels.size()));
    } catch (const utto::core::Error&) {
    }
    return 0;
}
