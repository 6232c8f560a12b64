#pragma once
// The refine flag set shared by `utto refine` and `utto segment` (docs/method.md §2 defaults).

#include <spdlog/spdlog.h>

#include <CLI/CLI.hpp>
#include <map>
#include <string>

#include "command_line.hpp"
#include "commands.hpp"
#include "utto/core/refine.hpp"

namespace utto::app {

/// Adds --tau ... --cg-max-iters bound to `o`; the two string flags go to `reliability`,
/// `geo_graph`.
inline void AddRefineOptions(CLI::App* cmd, core::RefineOptions& o, std::string* reliability,
                             std::string* geo_graph) {
    cmd->add_option("--tau", o.tta.tau, "Logit scale: z = tau * cos(h, t)")->capture_default_str();
    cmd->add_option("--reliability", *reliability,
                    "Reliability from the views: agreement, entropy or mutual_info")
        ->check(CLI::IsMember({"agreement", "entropy", "mutual_info"}))
        ->capture_default_str();
    cmd->add_option("--w-min", o.weight.w_min,
                    "Smallest data weight in W(rho) = w_min + (1 - w_min) rho^gamma")
        ->capture_default_str();
    cmd->add_option("--gamma", o.weight.gamma, "Exponent gamma of W(rho)")->capture_default_str();
    cmd->add_option("--eta", o.adapt.eta, "Share of scene evidence in the adapted prototypes")
        ->capture_default_str();
    cmd->add_option("--prototype-min-reliability", o.adapt.min_reliability,
                    "Scene evidence only from vertices with reliability >= this (0 = all)")
        ->capture_default_str();
    cmd->add_option("--prototype-reliable-share", o.adapt.reliable_share,
                    "Scale eta per class by the reliable share of its weight (true/false)")
        ->capture_default_str();
    cmd->add_option("--geo-graph", *geo_graph, "Geometric graph: knn or mesh (the faces' edges)")
        ->check(CLI::IsMember({"knn", "mesh"}))
        ->capture_default_str();
    cmd->add_option("--geo-k", o.geo.k, "Neighbours per vertex in the geometric graph")
        ->capture_default_str();
    cmd->add_option("--geo-sigma", o.geo.sigma, "sigma_g in metres (0 = median neighbour distance)")
        ->capture_default_str();
    cmd->add_option("--geo-plane", o.geo.plane,
                    "Tangent-plane falloff of the geometric affinities, in units of sigma_g "
                    "(0 = off)")
        ->capture_default_str();
    cmd->add_option("--sem-k", o.sem.k, "Neighbours per vertex in the feature graph")
        ->capture_default_str();
    cmd->add_option("--sem-sigma", o.sem.sigma, "sigma_s (0 = median neighbour distance in phi)")
        ->capture_default_str();
    cmd->add_option("--sem-radius", o.sem.radius,
                    "Restrict feature neighbours to this spatial radius in metres (0 = off)")
        ->capture_default_str();
    cmd->add_option("--sem-candidates", o.sem.candidates,
                    "Feature k-NN: candidates per neighbour along each curve order (more = closer "
                    "neighbours, slower)")
        ->capture_default_str();
    cmd->add_option("--sem-search-dims", o.sem.search_dims,
                    "Principal components searched before exact re-ranking")
        ->capture_default_str();
    cmd->add_option("--lambda-g", o.lambda_g, "Weight of geometric consistency E_geo")
        ->capture_default_str();
    cmd->add_option("--lambda-s", o.lambda_s, "Weight of feature-space consistency E_sem")
        ->capture_default_str();
    cmd->add_option("--edge-gate", o.edge_gate,
                    "Gate both graphs' affinities by the data weights: uncertain "
                    "(S_ij * (1 - min(w_i, w_j))) or none")
        ->transform(CLI::CheckedTransformer(
            std::map<std::string, core::EdgeGate>{
                {core::EdgeGateName(core::EdgeGate::kNone), core::EdgeGate::kNone},
                {core::EdgeGateName(core::EdgeGate::kUncertain), core::EdgeGate::kUncertain}},
            CLI::ignore_case))
        ->option_text("none|uncertain")
        ->default_str(core::EdgeGateName(o.edge_gate));
    cmd->add_option("--cg-tol", o.cg.relative_tolerance,
                    "Relative residual tolerance of the CG solve")
        ->capture_default_str();
    cmd->add_option("--cg-max-iters", o.cg.max_iterations, "Maximum CG iterations")
        ->capture_default_str();
}

/// Applies the string-valued flags to the options.
inline void ApplyRefineStrings(core::RefineOptions& o, const std::string& reliability,
                               const std::string& geo_graph) {
    o.tta.reliability = core::ParseReliabilityMode(reliability);
    o.geo.source = geo_graph == "mesh" ? core::GeometricGraphSource::kMeshEdges
                                       : core::GeometricGraphSource::kKnn;
}

/// The common start of the `refine` and `segment` callbacks: the string flags into cfg.refine, the
/// thread count, the command line for the run record, progress lines on stderr unless quiet.
template <typename Config>
void PrepareRefineRun(Config& cfg, const std::string& reliability, const std::string& geo_graph,
                      const GlobalOptions& global) {
    ApplyRefineStrings(cfg.refine, reliability, geo_graph);
    cfg.threads = global.threads;
    cfg.command_line = CommandLine();
    if (!global.quiet) cfg.progress = [](const std::string& line) { spdlog::info("{}", line); };
}

}  // namespace utto::app
