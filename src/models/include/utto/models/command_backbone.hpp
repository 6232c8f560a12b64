#pragma once
// A backbone run as an external program ("cmd:PROGRAM {in} {out}"). For each call utto makes a
// private temporary folder, writes the geometry there as a binary little-endian PLY `{in}`
// (vertex x y z nx ny nz as float32; no colour, no faces), runs `/bin/sh -c` on the command with
// {in} and {out} replaced by the two paths, and reads `{out}`: a float32 (any numeric type is
// converted) .npy of shape V x d with one row per input vertex in input order. A non-zero exit,
// the time limit, a missing or malformed output, a wrong row count or non-finite values are
// errors naming the command and quoting the tail of its stdout/stderr. The folder is removed.

#include <string>

#include "utto/models/backbone.hpp"

namespace utto::models {

class CommandBackbone : public Backbone {
  public:
    /// `command` must contain {in} and {out}; throws ConfigError otherwise.
    CommandBackbone(std::string command, double timeout_s);
    [[nodiscard]] core::MatrixXfR Embed(const core::Points3f& positions,
                                        const core::Points3f& normals) const override;
    [[nodiscard]] std::string Describe() const override { return "cmd:" + command_; }

  private:
    std::string command_;
    double timeout_s_;
};

/// Replaces every "{in}" and "{out}" in `command` with the shell-quoted paths.
std::string SubstituteCommand(const std::string& command, const std::string& in,
                              const std::string& out);

}  // namespace utto::models
