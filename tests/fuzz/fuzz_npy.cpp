// Fuzz target: the NPY readers (header, float, integer and matrix). An accepted array holds as
// many values as its shape says.
#include <functional>
#include <numeric>

#include "fuzz_input.hpp"
#include "utto/core/error.hpp"
#include "utto/io/npy.hpp"

namespace {

int64_t Product(const std::vector<int64_t>& shape) {
    return std::accumulate(shape.begin(), shape.end(), int64_t{1}, std::multiplies<>());
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string path = utto::fuzz::WriteInput(data, size, "input.npy");
    try {
        const utto::io::NpyHeader h = utto::io::ReadNpyHeader(path);
        FUZZ_CHECK(h.data_offset <= size);
    } catch (const utto::core::Error&) {
    }
    try {
        std::vector<int64_t> shape;
        const std::vector<float> v = utto::io::ReadNpyAsFloat(path, &shape);
        FUZZ_CHECK(static_cast<int64_t>(v.size()) == Product(shape));
    } catch (const utto::core::Error&) {
    }
    try {
        std::vector<int64_t> shape;
        const std::vector<int64_t> v = utto::io::ReadNpyAsInt(path, &shape);
        FUZZ_CHECK(static_cast<int64_t>(v.size()) == Product(shape));
    } catch (const utto::core::Error&) {
    }
    try {
        (void)utto::io::ReadNpyMatrix(path, "fuzz");
    } catch (const utto::core::Error&) {
    }
    return 0;
}
