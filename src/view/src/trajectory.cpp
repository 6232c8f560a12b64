#include "utto/view/trajectory.hpp"

#include <fstream>
#include <sstream>

#include "utto/core/error.hpp"

namespace utto::view {

std::vector<Eigen::Vector3f> ReadTumPositions(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw core::FileError(path, "file", "cannot be opened");
    std::vector<Eigen::Vector3f> out;
    std::string line;
    for (int number = 1; std::getline(in, line); ++number) {
        const size_t first = line.find_first_not_of(" \t\r");
        if (first == std::string::npos || line[first] == '#') continue;
        std::istringstream ss(line);
        double v[8];
        for (double& x : v) {
            if (!(ss >> x)) {
                throw core::FileError(path, "line " + std::to_string(number),
                                      "expected 'timestamp tx ty tz qx qy qz qw' (8 numbers)");
            }
        }
        out.emplace_back(static_cast<float>(v[1]), static_cast<float>(v[2]),
                         static_cast<float>(v[3]));
    }
    return out;
}

}  // namespace utto::view
