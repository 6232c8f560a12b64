#pragma once
// Reliability rho_v from agreement across test-time views and the weight W(rho) (METHOD §2.1).

#include <cmath>
#include <nlohmann/json_fwd.hpp>
#include <string>

namespace utto::core {

enum class ReliabilityMode {
    kAgreement,  ///< fraction of views whose argmax is the mean prediction's argmax, times its mean
                 ///< probability
    kEntropy,    ///< 1 - H(mean prediction) / log C
    kMutualInformation,  ///< 1 - I(view; class) / log C, I = H(mean) - mean_m H(P^(m))
};

/// Parses "agreement", "entropy" or "mutual_info"; throws ConfigError otherwise.
ReliabilityMode ParseReliabilityMode(const std::string& name);
const char* ToString(ReliabilityMode mode);

struct WeightOptions {
    double w_min = 0.05;  ///< > 0 keeps the system positive definite
    double gamma = 2.0;   ///< exponent of rho
    void Validate() const;
    /// The fields under their names, for run records.
    [[nodiscard]] nlohmann::json ToJson() const;
    /// w = W(rho) = w_min + (1 - w_min) rho^gamma.
    [[nodiscard]] double operator()(double rho) const {
        return w_min + (1.0 - w_min) * std::pow(rho, gamma);
    }
};

}  // namespace utto::core
