#include "utto/io/provenance.hpp"

#include <isa-l/crc.h>
#include <tbb/parallel_for.h>
#include <zlib.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "utto/core/error.hpp"
#include "utto/core/version.hpp"
#include "utto/io/atomic_file.hpp"
#include "utto/io/mapped_file.hpp"

namespace utto::io {

std::string FileCrc32(const std::string& path) {
    const MappedFile file(path);
    const size_t size = file.size();
    // 16 MiB chunks in parallel (ISA-L's carry-less-multiply CRC-32, the gzip/zlib polynomial),
    // combined in order with zlib: the CRC of the whole file.
    constexpr size_t kChunk = size_t{16} << 20;
    const size_t chunks = (size + kChunk - 1) / kChunk;
    std::vector<uLong> crcs(chunks, 0);
    tbb::parallel_for(size_t{0}, chunks, [&](size_t c) {
        const size_t len = std::min(kChunk, size - c * kChunk);
        crcs[c] = crc32_gzip_refl(0, file.data() + c * kChunk, len);
    });
    uLong crc = crc32_z(0L, Z_NULL, 0);
    for (size_t c = 0; c < chunks; ++c) {
        const size_t len = std::min(kChunk, size - c * kChunk);
        crc = crc32_combine(crc, crcs[c], static_cast<z_off_t>(len));
    }
    char hex[9];
    std::snprintf(hex, sizeof(hex), "%08lx", static_cast<unsigned long>(crc));
    return hex;
}

nlohmann::json DescribeInput(const std::string& path) {
    return {{"path", std::filesystem::absolute(path).string()},
            {"bytes", std::filesystem::file_size(path)},
            {"crc32", FileCrc32(path)}};
}

nlohmann::json RunRecordHeader(const std::string& command, bool non_private) {
    const auto now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
    std::tm tm{};
    gmtime_r(&now, &tm);
    char when[32];
    std::strftime(when, sizeof(when), "%Y-%m-%dT%H:%M:%SZ", &tm);
    return {{"tool", "utto"},
            {"version", core::kVersion},
            {"command", command},
            {"setting", non_private ? "non-private" : "private"},
            {"created_utc", when}};
}

void WriteJson(const std::string& path, const nlohmann::json& doc) {
    WriteTextAtomic(path, doc.dump(2) + "\n");
}

nlohmann::json ReadJson(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw core::FileError(path, "open", "cannot open JSON file for reading");
    try {
        return nlohmann::json::parse(in);
    } catch (const nlohmann::json::exception& e) {  // parse_error, and out_of_range (2e999)
        throw core::FileError(path, "json", std::string("parse error: ") + e.what());
    }
}

nlohmann::json MatrixToJson(const Eigen::Matrix4d& m) {
    nlohmann::json rows = nlohmann::json::array();
    for (int r = 0; r < 4; ++r) rows.push_back({m(r, 0), m(r, 1), m(r, 2), m(r, 3)});
    return rows;
}

}  // namespace utto::io
