#include "utto/view/base64.hpp"

#include <cstdint>

namespace utto::view {

void AppendBase64(const void* data, size_t size, std::string& out) {
    static constexpr char kDigits[] =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    const auto* p = static_cast<const uint8_t*>(data);
    const size_t start = out.size();
    out.resize(start + (size + 2) / 3 * 4);
    char* o = out.data() + start;
    size_t i = 0;
    for (; i + 3 <= size; i += 3) {
        const uint32_t w = (uint32_t{p[i]} << 16) | (uint32_t{p[i + 1]} << 8) | p[i + 2];
        *o++ = kDigits[(w >> 18) & 63];
        *o++ = kDigits[(w >> 12) & 63];
        *o++ = kDigits[(w >> 6) & 63];
        *o++ = kDigits[w & 63];
    }
    if (i < size) {
        const uint32_t w = (uint32_t{p[i]} << 16) | (i + 1 < size ? uint32_t{p[i + 1]} << 8 : 0u);
        *o++ = kDigits[(w >> 18) & 63];
        *o++ = kDigits[(w >> 12) & 63];
        *o++ = i + 1 < size ? kDigits[(w >> 6) & 63] : '=';
        *o++ = '=';
    }
}

}  // namespace utto::view
