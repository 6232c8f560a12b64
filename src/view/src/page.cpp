#include "utto/view/page.hpp"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "page_assets.hpp"
#include "utto/core/error.hpp"
#include "utto/io/atomic_file.hpp"
#include "utto/models/colormap.hpp"
#include "utto/pipelines/results_index.hpp"
#include "utto/pipelines/split_results.hpp"
#include "utto/view/base64.hpp"
#include "utto/view/decimate.hpp"

namespace utto::view {
namespace {

using nlohmann::json;

/// Replaces the one occurrence of `marker` in `text`.
void Fill(std::string& text, const std::string& marker, const std::string& value) {
    const size_t at = text.find(marker);
    if (at == std::string::npos) throw core::Error("page template: marker " + marker + " missing");
    text.replace(at, marker.size(), value);
}

std::string DataUrl(std::string_view js) {
    std::string url = "data:text/javascript;base64,";
    AppendBase64(js.data(), js.size(), url);
    return url;
}

/// Binary arrays as <script type="application/octet-stream"> blocks plus their descriptions.
class ArrayWriter {
  public:
    template <typename T>
    void Add(const std::string& name, const std::string& type, const std::vector<T>& values) {
        if (values.empty()) return;
        meta_[name] = {{"type", type}, {"length", values.size()}};
        html_ += "<script type=\"application/octet-stream\" id=\"array-" + name + "\">";
        AppendBase64(values.data(), values.size() * sizeof(T), html_);
        html_ += "</script>\n";
    }
    /// Class indices (-1 = none) stored as index + 1 in 8 or 16 bits.
    void AddClasses(const std::string& name, const std::vector<int16_t>& field, int classes) {
        if (classes < 255) {
            Add(name, "u8", Shifted<uint8_t>(field));
        } else {
            Add(name, "u16", Shifted<uint16_t>(field));
        }
    }
    /// Values in [0, 1] stored as round(255 x).
    void AddUnit(const std::string& name, const std::vector<float>& field) {
        std::vector<uint8_t> q(field.size());
        for (size_t i = 0; i < field.size(); ++i)
            q[i] = static_cast<uint8_t>(std::lround(std::clamp(field[i], 0.0f, 1.0f) * 255.0f));
        Add(name, "unit8", q);
    }
    [[nodiscard]] const json& meta() const { return meta_; }
    [[nodiscard]] const std::string& html() const { return html_; }

  private:
    template <typename T>
    static std::vector<T> Shifted(const std::vector<int16_t>& field) {
        std::vector<T> out(field.size());
        for (size_t i = 0; i < field.size(); ++i) out[i] = static_cast<T>(field[i] + 1);
        return out;
    }
    json meta_ = json::object();
    std::string html_;
};

/// Area-weighted vertex normals of the page mesh as normalized int8 triples (empty without faces).
std::vector<int8_t> PackedNormals(const core::Points3f& p, const core::Faces3i& faces) {
    if (faces.rows() == 0) return {};
    core::Points3f sum = core::Points3f::Zero(p.rows(), 3);
    for (Eigen::Index f = 0; f < faces.rows(); ++f) {
        const Eigen::RowVector3f a = p.row(faces(f, 0)), b = p.row(faces(f, 1)),
                                 c = p.row(faces(f, 2));
        const Eigen::RowVector3f n = (b - a).cross(c - a);  // twice the area, along the normal
        for (int k = 0; k < 3; ++k) sum.row(faces(f, k)) += n;
    }
    std::vector<int8_t> out(static_cast<size_t>(p.rows()) * 3, 0);
    for (Eigen::Index v = 0; v < p.rows(); ++v) {
        const float len = sum.row(v).norm();
        if (len <= 0.0f) continue;
        for (int k = 0; k < 3; ++k)
            out[static_cast<size_t>(v) * 3 + static_cast<size_t>(k)] =
                static_cast<int8_t>(std::lround(127.0f * sum(v, k) / len));
    }
    return out;
}

json GoalsJson(const std::vector<GroundingQuery>& goals) {
    json out = json::array();
    for (const auto& q : goals) {
        json cs = json::array();
        for (const auto& c : q.candidates) {
            cs.push_back({{"rank", c.rank},
                          {"component", c.component},
                          {"area", c.area},
                          {"x", c.x},
                          {"y", c.y},
                          {"z", c.z},
                          {"yaw", c.yaw},
                          {"reachable", c.reachable},
                          {"path_length", c.path_length}});
        }
        out.push_back({{"query", q.query},
                       {"class", q.class_name},
                       {"cosine", q.cosine},
                       {"no_match", q.no_match},
                       {"candidates", cs}});
    }
    return out;
}

}  // namespace

void ViewConfig::Validate() const {
    if (runs.empty()) throw core::ConfigError("RUN_DIR: give at least one run folder");
    if (out.empty()) throw core::ConfigError("--out: empty path");
    if (max_vertices < 1000)
        throw core::ConfigError("--max-vertices = " + std::to_string(max_vertices) +
                                ": must be >= 1000");
}

std::string ViewSummary::BriefReport() const {
    std::string s = page_vertices == source_vertices
                        ? fmt::format("{} vertices", page_vertices)
                        : fmt::format("{} of {} vertices (cell {:.3f} m)", page_vertices,
                                      source_vertices, cell);
    std::string list;
    for (const auto& c : colourings) list += (list.empty() ? "" : "/") + c;
    s += ", colourings " + list;
    if (goals > 0) s += fmt::format(", {} goals", goals);
    if (trajectory_poses > 0) s += fmt::format(", {} poses", trajectory_poses);
    return s + fmt::format(", {:.1f} MB", static_cast<double>(bytes) / 1e6);
}

bool PageLibraryAvailable() { return !ThreeModule().empty() && !OrbitControlsModule().empty(); }

std::vector<std::string> Colourings(const ViewScene& s) {
    std::vector<std::string> out;
    if (!s.label.empty()) out.emplace_back("label");
    if (!s.confidence.empty()) out.emplace_back("confidence");
    if (!s.uncertainty.empty()) out.emplace_back("uncertainty");
    if (!s.ground_truth.empty()) out.emplace_back("ground_truth");
    if (!s.ground_truth.empty() && !s.label.empty()) out.emplace_back("correct");
    if (!s.backbone.empty()) out.emplace_back("backbone");
    out.emplace_back("height");
    return out;
}

std::string RenderPage(const ViewScene& s, int64_t source_vertices) {
    if (!PageLibraryAvailable()) {
        throw core::ConfigError(
            "utto view: three.js was not embedded in this build; run scripts/install-deps.sh "
            "(npm ci --prefix web) and configure the build again");
    }
    const int classes = static_cast<int>(s.classes.size());
    ArrayWriter arrays;
    arrays.Add("positions", "f32",
               std::vector<float>(s.positions.data(), s.positions.data() + s.positions.size()));
    std::vector<uint32_t> faces(static_cast<size_t>(s.faces.size()));
    for (size_t i = 0; i < faces.size(); ++i) faces[i] = static_cast<uint32_t>(s.faces.data()[i]);
    arrays.Add("faces", "u32", faces);
    arrays.Add("normals", "i8", PackedNormals(s.positions, s.faces));
    arrays.AddClasses("label", s.label, classes);
    arrays.AddClasses("ground_truth", s.ground_truth, classes);
    arrays.AddClasses("backbone", s.backbone, classes);
    arrays.AddClasses("top_class", s.top_class, classes);
    arrays.AddUnit("top_prob", s.top_prob);
    arrays.AddUnit("confidence", s.confidence);
    arrays.AddUnit("uncertainty", s.uncertainty);

    json meta;
    meta["title"] = s.title;
    meta["label_set"] = s.label_set;
    meta["classes"] = json::array();
    for (const auto& c : s.classes)
        meta["classes"].push_back({{"name", c.name}, {"id", c.id}, {"color", c.color}});
    meta["source_vertices"] = source_vertices;
    meta["vertices"] = s.NumVertices();
    meta["faces"] = s.faces.rows();
    meta["colourings"] = Colourings(s);
    meta["notes"] = s.notes;
    meta["sources"] = s.sources;
    meta["goals"] = GoalsJson(s.goals);
    json traj = json::array();
    for (const auto& p : s.trajectory) traj.push_back({p.x(), p.y(), p.z()});
    meta["trajectory"] = traj;
    json turbo = json::array();
    for (int i = 0; i < 256; ++i) {
        const auto c = models::TurboRgb8(static_cast<float>(i) / 255.0f);
        turbo.push_back({c(0), c(1), c(2)});
    }
    meta["turbo"] = turbo;
    meta["arrays"] = arrays.meta();
    meta["three_version"] = ThreeVersion();
    std::string meta_text = meta.dump();
    for (size_t at = meta_text.find("</"); at != std::string::npos;
         at = meta_text.find("</", at + 2))
        meta_text.replace(at, 2, "<\\/");

    const json importmap = {{"imports",
                             {{"three", DataUrl(ThreeModule())},
                              {"three/OrbitControls", DataUrl(OrbitControlsModule())}}}};
    std::string page(PageTemplate());
    Fill(page, "<!--UTTO:IMPORTMAP-->",
         "<script type=\"importmap\">" + importmap.dump() + "</script>");
    Fill(page, "<!--UTTO:META-->",
         "<script type=\"application/json\" id=\"meta\">" + meta_text + "</script>");
    Fill(page, "<!--UTTO:ARRAYS-->", arrays.html());
    Fill(page, "<!--UTTO:SCRIPT-->",
         "<script type=\"module\">\n" + std::string(PageScript()) + "</script>");
    return page;
}

ViewSummary WriteViewPage(const ViewConfig& config) {
    config.Validate();
    if (!PageLibraryAvailable())
        RenderPage({}, 0);  // throws the install hint before reading anything
    const ViewScene full = LoadViewScene(config.runs, {config.ground_truth});
    const Decimation d = DecimateForPage(full.positions, full.faces, config.max_vertices);
    const ViewScene page_scene = d.cell > 0 ? SubsetVertices(full, d.kept, d.faces) : full;
    const std::string html = RenderPage(page_scene, full.NumVertices());
    io::WriteTextAtomic(config.out, html);
    ViewSummary summary;
    summary.source_vertices = full.NumVertices();
    summary.page_vertices = page_scene.NumVertices();
    summary.page_faces = page_scene.faces.rows();
    summary.cell = d.cell;
    summary.colourings = Colourings(page_scene);
    for (const int c :
         ClassesPresent(page_scene.label, static_cast<int>(page_scene.classes.size())))
        summary.present.push_back(page_scene.classes[static_cast<size_t>(c)].name);
    for (const auto& q : page_scene.goals) summary.goals += static_cast<int>(q.candidates.size());
    summary.trajectory_poses = static_cast<int>(page_scene.trajectory.size());
    summary.bytes = html.size();
    return summary;
}

int WriteRunPages(const std::string& results_dir, int64_t max_vertices) {
    namespace fs = std::filesystem;
    int written = 0;
    if (!fs::is_directory(results_dir))
        throw core::FileError(results_dir, "folder", "not a folder of `utto run` results");
    for (const auto& method : fs::directory_iterator(results_dir)) {
        if (!method.is_directory() || method.path().filename().string().find_first_of("_.") == 0)
            continue;
        for (const auto& set : fs::directory_iterator(method.path())) {
            if (!set.is_directory()) continue;
            for (const auto& job : fs::directory_iterator(set.path())) {
                const fs::path& dir = job.path();
                if (!fs::is_regular_file(dir / pipelines::kDoneMarker) ||
                    !fs::is_regular_file(dir / "labels.ply") ||
                    fs::exists(dir / pipelines::kScenePageName))
                    continue;
                ViewConfig cfg;
                cfg.runs = {dir.string()};
                cfg.out = (dir / pipelines::kScenePageName).string();
                cfg.max_vertices = max_vertices;
                WriteViewPage(cfg);
                ++written;
            }
        }
    }
    return written;
}

}  // namespace utto::view
