// Fuzz target: recon::io::ReadPng16 (16-bit depth PNG through libpng). An accepted image has
// width x height pixels.
#include "fuzz_input.hpp"
#include "utto/core/error.hpp"
#include "utto/recon/io/png16.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string path = utto::fuzz::WriteInput(data, size, "depth.png");
    try {
        const utto::recon::io::Image16 image = utto::recon::io::ReadPng16(path);
        FUZZ_CHECK(image.width > 0 && image.height > 0);
        FUZZ_CHECK(image.pixels.size() ==
                   static_cast<size_t>(image.width) * static_cast<size_t>(image.height));
    } catch (const utto::core::Error&) {
    }
    return 0;
}
