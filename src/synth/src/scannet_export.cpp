#include "utto/synth/scannet_export.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "utto/core/error.hpp"
#include "utto/synth/labels.hpp"

namespace utto::synth {
namespace {

Eigen::Matrix4d ReadMatrix4(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw core::FileError(path, "file", "cannot be opened");
    Eigen::Matrix4d m;
    for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 4; ++c) {
            if (!(in >> m(r, c)) || !std::isfinite(m(r, c))) {
                throw core::FileError(path, "row " + std::to_string(r + 1),
                                      "expected four finite numbers per row, four rows");
            }
        }
    }
    return m;
}

double Round6(double v) { return std::round(v * 1e6) / 1e6; }

}  // namespace

std::string SceneName(uint64_t seed) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "synth_%06llu", static_cast<unsigned long long>(seed));
    return buf;
}

std::string FormatPose(const Eigen::Isometry3d& camera_to_world) {
    const Eigen::Matrix4d m = camera_to_world.matrix();
    std::string out;
    char buf[64];
    for (int r = 0; r < 4; ++r) {
        for (int c = 0; c < 4; ++c) {
            const double v = m(r, c) == 0.0 ? 0.0 : m(r, c);  // no "-0"
            std::snprintf(buf, sizeof buf, c < 3 ? "%.9f " : "%.9f\n", v);
            out += buf;
        }
    }
    return out;
}

std::string FormatIntrinsic(const render::PinholeIntrinsics& k) {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "%.6f 0.000000 %.6f 0.000000\n0.000000 %.6f %.6f 0.000000\n0.000000 0.000000 "
                  "1.000000 0.000000\n"
                  "0.000000 0.000000 0.000000 1.000000\n",
                  k.fx, k.cx, k.fy, k.cy);
    return buf;
}

Eigen::Isometry3d ReadPoseText(const std::string& path) {
    const Eigen::Matrix4d m = ReadMatrix4(path);
    const Eigen::Matrix3d R = m.topLeftCorner<3, 3>();
    if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-4 ||
        std::abs(R.determinant() - 1.0) > 1e-4 ||
        (m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).norm() > 1e-9) {
        throw core::FileError(path, "pose", "not a rigid camera-to-world transform");
    }
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    pose.linear() = R;
    pose.translation() = m.topRightCorner<3, 1>();
    return pose;
}

render::PinholeIntrinsics ReadIntrinsicText(const std::string& path, int width, int height) {
    const Eigen::Matrix4d m = ReadMatrix4(path);
    render::PinholeIntrinsics k;
    k.width = width;
    k.height = height;
    k.fx = m(0, 0);
    k.fy = m(1, 1);
    k.cx = m(0, 2);
    k.cy = m(1, 2);
    if (!(k.fx > 0.0 && k.fy > 0.0))
        throw core::FileError(path, "fx/fy", "focal lengths must be positive");
    return k;
}

nlohmann::json SceneDescription(const Room& room, const Trajectory& traj,
                                const render::PinholeIntrinsics& k, const SensorNoise& noise) {
    nlohmann::json objects = nlohmann::json::array();
    for (const RoomObject& o : room.objects) {
        objects.push_back(
            {{"instance", o.instance},
             {"label", o.label},
             {"category", o.category},
             {"structural", o.structural},
             {"material", std::string(MaterialName(o.material))},
             {"center", {Round6(o.center.x()), Round6(o.center.y()), Round6(o.center.z())}},
             {"size", {Round6(o.size.x()), Round6(o.size.y()), Round6(o.size.z())}},
             {"yaw", Round6(o.yaw)}});
    }
    nlohmann::json outline = nlohmann::json::array();
    for (const auto& p : room.outline) outline.push_back({Round6(p.x()), Round6(p.y())});
    nlohmann::json times = nlohmann::json::array();
    for (double t : traj.timestamps) times.push_back(Round6(t));
    auto point = [](const Eigen::Vector3d& p) {
        return nlohmann::json::array({Round6(p.x()), Round6(p.y()), Round6(p.z())});
    };
    nlohmann::json text = nlohmann::json::array();
    for (const TextItem& t : room.text_items) {
        nlohmann::json corners = nlohmann::json::array();
        for (const Eigen::Vector3d& c : t.Corners()) corners.push_back(point(c));
        text.push_back({{"instance", t.instance},
                        {"kind", std::string(TextItemKindName(t.kind))},
                        {"label", t.label},
                        {"lines", t.lines},
                        {"text",
                         [&] {
                             std::string all;
                             for (const std::string& l : t.lines)
                                 all += (all.empty() ? "" : "\n") + l;
                             return all;
                         }()},
                        {"glyph_height_m", Round6(t.glyph_height_m)},
                        {"relief_m", Round6(t.relief_m)},
                        {"size_m", {Round6(t.width_m), Round6(t.height_m)}},
                        {"thickness_m", Round6(t.thickness_m)},
                        {"corners", corners},
                        {"normal", point(t.normal)},
                        {"colour", t.colour},
                        {"face_rgb", t.face_rgb},
                        {"ink_rgb", t.ink_rgb}});
    }
    nlohmann::json doc = {
        {"format", "utto-synth-scene/1"},
        {"scene", SceneName(room.seed)},
        {"seed", room.seed},
        {"room",
         {{"generator", room.generator},
          {"type", std::string(RoomTypeName(room.type))},
          {"l_shaped", room.l_shaped},
          {"height_m", Round6(room.height)},
          {"has_ceiling", room.has_ceiling},
          {"outline", outline},
          {"layout_attempts", room.attempts},
          {"vertices", room.mesh.NumVertices()},
          {"triangles", static_cast<int64_t>(room.mesh.faces.rows())}}},
        {"labels",
         {{"set", "nyu40"}, {"mesh_property", "label"}, {"instance_property", "instance"}}},
        {"objects", objects},
        {"camera",
         {{"model", "pinhole"},
          {"width", k.width},
          {"height", k.height},
          {"fx", k.fx},
          {"fy", k.fy},
          {"cx", k.cx},
          {"cy", k.cy},
          {"depth_scale", 1000.0},
          {"depth_kind", "z"},
          {"pose", "camera_to_world, OpenCV axes (x right, y down, z forward), world Z up"}}},
        {"noise",
         {{"enabled", noise.enabled},
          {"model", "structured_light"},
          {"keyed_by", "scene seed, frame index, pixel"},
          {"min_depth_m", noise.min_depth_m},
          {"max_depth_m", noise.max_depth_m},
          {"axial_a_m", noise.axial_a_m},
          {"axial_b_per_m", noise.axial_b_per_m},
          {"axial_c_m", noise.axial_c_m},
          {"axial_angle_m", noise.axial_angle_m},
          {"lateral_sigma_px", noise.lateral_sigma_px},
          {"baseline_m", noise.baseline_m},
          {"focal_px", noise.focal_px},
          {"disparity_step_px", noise.disparity_step_px},
          {"grazing_start_deg", noise.grazing_start_deg},
          {"grazing_end_deg", noise.grazing_end_deg},
          {"edge_jump_rel", noise.edge_jump_rel},
          {"edge_dropout", noise.edge_dropout},
          {"dropout", noise.dropout},
          {"dark_min_cos", noise.dark_min_cos},
          {"dark_dropout", noise.dark_dropout},
          {"specular_min_cos", noise.specular_min_cos}}},
        {"trajectory",
         {{"frames", traj.poses.size()},
          {"frame_skip", traj.frame_skip},
          {"path_length_m", Round6(traj.path_length_m)},
          {"walked_length_m", Round6(traj.walked_length_m)},
          {"closed_walk", traj.Closed()},
          {"rounds", traj.rounds},
          {"view_knot_frames", traj.view_knot_frames},
          {"timestamps_s", times}}},
    };
    if (!text.empty()) {
        doc["text_items"] = text;
        doc["text_corners"] = "bottom-left, bottom-right, top-right, top-left of the printed face";
    }
    return doc;
}

}  // namespace utto::synth
