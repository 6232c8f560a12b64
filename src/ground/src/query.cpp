#include "utto/ground/query.hpp"

#include <cstdio>

#include "utto/core/error.hpp"

namespace utto::ground {

QueryMatch MatchQuery(const Eigen::RowVectorXf& query, const core::MatrixXfR& prototypes,
                      const std::vector<std::string>& names, double min_similarity) {
    if (prototypes.cols() != query.cols())
        throw core::Error("MatchQuery: the query and the prototypes differ in dimension");
    if (static_cast<size_t>(prototypes.rows()) != names.size())
        throw core::Error("MatchQuery: one name per prototype expected");
    QueryMatch m;
    const double qn = query.cast<double>().norm();
    if (!(qn > 0)) {
        m.reason = "the query embeds to a zero vector";
        return m;
    }
    for (Eigen::Index c = 0; c < prototypes.rows(); ++c) {
        const double pn = prototypes.row(c).cast<double>().norm();
        if (!(pn > 0)) continue;
        const double cos = query.cast<double>().dot(prototypes.row(c).cast<double>()) / (qn * pn);
        if (m.class_index < 0 || cos > m.cosine) {
            m.class_index = static_cast<int>(c);
            m.cosine = cos;
        }
    }
    if (m.class_index < 0) {
        m.reason = "no class has a text prototype";
        return m;
    }
    m.matched = m.cosine >= min_similarity;
    if (!m.matched) {
        char buf[160];
        std::snprintf(buf, sizeof(buf),
                      "best class '%s' at cosine %.3f, below --min-similarity %.3f",
                      names[static_cast<size_t>(m.class_index)].c_str(), m.cosine, min_similarity);
        m.reason = buf;
    }
    return m;
}

}  // namespace utto::ground
