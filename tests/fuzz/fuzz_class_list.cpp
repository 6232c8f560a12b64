// Fuzz target: io::ReadClassList. An accepted list is non-empty with one id per name.
#include "fuzz_input.hpp"
#include "utto/core/error.hpp"
#include "utto/io/class_list.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const std::string path = utto::fuzz::WriteInput(data, size, "classes.txt");
    try {
        const utto::io::ClassList list = utto::io::ReadClassList(path);
        FUZZ_CHECK(!list.names.empty());
        FUZZ_CHECK(list.ids.size() == list.names.size());
    } catch (const utto::core::Error&) {
    }
    return 0;
}
