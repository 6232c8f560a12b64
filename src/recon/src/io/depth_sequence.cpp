#include "utto/recon/io/depth_sequence.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "utto/core/error.hpp"
#include "utto/recon/io/png16.hpp"
#include "utto/recon/io/text_matrix.hpp"

namespace fs = std::filesystem;

namespace utto::recon::io {
namespace {

bool HasFramePngs(const fs::path& dir, const std::string& suffix) {
    if (!fs::is_directory(dir)) return false;
    for (const auto& e : fs::directory_iterator(dir)) {
        const std::string name = e.path().filename().string();
        if (name.size() > suffix.size() &&
            name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0)
            return true;
    }
    return false;
}

/// PNG files of a folder, ordered by the integer in their stem (0.png, 1.png, ..., 10.png).
std::vector<std::pair<long long, std::string>> NumberedPngs(const fs::path& dir,
                                                            const std::string& prefix,
                                                            const std::string& suffix) {
    std::vector<std::pair<long long, std::string>> out;
    if (!fs::is_directory(dir)) return out;
    for (const auto& e : fs::directory_iterator(dir)) {
        const std::string name = e.path().filename().string();
        if (name.size() <= prefix.size() + suffix.size() || name.rfind(prefix, 0) != 0 ||
            name.compare(name.size() - suffix.size(), suffix.size(), suffix) != 0)
            continue;
        const std::string digits =
            name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
        if (digits.empty() || !std::all_of(digits.begin(), digits.end(), ::isdigit)) continue;
        out.emplace_back(std::stoll(digits), e.path().string());
    }
    std::sort(out.begin(), out.end());
    return out;
}

Intrinsics FromMatrix(const Eigen::Matrix3d& k) {
    Intrinsics in;
    in.fx = k(0, 0);
    in.fy = k(1, 1);
    in.cx = k(0, 2);
    in.cy = k(1, 2);
    return in;
}

std::optional<Intrinsics> RedwoodJsonIntrinsics(const fs::path& dir, std::string& file) {
    for (const fs::path& d : {dir, dir.parent_path()}) {
        if (!fs::is_directory(d)) continue;
        for (const auto& e : fs::directory_iterator(d)) {
            if (e.path().extension() != ".json") continue;
            std::ifstream in(e.path());
            const auto doc = nlohmann::json::parse(in, nullptr, false);
            if (doc.is_discarded() || !doc.contains("intrinsic_matrix")) continue;
            const auto& m = doc["intrinsic_matrix"];  // column-major 3x3
            if (!m.is_array() || m.size() != 9)
                throw core::FileError(e.path().string(), "intrinsic_matrix", "expected 9 numbers");
            Intrinsics k;
            k.fx = m[0].get<double>();
            k.fy = m[4].get<double>();
            k.cx = m[6].get<double>();
            k.cy = m[7].get<double>();
            file = e.path().string();
            return k;
        }
    }
    return std::nullopt;
}

// Replica as NICE-SLAM ships it: cam_params.json {"camera": {"w", "h", "fx", "fy", "cx", "cy",
// "scale"}} beside the scene folder (or in it). Returns nullopt when there is none.
std::optional<Intrinsics> ReplicaCamParams(const fs::path& dir, double& scale, std::string& file) {
    for (const fs::path& f : {dir / "cam_params.json", dir.parent_path() / "cam_params.json"}) {
        if (!fs::is_regular_file(f)) continue;
        std::ifstream in(f);
        const auto doc = nlohmann::json::parse(in, nullptr, false);
        if (doc.is_discarded()) throw core::FileError(f.string(), "json", "not valid JSON");
        if (!doc.contains("camera") || !doc["camera"].is_object())
            throw core::FileError(f.string(), "camera", "expected an object");
        const auto& c = doc["camera"];
        auto number = [&](const char* key) {
            if (!c.contains(key) || !c[key].is_number())
                throw core::FileError(f.string(), std::string("camera.") + key,
                                      "expected a number");
            return c[key].get<double>();
        };
        Intrinsics k;
        k.fx = number("fx");
        k.fy = number("fy");
        k.cx = number("cx");
        k.cy = number("cy");
        if (c.contains("scale")) scale = number("scale");
        file = f.string();
        return k;
    }
    return std::nullopt;
}

}  // namespace

DepthFormat ParseDepthFormat(const std::string& name) {
    if (name == "auto") return DepthFormat::kAuto;
    if (name == "tum") return DepthFormat::kTum;
    if (name == "sens") return DepthFormat::kSens;
    if (name == "scannet") return DepthFormat::kScanNet;
    if (name == "synthrooms") return DepthFormat::kSynthRooms;
    if (name == "7scenes") return DepthFormat::kSevenScenes;
    if (name == "redwood") return DepthFormat::kRedwood;
    if (name == "replica") return DepthFormat::kReplica;
    throw core::ConfigError("format = " + name +
                            ": must be auto|tum|sens|scannet|synthrooms|7scenes|redwood|replica");
}

std::string DepthFormatName(DepthFormat format) {
    switch (format) {
        case DepthFormat::kAuto:
            return "auto";
        case DepthFormat::kTum:
            return "tum";
        case DepthFormat::kSens:
            return "sens";
        case DepthFormat::kScanNet:
            return "scannet";
        case DepthFormat::kSynthRooms:
            return "synthrooms";
        case DepthFormat::kSevenScenes:
            return "7scenes";
        case DepthFormat::kRedwood:
            return "redwood";
        case DepthFormat::kReplica:
            return "replica";
    }
    return "auto";
}

DepthFormat DetectDepthFormat(const std::string& path) {
    const fs::path p(path);
    if (fs::is_regular_file(p) && p.extension() == ".sens") return DepthFormat::kSens;
    if (!fs::exists(p)) throw core::FileError(path, "input", "does not exist");
    if (fs::is_directory(p)) {
        if (fs::exists(p / "depth.txt")) return DepthFormat::kTum;
        if (fs::exists(p / "scene.json") && fs::exists(p / "intrinsic"))
            return DepthFormat::kSynthRooms;
        if (fs::exists(p / "intrinsic")) return DepthFormat::kScanNet;
        if (fs::exists(p / "pose") && fs::exists(p / "depth")) return DepthFormat::kSynthRooms;
        if (HasFramePngs(p, ".depth.png")) return DepthFormat::kSevenScenes;
        if (fs::exists(p / "traj.txt") && fs::is_directory(p / "results"))
            return DepthFormat::kReplica;
        if (fs::exists(p / "trajectory.log") || fs::is_directory(p / "depth"))
            return DepthFormat::kRedwood;
    }
    throw core::FileError(path, "format", "cannot tell the depth format; pass --format");
}

DepthSequence::DepthSequence(const std::string& path, DepthFormat format,
                             const SequenceOverrides& overrides)
    : path_(path),
      format_(format == DepthFormat::kAuto ? DetectDepthFormat(path) : format),
      max_depth_(overrides.max_depth) {
    if (format_ == DepthFormat::kSens)
        OpenSens(path);
    else
        OpenFolder(path);
    if (timestamps_.empty())
        throw core::FileError(path, "depth frames", "the sequence has no depth frames");
    if (overrides.depth_scale) depth_scale_ = *overrides.depth_scale;
    if (!(depth_scale_ > 0))
        throw core::ConfigError("depth_scale = " + std::to_string(depth_scale_) + ": must be > 0");
    for (const auto& f : depth_files_)
        if (!fs::is_regular_file(f)) throw core::FileError(f, "depth image", "missing file");
    ResolveIntrinsics(overrides);
}

void DepthSequence::OpenSens(const std::string& path) {
    ReadSensIndex(path, sens_header_, sens_frames_);
    index_files_.push_back(path);
    depth_scale_ = sens_header_.depth_shift;
    for (size_t i = 0; i < sens_frames_.size(); ++i) timestamps_.push_back(static_cast<double>(i));
    const Eigen::Matrix4f& k = sens_header_.intrinsic_depth;
    if (k(0, 0) > 0 && k(1, 1) > 0) {
        Intrinsics in = FromMatrix(k.topLeftCorner<3, 3>().cast<double>());
        file_intrinsics_ = in;
        intrinsics_file_ = path + " (intrinsic_depth)";
    }
}

void DepthSequence::OpenFolder(const std::string& path) {
    const fs::path dir(path);
    if (!fs::is_directory(dir))
        throw core::FileError(path, "input",
                              "expected a folder for format " + DepthFormatName(format_));
    if (format_ == DepthFormat::kTum) {
        const std::string list = (dir / "depth.txt").string();
        std::ifstream in(list);
        if (!in) throw core::FileError(list, "open", "missing depth.txt");
        index_files_.push_back(list);
        std::string line;
        int line_no = 0;
        while (std::getline(in, line)) {
            ++line_no;
            if (line.empty() || line[0] == '#') continue;
            std::istringstream ss(line);
            double ts = 0;
            std::string file;
            if (!(ss >> ts >> file))
                throw core::FileError(list, "line " + std::to_string(line_no),
                                      "expected 'timestamp filename'");
            timestamps_.push_back(ts);
            depth_files_.push_back((dir / file).string());
        }
        depth_scale_ = 5000.0;
        return;
    }
    std::vector<std::pair<long long, std::string>> files;
    if (format_ == DepthFormat::kScanNet || format_ == DepthFormat::kSynthRooms) {
        files = NumberedPngs(dir / "depth", "", ".png");
        const fs::path k = dir / "intrinsic" / "intrinsic_depth.txt";
        if (fs::exists(k)) {
            file_intrinsics_ = FromMatrix(ReadTextMatrix(k.string(), 4, 4).topLeftCorner<3, 3>());
            intrinsics_file_ = k.string();
            index_files_.push_back(k.string());
        } else {
            intrinsics_file_ = k.string();
        }
        depth_scale_ = 1000.0;
    } else if (format_ == DepthFormat::kSevenScenes) {
        files = NumberedPngs(dir, "frame-", ".depth.png");
        for (const fs::path& k :
             {dir / "camera-intrinsics.txt", dir.parent_path() / "camera-intrinsics.txt"}) {
            if (!fs::exists(k)) continue;
            file_intrinsics_ = FromMatrix(ReadTextMatrix(k.string(), 3, 3));
            intrinsics_file_ = k.string();
            index_files_.push_back(k.string());
            break;
        }
        depth_scale_ = 1000.0;
        invalid_value_ = 65535;
    } else if (format_ == DepthFormat::kRedwood) {
        files = NumberedPngs(dir / "depth", "", ".png");
        std::string file;
        file_intrinsics_ = RedwoodJsonIntrinsics(dir, file);
        if (file_intrinsics_) {
            intrinsics_file_ = file;
            index_files_.push_back(file);
        }
        depth_scale_ = 1000.0;
    } else if (format_ == DepthFormat::kReplica) {
        files = NumberedPngs(dir / "results", "depth", ".png");
        depth_scale_ = 6553.5;
        std::string file;
        file_intrinsics_ = ReplicaCamParams(dir, depth_scale_, file);
        if (file_intrinsics_) {
            intrinsics_file_ = file;
            index_files_.push_back(file);
        } else {
            intrinsics_file_ = (dir.parent_path() / "cam_params.json").string();
        }
    }
    for (const auto& [n, f] : files) {
        timestamps_.push_back(static_cast<double>(n));
        depth_files_.push_back(f);
    }
    if (files.empty())
        throw core::FileError(path, "depth frames",
                              "no depth PNGs found for format " + DepthFormatName(format_));
}

void DepthSequence::ResolveIntrinsics(const SequenceOverrides& overrides) {
    const DepthImage first = LoadDepth(0);
    if (overrides.intrinsics) {
        const auto& v = *overrides.intrinsics;
        intrinsics_ = {v[0], v[1], v[2], v[3], 0, 0};
        intrinsics_source_ = "--intrinsics";
    } else if (file_intrinsics_) {
        intrinsics_ = *file_intrinsics_;
        intrinsics_source_ = "file " + intrinsics_file_;
    } else if (format_ == DepthFormat::kTum) {
        intrinsics_ = {517.3, 516.5, 318.6, 255.3, 0, 0};
        intrinsics_source_ = "default TUM freiburg1";
    } else if (format_ == DepthFormat::kSevenScenes) {
        intrinsics_ = {585.0, 585.0, 320.0, 240.0, 0, 0};
        intrinsics_source_ = "default 7-Scenes";
    } else if (format_ == DepthFormat::kRedwood) {
        intrinsics_ = {525.0, 525.0, 319.5, 239.5, 0, 0};
        intrinsics_source_ = "default PrimeSense (Redwood)";
    } else {
        const std::string where = intrinsics_file_.empty() ? path_ : intrinsics_file_;
        throw core::FileError(where, "intrinsics", "missing; give --intrinsics fx,fy,cx,cy");
    }
    intrinsics_.width = first.width;
    intrinsics_.height = first.height;
    intrinsics_.Validate();
}

DepthImage DepthSequence::LoadDepth(size_t i) const {
    if (format_ == DepthFormat::kSens) {
        const auto raw = ReadSensDepth(path_, sens_header_, sens_frames_[i]);
        return DepthFromRaw(raw, static_cast<int>(sens_header_.depth_width),
                            static_cast<int>(sens_header_.depth_height), depth_scale_,
                            invalid_value_, max_depth_);
    }
    const Image16 img = ReadPng16(depth_files_[i]);
    if (intrinsics_.width > 0 &&
        (img.width != intrinsics_.width || img.height != intrinsics_.height))
        throw core::FileError(depth_files_[i], "depth image", "size differs from the first frame");
    return DepthFromRaw(img.pixels, img.width, img.height, depth_scale_, invalid_value_,
                        max_depth_);
}

}  // namespace utto::recon::io
