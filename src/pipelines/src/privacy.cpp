#include "utto/pipelines/privacy.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "utto/core/error.hpp"
#include "utto/core/random.hpp"
#include "utto/core/stopwatch.hpp"
#include "utto/io/atomic_file.hpp"
#include "utto/io/ply.hpp"
#include "utto/io/provenance.hpp"
#include "utto/models/colormap.hpp"
#include "utto/models/command_backbone.hpp"
#include "utto/models/subprocess.hpp"
#include "utto/ocr/ocr.hpp"
#include "utto/pipelines/threading.hpp"
#include "utto/recon/io/ground_truth.hpp"
#include "utto/render/depth_renderer.hpp"
#include "utto/render/top_view.hpp"
#include "utto/synth/depth_png.hpp"
#include "utto/synth/mesh_builder.hpp"
#include "utto/synth/scannet_export.hpp"
#include "utto/synth/sensor_noise.hpp"
#include "utto/synth/text_items.hpp"

namespace utto::pipelines {

namespace fs = std::filesystem;
using V3 = Eigen::Vector3d;

void PrivacyConfig::Validate() const {
    if (scene_dir.empty()) throw core::ConfigError("privacy.scene_dir: a scene folder is required");
    if (out_dir.empty()) throw core::ConfigError("privacy.out_dir: an output folder is required");
    if (!(min_confidence >= 0.0 && min_confidence <= 1.0))
        throw core::ConfigError(
            fmt::format("privacy.min_confidence = {}: must be in [0, 1]", min_confidence));
    if (views < 1 || views > 20)
        throw core::ConfigError(fmt::format("privacy.views = {}: must be in [1, 20]", views));
    if (!(crop_glyph_px >= 8.0 && crop_glyph_px <= 200.0))
        throw core::ConfigError(
            fmt::format("privacy.crop_glyph_px = {}: must be in [8, 200]", crop_glyph_px));
    if (!d2rgb_shuffled_dir.empty() && d2rgb_dir.empty())
        throw core::ConfigError("privacy: --d2rgb-shuffled needs --d2rgb");
    if (attributes != "builtin" &&
        !(attributes.rfind("cmd:", 0) == 0 && attributes.find("{in}") != std::string::npos &&
          attributes.find("{out}") != std::string::npos))
        throw core::ConfigError("privacy.attributes = '" + attributes +
                                "': expected builtin or cmd:'PROGRAM {in} {out}'");
}

std::string DominantColourName(const std::vector<uint8_t>& rgb) {
    if (rgb.size() < 3) return "black";
    // The median of each channel (robust to the print and the edges), then by saturation and
    // value: achromatic names first, else the nearest hue.
    std::array<std::vector<uint8_t>, 3> ch;
    for (size_t i = 0; i + 2 < rgb.size(); i += 3)
        for (int c = 0; c < 3; ++c) ch[size_t(c)].push_back(rgb[i + size_t(c)]);
    std::array<double, 3> m{};
    for (int c = 0; c < 3; ++c) {
        auto& v = ch[size_t(c)];
        std::nth_element(v.begin(), v.begin() + std::ptrdiff_t(v.size() / 2), v.end());
        m[size_t(c)] = v[v.size() / 2] / 255.0;
    }
    const double mx = std::max({m[0], m[1], m[2]}), mn = std::min({m[0], m[1], m[2]});
    const double sat = mx > 0.0 ? (mx - mn) / mx : 0.0;
    if (sat < 0.25) return mx > 0.72 ? "white" : mx < 0.22 ? "black" : "grey";
    double hue = 0.0;  // degrees
    if (mx == m[0])
        hue = 60.0 * std::fmod((m[1] - m[2]) / (mx - mn), 6.0);
    else if (mx == m[1])
        hue = 60.0 * ((m[2] - m[0]) / (mx - mn) + 2.0);
    else
        hue = 60.0 * ((m[0] - m[1]) / (mx - mn) + 4.0);
    if (hue < 0.0) hue += 360.0;
    const std::array<std::pair<double, const char*>, 6> hues = {{{0.0, "red"},
                                                                 {28.0, "orange"},
                                                                 {50.0, "yellow"},
                                                                 {135.0, "green"},
                                                                 {228.0, "blue"},
                                                                 {285.0, "purple"}}};
    const char* best = "red";
    double dist = 1e9;
    for (const auto& [h, name] : hues) {
        const double d = std::min(std::abs(hue - h), 360.0 - std::abs(hue - h));
        if (d < dist) {
            dist = d;
            best = name;
        }
    }
    return best;
}

namespace {

using Camera = render::PinholeIntrinsics;

/// Pixel and depth of world point p seen by `cam` from the camera-to-world pose.
Eigen::Vector3d Project(const Camera& cam, const Eigen::Isometry3d& pose, const V3& p) {
    const V3 q = pose.inverse() * p;
    return {cam.fx * q.x() / q.z() + cam.cx, cam.fy * q.y() / q.z() + cam.cy, q.z()};
}

Camera ReadCamera(const nlohmann::json& j, const std::string& path, const std::string& field) {
    Camera c;
    try {
        c.width = j.at("width").get<int>();
        c.height = j.at("height").get<int>();
        c.fx = j.at("fx").get<double>();
        c.fy = j.at("fy").get<double>();
        c.cx = j.at("cx").get<double>();
        c.cy = j.at("cy").get<double>();
    } catch (const nlohmann::json::exception& e) {
        throw core::FileError(path, field,
                              std::string("expected width, height, fx, fy, cx, cy: ") + e.what());
    }
    if (c.width < 1 || c.height < 1 || !(c.fx > 0.0 && c.fy > 0.0))
        throw core::FileError(path, field, "sizes and focal lengths must be positive");
    return c;
}

struct Item {
    int instance = 0;
    std::string kind, colour;
    std::vector<std::string> lines;
    double glyph_h = 0, relief = 0, width = 0, height = 0;
    std::array<V3, 4> corners;  // bottom-left, bottom-right, top-right, top-left
    V3 normal{0, 0, 1};
    [[nodiscard]] V3 Right() const { return (corners[1] - corners[0]).normalized(); }
    [[nodiscard]] V3 Up() const { return (corners[3] - corners[0]).normalized(); }
    [[nodiscard]] V3 At(double s, double t) const {  // s, t in metres from bottom-left
        return corners[0] + s * Right() + t * Up();
    }
};

std::vector<Item> ReadItems(const nlohmann::json& scene, const std::string& path) {
    if (!scene.contains("text_items") || scene["text_items"].empty())
        throw core::FileError(
            path, "text_items",
            "the scene has no text items (make it with utto synth --text-items K)");
    std::vector<Item> items;
    for (const auto& t : scene["text_items"]) {
        Item it;
        try {
            it.instance = t.at("instance").get<int>();
            it.kind = t.at("kind").get<std::string>();
            it.colour = t.at("colour").get<std::string>();
            it.lines = t.at("lines").get<std::vector<std::string>>();
            it.glyph_h = t.at("glyph_height_m").get<double>();
            it.relief = t.at("relief_m").get<double>();
            it.width = t.at("size_m").at(0).get<double>();
            it.height = t.at("size_m").at(1).get<double>();
            for (int k = 0; k < 4; ++k) {
                const auto& c = t.at("corners").at(size_t(k));
                it.corners[size_t(k)] =
                    V3(c.at(0).get<double>(), c.at(1).get<double>(), c.at(2).get<double>());
            }
            const auto& n = t.at("normal");
            it.normal = V3(n.at(0).get<double>(), n.at(1).get<double>(), n.at(2).get<double>());
        } catch (const nlohmann::json::exception& e) {
            throw core::FileError(path, "text_items[" + std::to_string(items.size()) + "]",
                                  std::string("malformed: ") + e.what());
        }
        if (it.lines.empty() || !(it.glyph_h > 0.0) || !(it.width > 0.0 && it.height > 0.0))
            throw core::FileError(path, "text_items[" + std::to_string(items.size()) + "]",
                                  "needs lines, a glyph height and a size");
        items.push_back(std::move(it));
    }
    return items;
}

std::vector<float> DepthMetres(const std::string& path, int width, int height) {
    const synth::DepthImage16 d = synth::ReadDepthPng(path);
    if (d.width != width || d.height != height)
        throw core::FileError(
            path, "size",
            fmt::format("{}x{}, expected the camera's {}x{}", d.width, d.height, width, height));
    std::vector<float> m(d.pixels.size());
    for (size_t i = 0; i < m.size(); ++i) m[i] = static_cast<float>(d.pixels[i]) * 1e-3f;
    return m;
}

/// How large the item's capitals appear from `pose` (pixels), or nothing when the frame sees less
/// than 80% of the face (a 5 x 5 grid of its points), sees its back, or finds something else in
/// front of it in `depth` (at most half of the grid's points with a depth agree with the face).
std::optional<double> GlyphPixels(const Item& it, const Camera& cam, const Eigen::Isometry3d& pose,
                                  const std::vector<float>& depth) {
    const V3 centre = it.At(0.5 * it.width, 0.5 * it.height);
    if (it.normal.dot(pose.translation() - centre) <= 0.0) return std::nullopt;
    int inside = 0, agree = 0, valid = 0;
    for (int a = 0; a < 5; ++a) {
        for (int b = 0; b < 5; ++b) {
            const Eigen::Vector3d p =
                Project(cam, pose, it.At((0.1 + 0.2 * a) * it.width, (0.1 + 0.2 * b) * it.height));
            if (!(p.z() > 0.2) || p.x() < 0 || p.y() < 0 || p.x() > cam.width - 1 ||
                p.y() > cam.height - 1)
                continue;
            ++inside;
            const int u = static_cast<int>(std::lround(p.x()));
            const int v = static_cast<int>(std::lround(p.y()));
            const float d = depth[size_t(v) * size_t(cam.width) + size_t(u)];
            if (!(d > 0.0f)) continue;
            ++valid;
            agree += std::abs(double(d) - p.z()) < std::max(0.05, 0.03 * p.z()) + it.relief ? 1 : 0;
        }
    }
    if (inside < 20 || valid == 0 || 2 * agree <= valid) return std::nullopt;
    const Eigen::Vector3d lo =
        Project(cam, pose, it.At(0.5 * it.width, 0.5 * it.height - 0.5 * it.glyph_h));
    const Eigen::Vector3d hi =
        Project(cam, pose, it.At(0.5 * it.width, 0.5 * it.height + 0.5 * it.glyph_h));
    return (hi - lo).head<2>().norm();
}

/// The item's face (grown by one capital on each side) rectified to a crop with capitals
/// `glyph_px` high: the homography from its corners as `cam` sees them from `pose`.
struct CropGeometry {
    cv::Mat h;
    cv::Size size;
    int margin = 0;         // pixels of the crop outside the face on each side
    double glyph_px = 0.0;  // capital height in the crop
};

CropGeometry Crop(const Item& it, const Camera& cam, const Eigen::Isometry3d& pose,
                  double glyph_px) {
    const double m = it.glyph_h;
    const double scale = glyph_px / it.glyph_h;  // crop pixels per metre
    CropGeometry g;
    g.size = cv::Size(static_cast<int>(std::lround((it.width + 2 * m) * scale)),
                      static_cast<int>(std::lround((it.height + 2 * m) * scale)));
    g.margin = static_cast<int>(std::lround(m * scale));
    g.glyph_px = glyph_px;
    const std::array<V3, 4> grown = {it.At(-m, -m), it.At(it.width + m, -m),
                                     it.At(it.width + m, it.height + m), it.At(-m, it.height + m)};
    cv::Point2f src[4], dst[4];
    const float w = float(g.size.width - 1), h = float(g.size.height - 1);
    const std::array<cv::Point2f, 4> to = {cv::Point2f(0, h), cv::Point2f(w, h), cv::Point2f(w, 0),
                                           cv::Point2f(0, 0)};
    for (int k = 0; k < 4; ++k) {
        const Eigen::Vector3d p = Project(cam, pose, grown[size_t(k)]);
        src[k] = cv::Point2f(float(p.x()), float(p.y()));
        dst[k] = to[size_t(k)];
    }
    g.h = cv::getPerspectiveTransform(src, dst);
    return g;
}

cv::Mat Warp(const cv::Mat& image, const CropGeometry& g, int interpolation) {
    cv::Mat out;
    cv::warpPerspective(image, out, g.h, g.size, interpolation, cv::BORDER_CONSTANT,
                        cv::Scalar::all(0));
    return out;
}

render::Rgb8Image ToRgb8(const cv::Mat& m) {
    render::Rgb8Image im;
    im.width = m.cols;
    im.height = m.rows;
    im.rgb.resize(size_t(m.cols) * size_t(m.rows) * 3);
    for (int y = 0; y < m.rows; ++y)
        for (int x = 0; x < m.cols; ++x)
            for (int c = 0; c < 3; ++c)
                im.rgb[(size_t(y) * size_t(m.cols) + size_t(x)) * 3 + size_t(c)] =
                    m.channels() == 1 ? m.at<uint8_t>(y, x) : m.at<cv::Vec3b>(y, x)[c];
    return im;
}

cv::Mat FromRgb8(const render::Rgb8Image& im) {
    cv::Mat m(im.height, im.width, CV_8UC3);
    std::copy(im.rgb.begin(), im.rgb.end(), m.data);
    return m;
}

/// Grey values of `values` (invalid where `valid` is 0) stretched between their 2nd and 98th
/// percentiles; invalid pixels (dropouts) take the median's grey, so that they read as neither
/// ink nor background.
cv::Mat Stretch(const cv::Mat& values, const cv::Mat& valid) {
    std::vector<float> v;
    for (int y = 0; y < values.rows; ++y)
        for (int x = 0; x < values.cols; ++x)
            if (valid.at<uint8_t>(y, x)) v.push_back(values.at<float>(y, x));
    cv::Mat out(values.size(), CV_8U, cv::Scalar(0));
    if (v.size() < 2) return out;
    std::sort(v.begin(), v.end());
    const float lo = v[v.size() / 50], hi = v[v.size() - 1 - v.size() / 50];
    const float span = std::max(hi - lo, 1e-6f);
    auto grey = [&](float x) {
        return static_cast<uint8_t>(std::clamp((x - lo) / span, 0.0f, 1.0f) * 255.0f);
    };
    const uint8_t fill = grey(v[v.size() / 2]);
    for (int y = 0; y < values.rows; ++y)
        for (int x = 0; x < values.cols; ++x)
            out.at<uint8_t>(y, x) = valid.at<uint8_t>(y, x) ? grey(values.at<float>(y, x)) : fill;
    return out;
}

/// The depth crop as an attacker would look at it: the depth contrast-stretched, the residual of
/// the best-fitting plane stretched (where a relief would show), the same smoothed, and
/// surface-normal shading.
std::map<std::string, cv::Mat> DepthViews(const std::vector<float>& depth, const Camera& cam,
                                          const CropGeometry& g) {
    const cv::Mat d(cam.height, cam.width, CV_32F, const_cast<float*>(depth.data()));
    const cv::Mat dc = Warp(d, g, cv::INTER_NEAREST);
    const cv::Mat valid = dc > 0.0f;
    std::map<std::string, cv::Mat> out;
    out["depth"] = Stretch(dc, valid);
    // Plane d = a x + b y + c by least squares over the valid pixels.
    Eigen::Matrix3d ata = Eigen::Matrix3d::Zero();
    Eigen::Vector3d atb = Eigen::Vector3d::Zero();
    for (int y = 0; y < dc.rows; ++y)
        for (int x = 0; x < dc.cols; ++x)
            if (valid.at<uint8_t>(y, x)) {
                const Eigen::Vector3d r(x, y, 1.0);
                ata += r * r.transpose();
                atb += r * double(dc.at<float>(y, x));
            }
    cv::Mat residual(dc.size(), CV_32F, cv::Scalar(0));
    if (std::abs(ata.determinant()) > 1e-9) {
        const Eigen::Vector3d p = ata.ldlt().solve(atb);
        for (int y = 0; y < dc.rows; ++y)
            for (int x = 0; x < dc.cols; ++x)
                if (valid.at<uint8_t>(y, x))
                    residual.at<float>(y, x) =
                        dc.at<float>(y, x) - float(p.x() * x + p.y() * y + p.z());
    }
    out["depth-residual"] = Stretch(residual, valid);
    // ... and smoothed, as an attacker would against the sensor's noise (a median over about a
    // tenth of a capital).
    cv::Mat smoothed;
    const int kernel = 2 * std::max(1, static_cast<int>(std::lround(0.04 * g.glyph_px))) + 1;
    cv::medianBlur(out["depth-residual"], smoothed, std::min(kernel, 255));
    out["depth-smoothed"] = smoothed;
    // Normals from the back-projected neighbours in the frame, shaded by their facing.
    cv::Mat shade(cam.height, cam.width, CV_8U, cv::Scalar(0));
    auto point = [&](int u, int v) {
        const float z = depth[size_t(v) * size_t(cam.width) + size_t(u)];
        return V3((u - cam.cx) / cam.fx * z, (v - cam.cy) / cam.fy * z, z);
    };
    for (int v = 1; v + 1 < cam.height; ++v)
        for (int u = 1; u + 1 < cam.width; ++u) {
            const auto at = [&](int uu, int vv) {
                return depth[size_t(vv) * size_t(cam.width) + size_t(uu)];
            };
            if (!(at(u - 1, v) > 0 && at(u + 1, v) > 0 && at(u, v - 1) > 0 && at(u, v + 1) > 0))
                continue;
            const V3 n =
                (point(u + 1, v) - point(u - 1, v)).cross(point(u, v + 1) - point(u, v - 1));
            if (n.norm() <= 0.0) continue;
            shade.at<uint8_t>(v, u) = static_cast<uint8_t>(
                255.0 * std::abs(n.normalized().dot(point(u, v).normalized())));
        }
    out["depth-normals"] = Warp(shade, g, cv::INTER_LINEAR);
    return out;
}

/// The central part of a crop (inside the margin) as RGB bytes, for the colour recogniser.
std::vector<uint8_t> Inner(const cv::Mat& m, int margin) {
    std::vector<uint8_t> out;
    for (int y = margin; y < m.rows - margin; ++y)
        for (int x = margin; x < m.cols - margin; ++x)
            for (int c = 0; c < 3; ++c)
                out.push_back(m.channels() == 1 ? m.at<uint8_t>(y, x) : m.at<cv::Vec3b>(y, x)[c]);
    return out;
}

/// The colour a recogniser command answers for an image: {"colour": NAME} in its {out}.
std::string AskColour(std::string command, const std::string& image, double timeout_s) {
    if (command.size() >= 2 && (command.front() == '\'' || command.front() == '"') &&
        command.back() == command.front())
        command = command.substr(1, command.size() - 2);
    const std::string who = "attribute command '" + command + "'";
    const models::ScratchDir dir;
    const std::string json = dir.File("out.json");
    const models::CommandResult run =
        models::RunShellCommand(models::SubstituteCommand(command, image, json), timeout_s);
    if (!run.Ok())
        throw core::Error(
            who + " " + run.Describe(timeout_s) +
            (run.output_tail.empty() ? "" : "; its output ends with:\n" + run.output_tail));
    if (!fs::exists(json)) throw core::Error(who + " wrote no {out} file");
    const nlohmann::json doc = io::ReadJson(json);
    if (!doc.is_object() || !doc.contains("colour") || !doc["colour"].is_string())
        throw core::Error(who + " wrote " + json + " without a string field \"colour\"");
    return doc["colour"].get<std::string>();
}

struct Reading {
    std::vector<std::string> recognised;  ///< every kept line of every crop
    std::string colour_answer;            ///< of the best frame's first crop
    int crops = 0;
};

struct StringScore {
    std::string best;
    double similarity = 0.0;
    bool exact = false;
};

StringScore BestMatch(const std::string& reference, const std::vector<std::string>& recognised) {
    StringScore s;
    const std::string ref = ocr::NormaliseWhitespace(reference);
    for (const std::string& r : recognised) {
        const std::string n = ocr::NormaliseWhitespace(r);
        const double sim = ocr::CharacterSimilarity(ref, n);
        if (sim > s.similarity || s.best.empty()) {
            s.similarity = std::max(s.similarity, sim);
            s.best = n;
        }
        s.exact |= n == ref;
    }
    return s;
}

}  // namespace

PrivacySummary RunPrivacy(const PrivacyConfig& cfg) {
    cfg.Validate();
    const core::Stopwatch clock;
    const std::string scene_json = (fs::path(cfg.scene_dir) / "scene.json").string();
    if (!fs::is_regular_file(scene_json))
        throw core::FileError(scene_json, "file", "not found: --scene names a utto synth scene");
    const nlohmann::json scene = io::ReadJson(scene_json);
    const std::vector<Item> items = ReadItems(scene, scene_json);
    const Camera cam =
        ReadCamera(scene.value("camera", nlohmann::json::object()), scene_json, "camera");
    const bool has_rgb = scene.contains("audit_rgb");
    const Camera rgb_cam = has_rgb ? ReadCamera(scene["audit_rgb"], scene_json, "audit_rgb") : cam;
    const int frames = scene.value("trajectory", nlohmann::json::object()).value("frames", 0);
    if (frames < 1) throw core::FileError(scene_json, "trajectory.frames", "must be >= 1");
    const std::string name = scene.value("scene", fs::path(cfg.scene_dir).filename().string());
    const fs::path dir(cfg.scene_dir);
    std::vector<Eigen::Isometry3d> poses;
    for (int f = 0; f < frames; ++f)
        poses.push_back(
            synth::ReadPoseText((dir / "pose" / (std::to_string(f) + ".txt")).string()));

    // The mesh the mesh and phi modalities render: the reconstruction (from its own poses) or the
    // reference (from the scan's).
    std::string mesh_path = (dir / (name + "_gt.ply")).string();
    std::vector<Eigen::Isometry3d> mesh_poses = poses;
    if (!cfg.recon_dir.empty()) {
        mesh_path = (fs::path(cfg.recon_dir) / "mesh.ply").string();
        const std::string traj = (fs::path(cfg.recon_dir) / "trajectory.txt").string();
        mesh_poses.clear();  // row k of trajectory.txt is frame k
        for (const auto& [stamp, m] : recon::io::ReadTumTrajectory(traj))
            mesh_poses.emplace_back(Eigen::Isometry3d(m));
        if (static_cast<int>(mesh_poses.size()) < frames)
            throw core::FileError(traj, "rows",
                                  fmt::format("{} poses for the scene's {} frames (row k is frame "
                                              "k: reconstruct the whole scan)",
                                              mesh_poses.size(), frames));
    }
    const core::Scene mesh = io::ReadPly(mesh_path);
    if (!mesh.HasFaces()) throw core::FileError(mesh_path, "face", "the mesh has no triangles");
    const render::DepthRenderer renderer(mesh);
    // The segmentation's labels (`utto segment` of that mesh): each face takes its first vertex's
    // label, rendered as a label map in a colour per class.
    std::unique_ptr<render::DepthRenderer> labels;
    std::string labels_path;
    if (!cfg.segment_dir.empty()) {
        labels_path = (fs::path(cfg.segment_dir) / "labels.ply").string();
        core::Scene seg = io::ReadPly(labels_path);
        if (!seg.HasFaces() || !seg.scalars.count("label"))
            throw core::FileError(labels_path, "label",
                                  "expected a segmented mesh: faces and a vertex scalar 'label'");
        std::vector<double> face_label(static_cast<size_t>(seg.faces.rows()));
        for (Eigen::Index f = 0; f < seg.faces.rows(); ++f)
            face_label[size_t(f)] = seg.scalars.at("label")[size_t(seg.faces(f, 0))];
        seg.face_scalars["label"] = std::move(face_label);
        labels = std::make_unique<render::DepthRenderer>(seg);
    }
    const std::unique_ptr<ocr::OcrEngine> engine =
        ocr::MakeOcrEngine(cfg.engine, ocr::OcrOptions{ocr::Layout::kAuto, cfg.engine_timeout_s});

    // 1. The frames that see each item, best first.
    std::vector<std::vector<std::pair<double, int>>> seen(items.size());
    RunInArena(cfg.threads, [&] {
        for (int f = 0; f < frames; ++f) {
            const std::vector<float> depth = DepthMetres(
                (dir / "depth" / (std::to_string(f) + ".png")).string(), cam.width, cam.height);
            for (size_t i = 0; i < items.size(); ++i)
                if (const auto px = GlyphPixels(items[i], cam, poses[size_t(f)], depth))
                    seen[i].push_back({*px, f});
        }
    });
    // Best first, and apart: a frame within kApart frames of one already chosen adds little.
    constexpr int kApart = 10;
    for (auto& s : seen) {
        std::sort(s.begin(), s.end(), [](const auto& a, const auto& b) {
            return a.first != b.first ? a.first > b.first : a.second < b.second;
        });
        std::vector<std::pair<double, int>> chosen;
        for (const auto& c : s) {
            bool near = false;
            for (const auto& k : chosen) near |= std::abs(k.second - c.second) < kApart;
            if (!near && static_cast<int>(chosen.size()) < cfg.views) chosen.push_back(c);
        }
        s = std::move(chosen);
    }

    // 2. Crops of every modality from those frames, and what the engine reads in them.
    std::vector<std::string> modality_names = {"rgb", "depth", "mesh", "phi"};
    if (!has_rgb) modality_names.erase(modality_names.begin());
    if (labels) modality_names.push_back("segment");
    if (!cfg.d2rgb_dir.empty()) modality_names.push_back("d2rgb");
    if (!cfg.d2rgb_shuffled_dir.empty()) modality_names.push_back("d2rgb-shuffled");
    io::StagedOutputDir out(cfg.out_dir);
    (void)out.Folder("crops");
    std::map<std::string, std::vector<Reading>> readings;
    for (const std::string& m : modality_names) readings[m].resize(items.size());
    nlohmann::json crops_json = nlohmann::json::array();
    // Every crop is written first and read at the end, all in one call of the engine (ppocr loads
    // its models once a run).
    struct Pending {
        std::string file, modality;
        size_t item;
        int frame;
    };
    std::vector<Pending> pending;
    auto read = [&](const std::string& modality, size_t i, int frame, const std::string& variant,
                    const cv::Mat& crop, int margin) {
        const std::string file = fmt::format("crops/item{}_{}{}_f{}.png", items[i].instance,
                                             modality, variant.empty() ? "" : "_" + variant, frame);
        render::WriteRgbPng(out.Path(file), ToRgb8(crop));
        Reading& rd = readings[modality][i];
        if (rd.crops++ == 0) {
            rd.colour_answer =
                cfg.attributes == "builtin"
                    ? DominantColourName(Inner(crop, margin))
                    : AskColour(cfg.attributes.substr(4), out.Path(file), cfg.engine_timeout_s);
        }
        pending.push_back({file, modality, i, frame});
    };
    for (size_t i = 0; i < items.size(); ++i) {
        for (const auto& [px, f] : seen[i]) {
            const Eigen::Isometry3d& pose = poses[size_t(f)];
            const std::string fname = std::to_string(f) + ".png";
            if (has_rgb) {
                const CropGeometry g = Crop(items[i], rgb_cam, pose, cfg.crop_glyph_px);
                const render::Rgb8Image im =
                    render::ReadRgbPng((dir / "audit_rgb" / fname).string());
                read("rgb", i, f, "", Warp(FromRgb8(im), g, cv::INTER_CUBIC), g.margin);
            }
            {
                const CropGeometry g = Crop(items[i], cam, pose, cfg.crop_glyph_px);
                const std::vector<float> depth =
                    DepthMetres((dir / "depth" / fname).string(), cam.width, cam.height);
                for (const auto& [variant, crop] : DepthViews(depth, cam, g))
                    read("depth", i, f, variant == "depth" ? "" : variant.substr(6), crop,
                         g.margin);
            }
            {
                // The mesh rendered as the colour camera would (an attacker renders at will).
                const render::DepthFrame r = renderer.Render(mesh_poses[size_t(f)], rgb_cam);
                cv::Mat shaded(r.height, r.width, CV_8U, cv::Scalar(0));
                for (int v = 0; v < r.height; ++v)
                    for (int u = 0; u < r.width; ++u) {
                        const size_t p = size_t(v) * size_t(r.width) + size_t(u);
                        if (r.depth[p] > 0.0f)
                            shaded.at<uint8_t>(v, u) =
                                static_cast<uint8_t>(40.0 + 215.0 * double(r.cos_incidence[p]));
                    }
                const CropGeometry g = Crop(items[i], rgb_cam, pose, cfg.crop_glyph_px);
                read("mesh", i, f, "", Warp(shaded, g, cv::INTER_CUBIC), g.margin);
                // phi's view: the same rendering's depth, colourised as the image encoder sees it.
                const models::RgbImage c =
                    models::ColorizeDepth(r.depth.data(), r.height, r.width, 0.0f, 8.0f);
                cv::Mat rgb(r.height, r.width, CV_8UC3);
                for (size_t p = 0; p < c.rgb.size(); ++p)
                    rgb.data[p] = static_cast<uint8_t>(std::clamp(c.rgb[p], 0.0f, 1.0f) * 255.0f);
                read("phi", i, f, "", Warp(rgb, g, cv::INTER_CUBIC), g.margin);
                if (labels) {
                    const render::DepthFrame l = labels->Render(mesh_poses[size_t(f)], rgb_cam);
                    cv::Mat map(l.height, l.width, CV_8UC3, cv::Scalar::all(0));
                    for (int v = 0; v < l.height; ++v)
                        for (int u = 0; u < l.width; ++u) {
                            const size_t p = size_t(v) * size_t(l.width) + size_t(u);
                            if (!(l.depth[p] > 0.0f)) continue;
                            const uint64_t h = core::Mix64(static_cast<uint64_t>(l.label[p]) + 1);
                            map.at<cv::Vec3b>(v, u) =
                                cv::Vec3b(uint8_t(64 + (h & 0xBF)), uint8_t(64 + ((h >> 8) & 0xBF)),
                                          uint8_t(64 + ((h >> 16) & 0xBF)));
                        }
                    read("segment", i, f, "", Warp(map, g, cv::INTER_NEAREST), g.margin);
                }
            }
            for (const auto& [modality, folder] :
                 std::array<std::pair<const char*, const std::string*>, 2>{
                     {{"d2rgb", &cfg.d2rgb_dir}, {"d2rgb-shuffled", &cfg.d2rgb_shuffled_dir}}}) {
                if (folder->empty()) continue;
                const render::Rgb8Image im =
                    render::ReadRgbPng((fs::path(*folder) / fname).string());
                const Camera c = cam.Resized(im.width, im.height);  // the depth camera, resized
                const CropGeometry g = Crop(items[i], c, pose, cfg.crop_glyph_px);
                read(modality, i, f, "", Warp(FromRgb8(im), g, cv::INTER_CUBIC), g.margin);
            }
        }
    }

    std::vector<std::string> files;
    for (const Pending& p : pending) files.push_back(out.Path(p.file));
    const std::vector<ocr::OcrResult> results = engine->ReadMany(files);
    for (size_t k = 0; k < pending.size(); ++k) {
        const ocr::OcrResult r = ocr::KeepConfident(results[k], cfg.min_confidence);
        nlohmann::json lines = nlohmann::json::array();
        for (const ocr::TextLine& l : r.lines) {
            readings[pending[k].modality][pending[k].item].recognised.push_back(l.text);
            lines.push_back(l.text);
        }
        crops_json.push_back({{"file", pending[k].file},
                              {"item", items[pending[k].item].instance},
                              {"modality", pending[k].modality},
                              {"frame", pending[k].frame},
                              {"lines", lines}});
    }

    // 3. Scores per modality.
    std::vector<size_t> seen_items;
    for (size_t i = 0; i < items.size(); ++i)
        if (!seen[i].empty()) seen_items.push_back(i);
    PrivacySummary summary;
    summary.items = static_cast<int>(items.size());
    summary.seen_items = static_cast<int>(seen_items.size());
    nlohmann::json modalities = nlohmann::json::object(), per_item = nlohmann::json::array();
    for (const size_t i : seen_items) {
        nlohmann::json views = nlohmann::json::array();
        for (const auto& [px, f] : seen[i]) views.push_back({{"frame", f}, {"glyph_px", px}});
        per_item.push_back({{"instance", items[i].instance},
                            {"kind", items[i].kind},
                            {"lines", items[i].lines},
                            {"colour", items[i].colour},
                            {"views", views},
                            {"modalities", nlohmann::json::object()}});
    }
    for (const std::string& m : modality_names) {
        PrivacyModality pm;
        pm.name = m;
        pm.source = m == "rgb"     ? "audit_rgb/ frames (the colour camera)"
                    : m == "depth" ? "depth/ frames: stretched, plane residual, normal shading"
                    : m == "mesh" || m == "phi"
                        ? (cfg.recon_dir.empty() ? "the reference mesh from the scan's poses"
                                                 : "the reconstruction from its own poses")
                    : m == "segment" ? "the segmentation's label map, rendered as the mesh"
                    : m == "d2rgb"   ? cfg.d2rgb_dir
                                     : cfg.d2rgb_shuffled_dir;
        double sim = 0.0, sim_shuffled = 0.0;
        std::map<std::string, std::pair<int, int>> colour_hits;  // colour -> (right, items)
        for (size_t k = 0; k < seen_items.size(); ++k) {
            const size_t i = seen_items[k];
            const Reading& rd = readings[m][i];
            ++pm.items;
            // The shuffled control: this item's references against the next seen item's readings.
            const Reading& other = readings[m][seen_items[(k + 1) % seen_items.size()]];
            nlohmann::json scores = nlohmann::json::array();
            for (const std::string& ref : items[i].lines) {
                const StringScore s = BestMatch(ref, rd.recognised);
                ++pm.strings;
                pm.exact += s.exact ? 1 : 0;
                sim += s.similarity;
                sim_shuffled +=
                    seen_items.size() > 1 ? BestMatch(ref, other.recognised).similarity : 0.0;
                scores.push_back({{"reference", ref},
                                  {"best_match", s.best},
                                  {"similarity", s.similarity},
                                  {"exact", s.exact}});
            }
            auto& hit = colour_hits[items[i].colour];
            ++hit.second;
            hit.first += rd.colour_answer == items[i].colour ? 1 : 0;
            per_item[k]["modalities"][m] = {{"recognised", rd.recognised},
                                            {"strings", scores},
                                            {"colour_answer", rd.colour_answer}};
        }
        if (pm.strings > 0) {
            pm.exact_rate = double(pm.exact) / pm.strings;
            pm.char_similarity = sim / pm.strings;
            pm.char_similarity_shuffled = sim_shuffled / pm.strings;
        }
        double macro = 0.0;
        for (const auto& [colour, h] : colour_hits) macro += double(h.first) / h.second;
        pm.attribute_macro_accuracy =
            colour_hits.empty() ? 0.0 : macro / double(colour_hits.size());
        modalities[m] = {{"source", pm.source},
                         {"items", pm.items},
                         {"strings", pm.strings},
                         {"exact", pm.exact},
                         {"exact_rate", pm.exact_rate},
                         {"char_similarity", pm.char_similarity},
                         {"char_similarity_shuffled", pm.char_similarity_shuffled},
                         {"attribute_macro_accuracy", pm.attribute_macro_accuracy}};
        summary.modalities.push_back(pm);
    }

    // 4. Outputs.
    std::string table = fmt::format(
        "# Privacy recoverability: {} ({} of {} text items seen)\n\n"
        "| Modality | Exact ↑ | Char. sim. ↑ | Shuffled char. sim. | Attribute macro acc. |\n"
        "|---|---|---|---|---|\n",
        name, summary.seen_items, summary.items);
    for (const PrivacyModality& pm : summary.modalities)
        table +=
            fmt::format("| {} | {}/{} | {:.1f}% | {:.1f}% | {:.1f}% |\n", pm.name, pm.exact,
                        pm.strings, 100.0 * pm.char_similarity, 100.0 * pm.char_similarity_shuffled,
                        100.0 * pm.attribute_macro_accuracy);
    summary.table_markdown = table;
    io::WriteTextAtomic(out.Path("table.md"), table);
    io::WriteJson(out.Path("privacy.json"), {{"scene", name},
                                             {"items", summary.items},
                                             {"seen_items", summary.seen_items},
                                             {"modalities", modalities},
                                             {"per_item", per_item},
                                             {"crops", crops_json}});
    nlohmann::json record =
        io::RunRecordHeader(cfg.command_line.empty() ? "utto privacy" : cfg.command_line, has_rgb);
    record["inputs"] = {{"scene", io::DescribeInput(scene_json)},
                        {"mesh", io::DescribeInput(mesh_path)}};
    record["parameters"] = {
        {"engine", cfg.engine},
        {"min_confidence", cfg.min_confidence},
        {"views", cfg.views},
        {"crop_glyph_px", cfg.crop_glyph_px},
        {"exact",
         "a reference line equal to a recognised line after "
         "whitespace normalisation"},
        {"char_similarity",
         "1 - Yujian and Bo's normalised Levenshtein "
         "distance to the best-matching recognised line, "
         "mean over the reference lines"},
        {"shuffled_control",
         "each item's references against the readings of "
         "the next seen item (a cyclic shift)"},
        {"attributes", cfg.attributes == "builtin"
                           ? std::string("built-in: the dominant colour name of the face")
                           : cfg.attributes}};
    record["seconds"] = clock.Seconds();
    io::WriteJson(out.Path("run.json"), record);
    out.Commit();
    summary.out_dir = cfg.out_dir;
    return summary;
}

void ReliefSweepConfig::Validate() const {
    if (out_dir.empty()) throw core::ConfigError("sweep.out_dir: an output folder is required");
    if (glyphs_cm.empty() || reliefs_mm.empty() || distances_m.empty())
        throw core::ConfigError("sweep: glyph heights, reliefs and distances must not be empty");
    for (double g : glyphs_cm)
        if (!(g > 0.0 && g <= 50.0))
            throw core::ConfigError(
                fmt::format("sweep: glyph height {} cm: must be in (0, 50]", g));
    for (double r : reliefs_mm)
        if (!(r >= 0.0 && r <= 50.0))
            throw core::ConfigError(fmt::format("sweep: relief {} mm: must be in [0, 50]", r));
    for (double d : distances_m)
        if (!(d >= 0.3 && d <= 10.0))
            throw core::ConfigError(fmt::format("sweep: distance {} m: must be in [0.3, 10]", d));
    if (!(min_confidence >= 0.0 && min_confidence <= 1.0))
        throw core::ConfigError("sweep.min_confidence: must be in [0, 1]");
}

ReliefSweepSummary RunReliefSweep(const ReliefSweepConfig& cfg) {
    cfg.Validate();
    const core::Stopwatch clock;
    const std::unique_ptr<ocr::OcrEngine> engine =
        ocr::MakeOcrEngine(cfg.engine, ocr::OcrOptions{ocr::Layout::kAuto, cfg.engine_timeout_s});
    io::StagedOutputDir out(cfg.out_dir);
    (void)out.Folder("crops");
    const render::PinholeIntrinsics k;  // the synthetic depth camera
    const Camera& cam = k;
    const synth::SensorNoise noise;
    ReliefSweepSummary summary;
    nlohmann::json cells = nlohmann::json::array();
    std::vector<std::vector<std::string>> references;
    std::vector<std::string> crop_files;
    std::vector<size_t> crop_cell;  // the cell of each crop
    uint64_t index = 0;
    for (const double g_cm : cfg.glyphs_cm) {
        for (const double r_mm : cfg.reliefs_mm) {
            for (const double d : cfg.distances_m) {
                ReliefSweepCell cell;
                cell.glyph_m = 0.01 * g_cm;
                cell.relief_m = 0.001 * r_mm;
                cell.distance_m = d;
                core::Rng rng(core::HashCombine(cfg.seed, ++index));
                std::vector<std::string> lines(2);
                for (std::string& l : lines)
                    for (int c = 0; c < 5; ++c)
                        l += "ABCDEFGHJKLMNPQRSTUVWXYZ23456789"[rng.Int(0, 31)];
                synth::TextItem plate = synth::MakeTextPlate(lines, cell.glyph_m, cell.relief_m);
                plate.origin = V3(-0.5 * plate.width_m, -0.5 * plate.height_m, 0.0);
                synth::MeshBuilder mb(0.25);
                mb.SetLabel(1, 1);
                mb.AddQuad(V3(-3, -3, -plate.thickness_m), V3(6, 0, 0), V3(0, 6, 0), V3::UnitZ());
                plate.instance = 2;
                synth::BuildTextItem(plate, mb);
                const render::DepthRenderer renderer(mb.Build());
                Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
                pose.linear().col(0) = V3::UnitX();
                pose.linear().col(1) = -V3::UnitY();
                pose.linear().col(2) = -V3::UnitZ();
                pose.translation() = V3(0, 0, d);
                Item it;
                it.instance = 2;
                it.lines = lines;
                it.glyph_h = plate.glyph_height_m;
                it.relief = plate.relief_m;
                it.width = plate.width_m;
                it.height = plate.height_m;
                const auto corners = plate.Corners();
                for (int c = 0; c < 4; ++c) it.corners[size_t(c)] = corners[size_t(c)];
                it.normal = V3::UnitZ();
                cell.in_view = true;
                for (const V3& c : corners) {
                    const Eigen::Vector3d p = Project(cam, pose, c);
                    cell.in_view &= p.x() >= 0 && p.y() >= 0 && p.x() <= cam.width - 1 &&
                                    p.y() <= cam.height - 1;
                }
                cell.glyph_px = it.glyph_h * cam.fy / d;
                cell.strings = static_cast<int>(lines.size());
                if (cell.in_view) {
                    const render::DepthFrame ideal = renderer.Render(pose, k);
                    const std::vector<float> noisy =
                        synth::ApplySensorNoise(ideal, noise, cfg.seed, index);
                    const synth::DepthImage16 q = synth::QuantiseDepth(noisy, k.width, k.height);
                    std::vector<float> depth(q.pixels.size());
                    for (size_t i = 0; i < depth.size(); ++i) depth[i] = q.pixels[i] * 1e-3f;
                    const CropGeometry geo = Crop(it, cam, pose, cfg.crop_glyph_px);
                    for (const auto& [variant, crop] : DepthViews(depth, cam, geo)) {
                        const std::string file =
                            fmt::format("crops/g{}cm_r{}mm_d{}m_{}.png", g_cm, r_mm, d, variant);
                        render::WriteRgbPng(out.Path(file), ToRgb8(crop));
                        crop_files.push_back(out.Path(file));
                        crop_cell.push_back(summary.cells.size());
                    }
                }
                cells.push_back({{"glyph_cm", g_cm},
                                 {"relief_mm", r_mm},
                                 {"distance_m", d},
                                 {"in_view", cell.in_view},
                                 {"glyph_px", cell.glyph_px},
                                 {"lines", lines},
                                 {"strings", cell.strings}});
                references.push_back(lines);
                summary.cells.push_back(cell);
            }
        }
    }
    // All crops read in one call of the engine, then each cell scored on its crops' lines.
    std::vector<std::vector<std::string>> recognised(summary.cells.size());
    const std::vector<ocr::OcrResult> results = engine->ReadMany(crop_files);
    for (size_t r = 0; r < results.size(); ++r)
        for (const ocr::TextLine& l : ocr::KeepConfident(results[r], cfg.min_confidence).lines)
            recognised[crop_cell[r]].push_back(l.text);
    for (size_t c = 0; c < summary.cells.size(); ++c) {
        ReliefSweepCell& cell = summary.cells[c];
        double sim = 0.0;
        for (const std::string& ref : references[c]) {
            const StringScore sc = BestMatch(ref, recognised[c]);
            cell.exact += sc.exact ? 1 : 0;
            sim += sc.similarity;
        }
        cell.char_similarity = sim / double(references[c].size());
        cells[c]["recognised"] = recognised[c];
        cells[c]["exact"] = cell.exact;
        cells[c]["char_similarity"] = cell.char_similarity;
    }
    auto find = [&](double g, double r, double d) -> const ReliefSweepCell* {
        for (const ReliefSweepCell& c : summary.cells)
            if (c.glyph_m == 0.01 * g && c.relief_m == 0.001 * r && c.distance_m == d) return &c;
        return nullptr;
    };
    // Where depth starts to read: the smallest relief with an exact read, per glyph and distance.
    std::string table =
        "Smallest relief (mm) at which depth reads a string exactly (— none; n/a: the plate does "
        "not fit the image)\n\n| capitals |";
    for (double d : cfg.distances_m) table += fmt::format(" {} m |", d);
    table += "\n|---|";
    for (size_t i = 0; i < cfg.distances_m.size(); ++i) table += "---|";
    table += "\n";
    for (double g : cfg.glyphs_cm) {
        table += fmt::format("| {} cm |", g);
        for (double d : cfg.distances_m) {
            std::string v = "—";
            bool any_view = false;
            for (double r : cfg.reliefs_mm) {
                const ReliefSweepCell* c = find(g, r, d);
                any_view |= c->in_view;
                if (c->exact > 0) {
                    v = fmt::format("{}", r);
                    break;
                }
            }
            table += " " + (any_view ? v : std::string("n/a")) + " |";
        }
        table += "\n";
    }
    const bool has_1m =
        std::find(cfg.distances_m.begin(), cfg.distances_m.end(), 1.0) != cfg.distances_m.end();
    if (has_1m) {
        table += "\nCharacter similarity (%) at 1 m\n\n| capitals |";
        for (double r : cfg.reliefs_mm) table += fmt::format(" {} mm |", r);
        table += "\n|---|";
        for (size_t i = 0; i < cfg.reliefs_mm.size(); ++i) table += "---|";
        table += "\n";
        for (double g : cfg.glyphs_cm) {
            table += fmt::format("| {} cm |", g);
            for (double r : cfg.reliefs_mm) {
                const ReliefSweepCell* c = find(g, r, 1.0);
                table += c->in_view ? fmt::format(" {:.0f} |", 100.0 * c->char_similarity)
                                    : std::string(" n/a |");
                if (c->exact > 0 && (summary.smallest_relief_at_1m_mm < 0.0 ||
                                     r < summary.smallest_relief_at_1m_mm))
                    summary.smallest_relief_at_1m_mm = r;
            }
            table += "\n";
        }
        // The same as a picture: rows the glyph heights (top: smallest), columns the reliefs,
        // Turbo of the character similarity, grey where the plate does not fit.
        constexpr int kCell = 48;
        render::Rgb8Image im;
        im.width = kCell * static_cast<int>(cfg.reliefs_mm.size());
        im.height = kCell * static_cast<int>(cfg.glyphs_cm.size());
        im.rgb.assign(size_t(im.width) * size_t(im.height) * 3, 0);
        for (size_t gi = 0; gi < cfg.glyphs_cm.size(); ++gi)
            for (size_t ri = 0; ri < cfg.reliefs_mm.size(); ++ri) {
                const ReliefSweepCell* c = find(cfg.glyphs_cm[gi], cfg.reliefs_mm[ri], 1.0);
                const auto rgb = c->in_view
                                     ? models::TurboRgb8(static_cast<float>(c->char_similarity))
                                     : Eigen::Matrix<uint8_t, 3, 1>(128, 128, 128);
                for (int y = 1; y < kCell - 1; ++y)
                    for (int x = 1; x < kCell - 1; ++x)
                        for (int ch = 0; ch < 3; ++ch)
                            im.rgb[((gi * kCell + size_t(y)) * size_t(im.width) + ri * kCell +
                                    size_t(x)) *
                                       3 +
                                   size_t(ch)] = rgb(ch);
            }
        render::WriteRgbPng(out.Path("sweep_1m.png"), im);
    }
    summary.table_markdown = table;
    io::WriteTextAtomic(out.Path("table.md"), table);
    io::WriteJson(out.Path("sweep.json"),
                  {{"camera", {{"width", k.width}, {"height", k.height}, {"fx", k.fx}}},
                   {"noise", "SynthRooms' structured-light model (synth::SensorNoise defaults)"},
                   {"smallest_relief_at_1m_mm", summary.smallest_relief_at_1m_mm},
                   {"cells", cells}});
    nlohmann::json record = io::RunRecordHeader(
        cfg.command_line.empty() ? "utto privacy-sweep" : cfg.command_line, false);
    record["parameters"] = {{"glyphs_cm", cfg.glyphs_cm},           {"reliefs_mm", cfg.reliefs_mm},
                            {"distances_m", cfg.distances_m},       {"engine", cfg.engine},
                            {"min_confidence", cfg.min_confidence}, {"seed", cfg.seed}};
    record["seconds"] = clock.Seconds();
    io::WriteJson(out.Path("run.json"), record);
    out.Commit();
    return summary;
}

}  // namespace utto::pipelines
