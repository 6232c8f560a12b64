#pragma once
// Base64 (RFC 4648, with padding) for the binary arrays inlined into a page.

#include <cstddef>
#include <string>

namespace utto::view {

/// Appends the base64 encoding of `size` bytes at `data` to `out`.
void AppendBase64(const void* data, size_t size, std::string& out);

}  // namespace utto::view
