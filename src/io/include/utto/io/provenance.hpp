#pragma once
// Run records: input files with hashes, the privacy setting, software version and parameters.

#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>

namespace utto::io {

/// CRC-32 (zlib polynomial) of a whole file, as 8 lowercase hex digits; chunks are hashed in
/// parallel and combined with crc32_combine, so the value equals `zlib.crc32(open(f).read())`.
std::string FileCrc32(const std::string& path);

/// {"path", "bytes", "crc32"} for one input file.
nlohmann::json DescribeInput(const std::string& path);

/// The fields every run record starts with: tool, version, setting ("private" unless RGB was
/// allowed), command line and the UTC time.
nlohmann::json RunRecordHeader(const std::string& command, bool non_private);

/// Writes a JSON document atomically with two-space indentation.
void WriteJson(const std::string& path, const nlohmann::json& doc);

/// A 4x4 matrix as four rows of four numbers (poses and alignments in run records).
nlohmann::json MatrixToJson(const Eigen::Matrix4d& m);

/// Reads a JSON document; throws FileError naming the file on a parse error.
nlohmann::json ReadJson(const std::string& path);

}  // namespace utto::io
