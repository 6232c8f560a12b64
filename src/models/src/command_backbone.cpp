#include "utto/models/command_backbone.hpp"

#include <cstdlib>
#include <filesystem>

#include "utto/core/error.hpp"
#include "utto/io/npy.hpp"
#include "utto/io/ply.hpp"
#include "utto/models/subprocess.hpp"

namespace utto::models {
namespace {

std::string ReplaceAll(std::string s, const std::string& key, const std::string& value) {
    for (size_t at = s.find(key); at != std::string::npos; at = s.find(key, at + value.size()))
        s.replace(at, key.size(), value);
    return s;
}

}  // namespace

std::string SubstituteCommand(const std::string& command, const std::string& in,
                              const std::string& out) {
    return ReplaceAll(ReplaceAll(command, "{in}", ShellQuote(in)), "{out}", ShellQuote(out));
}

CommandBackbone::CommandBackbone(std::string command, double timeout_s)
    : command_(std::move(command)), timeout_s_(timeout_s) {
    if (command_.find("{in}") == std::string::npos || command_.find("{out}") == std::string::npos) {
        throw core::ConfigError("backbone = 'cmd:" + command_ +
                                "': the command needs both {in} and {out}");
    }
    if (!(timeout_s_ > 0.0))
        throw core::ConfigError("backbone timeout = " + std::to_string(timeout_s_) +
                                ": must be > 0");
}

core::MatrixXfR CommandBackbone::Embed(const core::Points3f& positions,
                                       const core::Points3f& normals) const {
    const std::string who = "backbone command '" + command_ + "'";
    ValidateGeometry(positions, normals, who);
    ScratchDir dir;
    const std::string in = dir.File("in.ply");
    const std::string out = dir.File("out.npy");
    core::Scene geometry;
    geometry.positions = positions;
    geometry.normals = normals;
    io::WritePly(in, geometry);
    const CommandResult run = RunShellCommand(SubstituteCommand(command_, in, out), timeout_s_);
    const std::string tail =
        run.output_tail.empty() ? "" : "; its output ends with:\n" + run.output_tail;
    if (!run.Ok()) throw core::Error(who + " " + run.Describe(timeout_s_) + tail);
    if (!std::filesystem::exists(out))
        throw core::Error(who + " exited with status 0 but wrote no {out} file (.npy)" + tail);
    std::vector<int64_t> shape;
    std::vector<float> data;
    try {
        data = io::ReadNpyAsFloat(out, &shape);
    } catch (const core::Error& e) {
        throw core::Error(who + " wrote a bad {out} file: " + e.what());
    }
    if (shape.size() != 2) {
        throw core::Error(who + " wrote an array of " + std::to_string(shape.size()) +
                          " dimensions; expected V x d = " + std::to_string(positions.rows()) +
                          " x d");
    }
    core::MatrixXfR e(shape[0], shape[1]);
    std::copy(data.begin(), data.end(), e.data());
    ValidateEmbeddings(e, positions.rows(), who);
    return e;
}

}  // namespace utto::models
