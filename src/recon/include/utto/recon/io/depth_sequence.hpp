#pragma once
// Depth sequences on disk: TUM RGB-D, ScanNet .sens, ScanNet-exported folders, SynthRooms scenes,
// 7-Scenes, Redwood and Replica as NICE-SLAM lays it out (results/depthNNNNNN.png, traj.txt,
// cam_params.json). A DepthSequence exposes depth, intrinsics and timestamps only; ground-truth
// poses are read by ReadGroundTruth (ground_truth.hpp), never through this class.

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "utto/recon/camera.hpp"
#include "utto/recon/io/sens_file.hpp"

namespace utto::recon::io {

enum class DepthFormat {
    kAuto,
    kTum,
    kSens,
    kScanNet,
    kSynthRooms,
    kSevenScenes,
    kRedwood,
    kReplica
};

/// Parses "auto|tum|sens|scannet|synthrooms|7scenes|redwood|replica"; throws ConfigError otherwise.
DepthFormat ParseDepthFormat(const std::string& name);
/// The name ParseDepthFormat accepts for `format`.
std::string DepthFormatName(DepthFormat format);
/// Guesses the format from the files present; throws FileError when nothing matches.
DepthFormat DetectDepthFormat(const std::string& path);

/// Values given on the command line that replace what the format provides.
struct SequenceOverrides {
    std::optional<std::array<double, 4>> intrinsics;  ///< fx, fy, cx, cy
    std::optional<double> depth_scale;                ///< raw value / scale = metres
    double max_depth = 5.0;                           ///< depths beyond this are invalid (m)
};

/// An opened depth sequence. Loading a frame decodes only its depth.
class DepthSequence {
  public:
    /// Opens `path`, checks that every depth file exists and that the first frame decodes with the
    /// expected size; throws FileError naming the file and field otherwise.
    DepthSequence(const std::string& path, DepthFormat format, const SequenceOverrides& overrides);

    [[nodiscard]] size_t NumFrames() const { return timestamps_.size(); }
    /// The frame's own timestamp, or its index where the format has none.
    [[nodiscard]] double Timestamp(size_t i) const { return timestamps_[i]; }
    [[nodiscard]] const std::vector<double>& Timestamps() const { return timestamps_; }
    /// Decodes frame i to metres; throws FileError on a missing or malformed depth image.
    [[nodiscard]] DepthImage LoadDepth(size_t i) const;

    /// The depth image file of frame i (empty for .sens).
    [[nodiscard]] std::string DepthFile(size_t i) const {
        return depth_files_.empty() ? "" : depth_files_[i];
    }
    [[nodiscard]] DepthFormat format() const { return format_; }
    [[nodiscard]] const std::string& path() const { return path_; }
    [[nodiscard]] const Intrinsics& intrinsics() const { return intrinsics_; }
    [[nodiscard]] double depth_scale() const { return depth_scale_; }
    /// Where the intrinsics came from ("file <path>", "--intrinsics", "default <dataset>").
    [[nodiscard]] const std::string& intrinsics_source() const { return intrinsics_source_; }
    /// Small files that define the sequence (index, intrinsics, .sens), for provenance hashes.
    [[nodiscard]] const std::vector<std::string>& index_files() const { return index_files_; }

  private:
    void OpenFolder(const std::string& path);
    void OpenSens(const std::string& path);
    void ResolveIntrinsics(const SequenceOverrides& overrides);

    std::string path_;
    DepthFormat format_;
    Intrinsics intrinsics_;
    std::optional<Intrinsics> file_intrinsics_;
    std::string intrinsics_file_;
    double depth_scale_ = 1000.0;
    double max_depth_ = 5.0;
    uint16_t invalid_value_ = 0;
    std::string intrinsics_source_;
    std::vector<double> timestamps_;
    std::vector<std::string> depth_files_;
    std::vector<std::string> index_files_;
    SensHeader sens_header_;
    std::vector<SensFrameIndex> sens_frames_;
};

}  // namespace utto::recon::io
