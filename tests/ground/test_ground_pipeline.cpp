// `utto ground` and `utto eval-ground` on SynthRooms reference meshes of validation seeds: every
// object class present gets a candidate, the hit rate is at least 95%, every goal keeps the robot
// radius from all geometry between floor + 0.1 m and 1.5 m (brute force over the mesh's vertices
// and over points on its triangles), the occupancy grid reads back in ROS map_server's convention
// with the goal cells free, and goals on a map in another frame score the same through the
// reconstruction's alignment. Queries, bad input and exit codes through the CLI.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "../common/temp_dir.hpp"
#include "utto/core/error.hpp"
#include "utto/eval/label_set.hpp"
#include "utto/io/ply.hpp"
#include "utto/io/provenance.hpp"
#include "utto/pipelines/eval_ground.hpp"
#include "utto/pipelines/ground.hpp"
#include "utto/synth/room.hpp"

namespace utto::pipelines {
namespace {

namespace fs = std::filesystem;
using utto::testing::TempDir;

/// The reference mesh of a validation room, as `utto synth` writes SCENE_gt.ply.
std::string WriteRoom(uint64_t seed, const TempDir& dir) {
    synth::RoomOptions ro;
    ro.seed = seed;
    const synth::Room room = synth::GenerateRoom(ro);
    const std::string path = dir.File("synth_" + std::to_string(seed) + "_gt.ply");
    io::WritePly(path, room.mesh);
    return path;
}

/// ScanNet20 object classes (not wall or floor) with a vertex in the mesh.
std::vector<std::string> PresentObjectClasses(const std::string& gt) {
    const core::Scene s = io::ReadPly(gt);
    const std::set<double> ids(s.scalars.at("label").begin(), s.scalars.at("label").end());
    const eval::LabelSet set = eval::BuiltinLabelSet("scannet20");
    std::vector<std::string> names;
    for (size_t c = 0; c < set.ids.size(); ++c) {
        if (set.names[c] == "wall" || set.names[c] == "floor") continue;
        if (ids.count(set.ids[c])) names.push_back(set.names[c]);
    }
    return names;
}

/// Every goal of goals.json, with its query's class.
struct GoalRow {
    std::string cls;
    double x, y, z;
};
std::vector<GoalRow> Goals(const std::string& goals_json) {
    const nlohmann::json doc = io::ReadJson(goals_json);
    std::vector<GoalRow> out;
    for (const auto& q : doc["queries"])
        for (const auto& c : q["candidates"])
            if (!c["goal"].is_null())
                out.push_back({q["class"], c["goal"]["x"], c["goal"]["y"], c["goal"]["z"]});
    return out;
}

int RunUtto(const std::string& args) {
    const int rc =
        std::system((std::string(UTTO_BINARY) + " " + args + " > /dev/null 2>&1").c_str());
    return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

TEST(GroundPipeline, ReferenceMapsOfValidationSeeds) {
    TempDir dir;
    GroundCounts total;
    for (const uint64_t seed : {0, 3, 7}) {
        const std::string gt = WriteRoom(seed, dir);
        const std::vector<std::string> classes = PresentObjectClasses(gt);
        ASSERT_GE(classes.size(), 5u);
        GroundConfig cfg;
        cfg.map = gt;
        cfg.queries = classes;
        cfg.out_dir = dir.File("ground_" + std::to_string(seed));
        const GroundReport rep = RunGround(cfg);
        for (const GroundedQuery& q : rep.queries) {
            ASSERT_TRUE(q.match.matched) << q.query << ": " << q.match.reason;
            EXPECT_EQ(q.class_name, q.query);
            EXPECT_GE(q.grounding.candidates.size(), 1u) << "seed " << seed << ": " << q.query;
        }
        EvalGroundConfig ev;
        ev.goals = {cfg.out_dir + "/goals.json"};
        ev.gt = {gt};
        ev.out = dir.File("metrics_" + std::to_string(seed) + ".json");
        const EvalGroundResult r = RunEvalGround(ev);
        total.Add(r.scores.total);
        for (const std::string& c : classes) EXPECT_GE(r.scores.per_class.at(c).candidates, 1) << c;

        // Brute force: no geometry between floor + 0.1 m and 1.5 m within the robot radius of a
        // goal, over the vertices and over points on the triangles (1 cm lattice; the grid samples
        // triangles at half a cell, so points between samples may come 2.5 cm closer).
        const core::Scene mesh = io::ReadPly(gt);
        const double r0 = cfg.options.robot_radius;
        const double floor_z =
            io::ReadJson(cfg.out_dir + "/goals.json")["map"]["floor_z"].get<double>();
        EXPECT_NEAR(floor_z, 0.0, 0.01);
        const double lo = floor_z + cfg.options.floor_clearance,
                     hi = floor_z + cfg.options.robot_height;
        for (const GoalRow& g : Goals(cfg.out_dir + "/goals.json")) {
            EXPECT_NEAR(g.z, 0.0, 0.02);
            for (Eigen::Index v = 0; v < mesh.positions.rows(); ++v) {
                const double z = mesh.positions(v, 2);
                if (z <= lo || z > hi) continue;
                ASSERT_GT(std::hypot(mesh.positions(v, 0) - g.x, mesh.positions(v, 1) - g.y), r0)
                    << "seed " << seed << " " << g.cls << " goal (" << g.x << ", " << g.y << ")";
            }
            for (Eigen::Index t = 0; t < mesh.faces.rows(); ++t) {
                const Eigen::Vector3d a = mesh.positions.row(mesh.faces(t, 0)).cast<double>();
                const Eigen::Vector3d b = mesh.positions.row(mesh.faces(t, 1)).cast<double>();
                const Eigen::Vector3d c = mesh.positions.row(mesh.faces(t, 2)).cast<double>();
                const Eigen::Vector2d lo2 = a.head<2>().cwiseMin(b.head<2>()).cwiseMin(c.head<2>());
                const Eigen::Vector2d hi2 = a.head<2>().cwiseMax(b.head<2>()).cwiseMax(c.head<2>());
                if (g.x < lo2.x() - r0 || g.x > hi2.x() + r0 || g.y < lo2.y() - r0 ||
                    g.y > hi2.y() + r0)
                    continue;
                const int k = std::max(
                    1, static_cast<int>(std::ceil(
                           std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()}) / 0.01)));
                for (int i = 0; i <= k; ++i) {
                    for (int j = 0; i + j <= k; ++j) {
                        const Eigen::Vector3d p = a + (b - a) * i / k + (c - a) * j / k;
                        if (p.z() <= lo + 0.01 || p.z() > hi - 0.01) continue;
                        ASSERT_GT(std::hypot(p.x() - g.x, p.y() - g.y), r0 - 0.025)
                            << "seed " << seed << " " << g.cls << " goal (" << g.x << ", " << g.y
                            << ")";
                    }
                }
            }
        }
    }
    ASSERT_GT(total.candidates, 0);
    EXPECT_GE(total.HitRate(), 0.95) << total.hits << "/" << total.candidates;
}

/// map.yaml + map.pgm as ROS map_server reads them: pixel (0, 0) is the top-left, the origin is
/// the lower-left pixel's corner; p = (255 - v) / 255 with negate 0; free when p < free_thresh.
TEST(GroundPipeline, OccupancyGridReadsBackInRosConvention) {
    TempDir dir;
    const std::string gt = WriteRoom(3, dir);
    GroundConfig cfg;
    cfg.map = gt;
    cfg.queries = {"chair", "table", "door"};
    cfg.out_dir = dir.File("out");
    RunGround(cfg);
    std::map<std::string, std::string> yaml;
    std::ifstream y(cfg.out_dir + "/map.yaml");
    for (std::string line; std::getline(y, line);) {
        const auto colon = line.find(':');
        if (colon != std::string::npos) yaml[line.substr(0, colon)] = line.substr(colon + 1);
    }
    ASSERT_EQ(yaml.count("image"), 1u);
    EXPECT_EQ(yaml["image"], " map.pgm");
    EXPECT_EQ(std::stoi(yaml["negate"]), 0);
    const double res = std::stod(yaml["resolution"]), occ = std::stod(yaml["occupied_thresh"]),
                 free_t = std::stod(yaml["free_thresh"]);
    EXPECT_DOUBLE_EQ(res, 0.05);
    double ox = 0, oy = 0, oth = 1;
    ASSERT_EQ(std::sscanf(yaml["origin"].c_str(), " [%lf, %lf, %lf]", &ox, &oy, &oth), 3);
    std::ifstream pgm(cfg.out_dir + "/map.pgm", std::ios::binary);
    std::string magic;
    pgm >> magic;
    ASSERT_EQ(magic, "P5");
    pgm >> std::ws;
    while (pgm.peek() == '#') pgm.ignore(1 << 20, '\n');
    int w = 0, h = 0, maxval = 0;
    pgm >> w >> h >> maxval;
    pgm.get();
    ASSERT_EQ(maxval, 255);
    std::vector<unsigned char> px(static_cast<size_t>(w) * h);
    pgm.read(reinterpret_cast<char*>(px.data()), static_cast<std::streamsize>(px.size()));
    ASSERT_TRUE(pgm);
    auto state = [&](double x, double yy) {
        const int col = static_cast<int>(std::floor((x - ox) / res));
        const int row = h - 1 - static_cast<int>(std::floor((yy - oy) / res));
        EXPECT_TRUE(col >= 0 && col < w && row >= 0 && row < h);
        const double p = (255.0 - px[static_cast<size_t>(row) * w + col]) / 255.0;
        return p > occ ? 100 : (p < free_t ? 0 : -1);
    };
    const auto goals = Goals(cfg.out_dir + "/goals.json");
    ASSERT_FALSE(goals.empty());
    for (const GoalRow& g : goals) EXPECT_EQ(state(g.x, g.y), 0) << g.cls;
    // The walls are occupied: a point just inside the first wall vertex row of the room.
    const core::Scene mesh = io::ReadPly(gt);
    int walls_occupied = 0, walls = 0;
    for (Eigen::Index v = 0; v < mesh.positions.rows(); ++v) {
        const double z = mesh.positions(v, 2);
        if (mesh.scalars.at("label")[static_cast<size_t>(v)] != 1 || z < 0.3 || z > 1.2) continue;
        ++walls;
        walls_occupied += state(mesh.positions(v, 0), mesh.positions(v, 1)) == 100 ? 1 : 0;
    }
    EXPECT_EQ(walls_occupied, walls);
    // Unknown outside the room: the corner pixel.
    EXPECT_EQ(px[0], 205);
}

/// The same room moved into another frame (a reconstruction's), with the records `utto
/// reconstruct --gt` and `utto segment` leave beside it: the goals map back and score the same;
/// the default start is the reconstruction's first camera.
TEST(GroundPipeline, GoalsOnAReconstructionFrameMapBack) {
    TempDir dir;
    const std::string gt = WriteRoom(7, dir);
    const std::vector<std::string> classes = PresentObjectClasses(gt);
    GroundConfig cfg;
    cfg.map = gt;
    cfg.queries = classes;
    cfg.out_dir = dir.File("direct");
    RunGround(cfg);
    EvalGroundConfig ev;
    ev.goals = {cfg.out_dir + "/goals.json"};
    ev.gt = {gt};
    ev.out = dir.File("direct.json");
    const GroundScores direct = RunEvalGround(ev).scores;
    const nlohmann::json direct_start = io::ReadJson(cfg.out_dir + "/goals.json")["start"];

    // The reconstruction's frame: a yaw of 30 degrees and a shift (gravity frames share Z up).
    Eigen::Isometry3d world_from_recon = Eigen::Isometry3d::Identity();
    world_from_recon.rotate(Eigen::AngleAxisd(M_PI / 6, Eigen::Vector3d::UnitZ()));
    world_from_recon.pretranslate(Eigen::Vector3d(1.0, -0.5, 0.0));
    core::Scene m = io::ReadPly(gt);
    const Eigen::Isometry3f inv = world_from_recon.inverse().cast<float>();
    for (Eigen::Index v = 0; v < m.positions.rows(); ++v)
        m.positions.row(v) = (inv * Eigen::Vector3f(m.positions.row(v))).transpose();
    fs::create_directories(dir.path() / "recon");
    fs::create_directories(dir.path() / "seg");
    core::Scene geometry = m;
    geometry.scalars.clear();
    io::WritePly(dir.File("recon/mesh.ply"), geometry);
    io::WritePly(dir.File("seg/labels.ply"), m);
    const Eigen::Vector3d cam =
        world_from_recon.inverse() * Eigen::Vector3d(direct_start["x"], direct_start["y"], 1.4);
    std::ofstream(dir.File("recon/trajectory.txt"))
        << "0.0 " << cam.x() << " " << cam.y() << " " << cam.z() << " 0 0 0 1\n";
    nlohmann::json recon = {
        {"tool", "utto"},
        {"tracking", {{"frames", nlohmann::json::array()}}},
        {"mesh", {{"vertices", m.NumVertices()}}},
        {"ground_truth",
         {{"alignment_matrix", io::MatrixToJson(world_from_recon.matrix())},
          {"mesh_alignment_matrix", io::MatrixToJson(world_from_recon.matrix())}}}};
    io::WriteJson(dir.File("recon/run.json"), recon);
    io::WriteJson(
        dir.File("seg/run.json"),
        {{"tool", "utto"}, {"inputs", {{"scene", {{"path", dir.File("recon/mesh.ply")}}}}}});

    GroundConfig moved = cfg;
    moved.map = dir.File("seg/labels.ply");
    moved.start.reset();
    moved.out_dir = dir.File("moved");
    const GroundReport rep = RunGround(moved);
    EXPECT_NE(rep.start_source.find("trajectory.txt"), std::string::npos) << rep.start_source;
    ASSERT_GE(rep.start.cell, 0);
    EXPECT_LT(rep.start.snapped_m, 0.05);  // a free cell's centre maps into a free cell
    EvalGroundConfig ev2 = ev;
    ev2.goals = {moved.out_dir + "/goals.json"};
    ev2.out = dir.File("moved.json");
    const EvalGroundResult r = RunEvalGround(ev2);
    EXPECT_TRUE(r.scenes[0]["alignment"]["applied"].get<bool>());
    // The rotated grid discretises differently: allow one candidate either way.
    EXPECT_NEAR(static_cast<double>(r.scores.total.candidates),
                static_cast<double>(direct.total.candidates), 1.0);
    EXPECT_GE(r.scores.total.HitRate(), 0.9);
    // Without the alignment the goals land in the wrong place.
    ev2.align = "none";
    ev2.out = dir.File("moved_none.json");
    EXPECT_LT(RunEvalGround(ev2).scores.total.HitRate(), r.scores.total.HitRate());
}

TEST(GroundCli, QueriesResolveOrAnswerNoMatch) {
    TempDir dir;
    const std::string gt = WriteRoom(0, dir);
    const std::string out = dir.File("q");
    ASSERT_EQ(RunUtto("ground --map " + gt +
                      " --query couch --query 'a purple unicorn' --query '' --out " + out),
              0);
    const nlohmann::json doc = io::ReadJson(out + "/goals.json");
    ASSERT_EQ(doc["queries"].size(), 3u);
    EXPECT_TRUE(doc["queries"][0]["matched"].get<bool>());
    EXPECT_EQ(doc["queries"][0]["class"], "sofa");
    for (int i : {1, 2}) {
        const auto& q = doc["queries"][i];
        EXPECT_FALSE(q["matched"].get<bool>()) << q.dump();
        EXPECT_TRUE(q["candidates"].empty());
        EXPECT_EQ(q["reason"].get<std::string>().rfind("no match: ", 0), 0u) << q.dump();
        EXPECT_GT(q["reason"].get<std::string>().size(), 12u);
    }
    EXPECT_NE(doc["queries"][2]["reason"].get<std::string>().find("empty"), std::string::npos);
    for (const char* f : {"goals.json", "map.pgm", "map.yaml", "goals_top.png", "run.json"})
        EXPECT_TRUE(fs::is_regular_file(out + "/" + f)) << f;
    const nlohmann::json run = io::ReadJson(out + "/run.json");
    EXPECT_EQ(run["inputs"]["map"]["crc32"], io::FileCrc32(gt));
    // A goals file, and eval-ground on it.
    std::ofstream(dir.File("goals.txt")) << "chair\n\ndoor\n";
    ASSERT_EQ(RunUtto("ground --map " + gt + " --goals " + dir.File("goals.txt") + " --out " +
                      dir.File("g")),
              0);
    EXPECT_EQ(io::ReadJson(dir.File("g/goals.json"))["queries"].size(), 2u);
    ASSERT_EQ(RunUtto("eval-ground --goals " + dir.File("g/goals.json") + " --gt " + gt +
                      " --method gt --out " + dir.File("m.json")),
              0);
    const nlohmann::json m = io::ReadJson(dir.File("m.json"));
    EXPECT_EQ(m["method"], "gt");
    EXPECT_GE(m["ground"]["total"]["candidates"].get<int>(), 2);
    ASSERT_EQ(RunUtto("table --ground " + dir.File("m.json") + " > " + dir.File("t.md")), 0);
}

TEST(GroundCli, BadInputExitsTwoAndWritesNothing) {
    TempDir dir;
    const std::string gt = WriteRoom(0, dir);
    core::Scene unlabelled = io::ReadPly(gt);
    unlabelled.scalars.clear();
    io::WritePly(dir.File("nolabel.ply"), unlabelled);
    std::ofstream(dir.File("corrupt.ply"))
        << "ply\nformat binary_little_endian 1.0\nelement vertex 100\nproperty float x\n";
    const std::string out = dir.File("out");
    for (const std::string& args :
         {"ground --map " + dir.File("nolabel.ply") + " --query chair --out " + out,
          "ground --map " + dir.File("corrupt.ply") + " --query chair --out " + out,
          "ground --map " + dir.File("missing.ply") + " --query chair --out " + out,
          "ground --map " + gt + " --query chair --standoff 1.0:0.3 --out " + out,
          "ground --map " + gt + " --query chair --standoff 0.3 --out " + out,
          "ground --map " + gt + " --query chair --robot-radius -1 --out " + out,
          "ground --map " + gt + " --out " + out}) {
        EXPECT_EQ(RunUtto(args), 2) << args;
        EXPECT_FALSE(fs::exists(out)) << args;
    }
    // The message names the input.
    const std::string log = dir.File("log.txt");
    std::system((std::string(UTTO_BINARY) + " ground --map " + dir.File("nolabel.ply") +
                 " --query chair --out " + out + " > " + log + " 2>&1")
                    .c_str());
    std::stringstream ss;
    ss << std::ifstream(log).rdbuf();
    EXPECT_NE(ss.str().find("nolabel.ply"), std::string::npos) << ss.str();
    EXPECT_NE(ss.str().find("label"), std::string::npos) << ss.str();
    std::system((std::string(UTTO_BINARY) + " ground --map " + gt +
                 " --query chair --standoff x --out " + out + " > " + log + " 2>&1")
                    .c_str());
    std::stringstream s2;
    s2 << std::ifstream(log).rdbuf();
    EXPECT_NE(s2.str().find("--standoff"), std::string::npos) << s2.str();
}

}  // namespace
}  // namespace utto::pipelines
