#include "utto/recon/io/ground_truth.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "utto/core/error.hpp"
#include "utto/recon/io/text_matrix.hpp"

namespace fs = std::filesystem;

namespace utto::recon::io {
namespace {

using PoseList = std::vector<std::optional<Eigen::Matrix4d>>;

// The next 16 numbers of `in` as a row-major 4x4 matrix; false when fewer follow.
bool ReadRowMajor4x4(std::istream& in, Eigen::Matrix4d& m) {
    for (int r = 0; r < 4; ++r)
        for (int k = 0; k < 4; ++k)
            if (!(in >> m(r, k))) return false;
    return true;
}

PoseList ReadTum(const std::string& file, const std::vector<double>& stamps) {
    if (!std::ifstream(file)) throw core::FileError(file, "open", "missing groundtruth.txt");
    std::vector<std::pair<double, Eigen::Matrix4d>> gt = ReadTumTrajectory(file);
    std::sort(gt.begin(), gt.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    PoseList out(stamps.size());
    for (size_t i = 0; i < stamps.size(); ++i) {
        auto it = std::lower_bound(gt.begin(), gt.end(), stamps[i],
                                   [](const auto& a, double t) { return a.first < t; });
        const std::pair<double, Eigen::Matrix4d>* best = nullptr;
        if (it != gt.end()) best = &*it;
        if (it != gt.begin() && (!best || std::abs(std::prev(it)->first - stamps[i]) <
                                              std::abs(best->first - stamps[i])))
            best = &*std::prev(it);
        if (best && std::abs(best->first - stamps[i]) <= 0.02) out[i] = best->second;
    }
    return out;
}

PoseList ReadRedwoodLog(const std::string& file, const std::vector<double>& stamps) {
    std::ifstream in(file);
    if (!in) throw core::FileError(file, "open", "missing trajectory.log");
    PoseList out(stamps.size());
    long long a, b, c;
    int block = 0;
    while (in >> a >> b >> c) {
        Eigen::Matrix4d m;
        if (!ReadRowMajor4x4(in, m))
            throw core::FileError(file, "pose " + std::to_string(block), "expected 16 numbers");
        for (size_t i = 0; i < stamps.size(); ++i)
            if (static_cast<long long>(stamps[i]) == a) out[i] = m;
        ++block;
    }
    return out;
}

// NICE-SLAM's traj.txt: one camera-to-world pose per line, 16 numbers row-major, line n = frame n.
PoseList ReadReplicaTraj(const std::string& file, const std::vector<double>& stamps) {
    std::ifstream in(file);
    if (!in) throw core::FileError(file, "open", "missing traj.txt");
    std::vector<Eigen::Matrix4d> rows;
    std::string line;
    while (std::getline(in, line)) {
        if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
        std::istringstream ss(line);
        Eigen::Matrix4d m;
        if (!ReadRowMajor4x4(ss, m))
            throw core::FileError(file, "line " + std::to_string(rows.size() + 1),
                                  "expected 16 numbers");
        rows.push_back(m);
    }
    PoseList out(stamps.size());
    for (size_t i = 0; i < stamps.size(); ++i) {
        const auto n = static_cast<long long>(stamps[i]);
        if (n >= 0 && n < static_cast<long long>(rows.size()) &&
            rows[static_cast<size_t>(n)].allFinite())
            out[i] = rows[static_cast<size_t>(n)];
    }
    return out;
}

std::optional<Eigen::Matrix4d> ReadPoseFile(const std::string& file) {
    if (!fs::exists(file)) return std::nullopt;
    Eigen::Matrix4d m = ReadTextMatrix(file, 4, 4, true);
    if (!m.allFinite()) return std::nullopt;
    return m;
}

}  // namespace

std::vector<std::string> GroundTruthFiles(const DepthSequence& sequence) {
    const fs::path dir(sequence.path());
    switch (sequence.format()) {
        case DepthFormat::kTum:
            return {(dir / "groundtruth.txt").string()};
        case DepthFormat::kRedwood:
            return {(dir / "trajectory.log").string()};
        case DepthFormat::kReplica:
            return {(dir / "traj.txt").string()};
        case DepthFormat::kSens:
            return {sequence.path()};
        default:
            return {};
    }
}

std::vector<std::pair<double, Eigen::Matrix4d>> ReadTumTrajectory(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw core::FileError(path, "file", "cannot be opened");
    std::vector<std::pair<double, Eigen::Matrix4d>> out;
    std::string line;
    int line_no = 0;
    while (std::getline(in, line)) {
        ++line_no;
        if (line.empty() || line[0] == '#') continue;
        std::istringstream ss(line);
        double t, x, y, z, qx, qy, qz, qw;
        if (!(ss >> t >> x >> y >> z >> qx >> qy >> qz >> qw))
            throw core::FileError(path, "line " + std::to_string(line_no),
                                  "expected 'timestamp tx ty tz qx qy qz qw'");
        Eigen::Matrix4d m = Eigen::Matrix4d::Identity();
        m.topLeftCorner<3, 3>() =
            Eigen::Quaterniond(qw, qx, qy, qz).normalized().toRotationMatrix();
        m.topRightCorner<3, 1>() = Eigen::Vector3d(x, y, z);
        out.emplace_back(t, m);
    }
    return out;
}

std::vector<std::optional<Eigen::Matrix4d>> ReadGroundTruth(const DepthSequence& sequence) {
    const auto& stamps = sequence.Timestamps();
    const fs::path dir(sequence.path());
    switch (sequence.format()) {
        case DepthFormat::kTum:
            return ReadTum((dir / "groundtruth.txt").string(), stamps);
        case DepthFormat::kRedwood:
            return ReadRedwoodLog((dir / "trajectory.log").string(), stamps);
        case DepthFormat::kReplica:
            return ReadReplicaTraj((dir / "traj.txt").string(), stamps);
        case DepthFormat::kSens: {
            SensHeader header;
            std::vector<SensFrameIndex> frames;
            std::vector<Eigen::Matrix4f> poses;
            ReadSensIndex(sequence.path(), header, frames, &poses);
            PoseList out(poses.size());
            for (size_t i = 0; i < poses.size(); ++i)
                if (poses[i].allFinite()) out[i] = poses[i].cast<double>();
            return out;
        }
        case DepthFormat::kScanNet:
        case DepthFormat::kSynthRooms: {
            PoseList out(stamps.size());
            for (size_t i = 0; i < stamps.size(); ++i)
                out[i] = ReadPoseFile((dir / "pose" / fs::path(sequence.DepthFile(i)).filename())
                                          .replace_extension(".txt")
                                          .string());
            return out;
        }
        case DepthFormat::kSevenScenes: {
            PoseList out(stamps.size());
            for (size_t i = 0; i < stamps.size(); ++i) {
                std::string f = sequence.DepthFile(i);
                f.replace(f.size() - std::string(".depth.png").size(), std::string::npos,
                          ".pose.txt");
                out[i] = ReadPoseFile(f);
            }
            return out;
        }
        case DepthFormat::kAuto:
            break;
    }
    return PoseList(stamps.size());
}

}  // namespace utto::recon::io
