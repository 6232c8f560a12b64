// Fuzz target: the ScanNet .sens reader (index, then the depth of the first frames). An accepted
// index points inside the file, and a decoded frame has depth_width x depth_height values.
#include "fuzz_input.hpp"
#include "utto/core/error.hpp"
#include "utto/recon/io/sens_file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string path = utto::fuzz::WriteInput(data, size, "input.sens");
    try {
        utto::recon::io::SensHeader header;
        std::vector<utto::recon::io::SensFrameIndex> frames;
        std::vector<Eigen::Matrix4f> poses;
        utto::recon::io::ReadSensIndex(path, header, frames, &poses);
        FUZZ_CHECK(poses.size() == frames.size());
        for (size_t i = 0; i < frames.size() && i < 4; ++i) {
            FUZZ_CHECK(frames[i].depth_offset + frames[i].depth_bytes <= size);
            try {
                const std::vector<uint16_t> depth =
                    utto::recon::io::ReadSensDepth(path, header, frames[i]);
                FUZZ_CHECK(depth.size() ==
                           static_cast<size_t>(header.depth_width) * header.depth_height);
            } catch (const utto::core::Error&) {
            }
        }
    } catch (const utto::core::Error&) {
    }
    return 0;
}
