// The checks and small helpers that both utto_models and the LibTorch module (libutto_torch.so,
// which cannot link the static, non-position-independent library) compile.
#include <cstdint>

#include "utto/core/error.hpp"
#include "utto/core/finite.hpp"
#include "utto/models/backbone.hpp"
#include "utto/models/text_encoder.hpp"

namespace utto::models {

void ValidateGeometry(const core::Points3f& positions, const core::Points3f& normals,
                      const std::string& who) {
    if (positions.rows() == 0) throw core::Error(who + ": the scene has no vertices");
    if (normals.rows() != positions.rows()) {
        throw core::Error(who + ": " + std::to_string(positions.rows()) + " positions but " +
                          std::to_string(normals.rows()) + " normals (estimate normals first)");
    }
    if (!positions.allFinite() || !normals.allFinite())
        throw core::Error(who + ": non-finite positions or normals");
}

void ValidateEmbeddings(const core::MatrixXfR& embeddings, int64_t rows, const std::string& who) {
    if (embeddings.rows() != rows) {
        throw core::Error(who + " returned " + std::to_string(embeddings.rows()) + " rows for " +
                          std::to_string(rows) +
                          " vertices (expected one embedding per vertex, V x d)");
    }
    if (embeddings.cols() < 1) throw core::Error(who + " returned embeddings of dimension 0");
    // V x d values per view: the vectorised bit test, the first bad row reported.
    const int64_t bad =
        core::FirstNonFiniteRow(embeddings.data(), 0, embeddings.rows(), embeddings.cols());
    if (bad < embeddings.rows()) {
        throw core::Error(who + " returned a non-finite value (NaN or inf) in row " +
                          std::to_string(bad));
    }
}

void ValidateEmbeddings(const IndexedEmbeddings& embeddings, int64_t rows, const std::string& who) {
    if (embeddings.index.empty()) {
        ValidateEmbeddings(embeddings.table, rows, who);
        return;
    }
    if (static_cast<int64_t>(embeddings.index.size()) != rows) {
        throw core::Error(who + " returned an index of " + std::to_string(embeddings.index.size()) +
                          " rows for " + std::to_string(rows) + " vertices");
    }
    const int64_t table = embeddings.table.rows();
    for (size_t v = 0; v < embeddings.index.size(); ++v) {
        if (embeddings.index[v] < 0 || embeddings.index[v] >= table) {
            throw core::Error(who + " maps vertex " + std::to_string(v) + " to row " +
                              std::to_string(embeddings.index[v]) + " of a table of " +
                              std::to_string(table));
        }
    }
    ValidateEmbeddings(embeddings.table, table, who);
}

core::MatrixXfR IndexedEmbeddings::Expand() const {
    if (index.empty()) return table;
    core::MatrixXfR out(static_cast<Eigen::Index>(index.size()), table.cols());
    for (size_t v = 0; v < index.size(); ++v)
        out.row(static_cast<Eigen::Index>(v)) = table.row(index[v]);
    return out;
}

std::string FillTemplate(const std::string& templ, const std::string& name) {
    const size_t at = templ.find("{}");
    if (at == std::string::npos || templ.find("{}", at + 2) != std::string::npos) {
        throw core::ConfigError("template '" + templ +
                                "': needs exactly one \"{}\" where the class name goes");
    }
    return templ.substr(0, at) + name + templ.substr(at + 2);
}

void ValidateTemplates(const std::vector<std::string>& templates) {
    if (templates.empty()) throw core::ConfigError("templates: at least one template is needed");
    for (const std::string& t : templates) (void)FillTemplate(t, "");
}

void NormalizeRows(core::MatrixXfR* m) {
    for (Eigen::Index r = 0; r < m->rows(); ++r) {
        const float n = m->row(r).norm();
        if (n > 0.0f) m->row(r) /= n;
    }
}

}  // namespace utto::models
