#pragma once
// Small whitespace-separated numeric matrices in text files (intrinsics, 4x4 poses).

#include <Eigen/Core>
#include <string>

namespace utto::recon::io {

/// Reads the first rows*cols numbers of a text file as a row-major matrix. Non-finite values
/// ("-inf", "nan", as ScanNet writes for lost poses) are accepted only when allow_nonfinite.
/// Throws FileError when the file is missing or holds too few numbers.
Eigen::MatrixXd ReadTextMatrix(const std::string& path, int rows, int cols,
                               bool allow_nonfinite = false);

}  // namespace utto::recon::io
