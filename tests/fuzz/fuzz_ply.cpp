// Fuzz target: io::ReadPly (ASCII and binary PLY, any property order). An accepted scene has
// consistent attribute arrays and triangles that index its vertices.
#include "fuzz_input.hpp"
#include "utto/core/error.hpp"
#include "utto/io/ply.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string path = utto::fuzz::WriteInput(data, size, "input.ply");
    try {
        const utto::core::Scene s = utto::io::ReadPly(path, {.keep_colors = true});
        const int64_t n = s.NumVertices();
        FUZZ_CHECK(s.normals.rows() == 0 || s.normals.rows() == n);
        FUZZ_CHECK(s.colors.rows() == 0 || s.colors.rows() == n);
        for (const auto& [name, values] : s.scalars)
            FUZZ_CHECK(static_cast<int64_t>(values.size()) == n);
        for (const auto& [name, values] : s.face_scalars) {
            FUZZ_CHECK(static_cast<int64_t>(values.size()) == s.faces.rows());
        }
        if (s.HasFaces()) FUZZ_CHECK(s.faces.minCoeff() >= 0 && s.faces.maxCoeff() < n);
    } catch (const utto::core::Error&) {
    }
    return 0;
}
