#include "utto/core/reliability.hpp"

#include <nlohmann/json.hpp>

#include "utto/core/error.hpp"

namespace utto::core {

ReliabilityMode ParseReliabilityMode(const std::string& name) {
    if (name == "agreement") return ReliabilityMode::kAgreement;
    if (name == "entropy") return ReliabilityMode::kEntropy;
    if (name == "mutual_info") return ReliabilityMode::kMutualInformation;
    throw ConfigError("reliability = " + name + ": expected agreement, entropy or mutual_info");
}

const char* ToString(ReliabilityMode mode) {
    switch (mode) {
        case ReliabilityMode::kAgreement:
            return "agreement";
        case ReliabilityMode::kEntropy:
            return "entropy";
        case ReliabilityMode::kMutualInformation:
            return "mutual_info";
    }
    return "unknown";
}

void WeightOptions::Validate() const {
    if (!(w_min > 0.0 && w_min <= 1.0)) {
        throw ConfigError("weight.w_min = " + std::to_string(w_min) +
                          ": must be in (0, 1] (w_min > 0 keeps the system positive definite)");
    }
    if (!(gamma > 0.0))
        throw ConfigError("weight.gamma = " + std::to_string(gamma) + ": must be > 0");
}

nlohmann::json WeightOptions::ToJson() const { return {{"w_min", w_min}, {"gamma", gamma}}; }

}  // namespace utto::core
