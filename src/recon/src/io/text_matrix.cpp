#include "utto/recon/io/text_matrix.hpp"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "utto/core/error.hpp"

namespace utto::recon::io {

Eigen::MatrixXd ReadTextMatrix(const std::string& path, int rows, int cols, bool allow_nonfinite) {
    std::ifstream in(path);
    if (!in) throw core::FileError(path, "open", "missing file");
    Eigen::MatrixXd m(rows, cols);
    std::string token;
    int n = 0;
    while (n < rows * cols && in >> token) {
        char* end = nullptr;
        const double v = std::strtod(token.c_str(), &end);
        if (end == token.c_str() || *end != '\0')
            throw core::FileError(path, "value " + std::to_string(n),
                                  "not a number: '" + token + "'");
        if (!allow_nonfinite && !std::isfinite(v))
            throw core::FileError(path, "value " + std::to_string(n), "not finite");
        m(n / cols, n % cols) = v;
        ++n;
    }
    if (n < rows * cols)
        throw core::FileError(
            path, "matrix",
            "expected " + std::to_string(rows * cols) + " numbers, found " + std::to_string(n));
    return m;
}

}  // namespace utto::recon::io
