#pragma once
// A free-text goal query resolved to one of the map's classes: the class whose text prototype has
// the largest cosine with the query's embedding (docs/method.md §2.2's prototypes, the query
// embedded like a class name in the same templates).

#include <Eigen/Core>
#include <string>
#include <vector>

#include "utto/core/types.hpp"

namespace utto::ground {

struct QueryMatch {
    bool matched = false;
    int class_index = -1;  ///< best class (also when below the threshold); -1 without any
    double cosine = 0;     ///< its cosine
    std::string reason;    ///< why it did not match (empty when it did)
};

/// Matches a query prototype (unit or not, d) against C x d class prototypes; a best cosine
/// below `min_similarity` is "no match" with the best class named in the reason.
QueryMatch MatchQuery(const Eigen::RowVectorXf& query, const core::MatrixXfR& prototypes,
                      const std::vector<std::string>& names, double min_similarity);

}  // namespace utto::ground
