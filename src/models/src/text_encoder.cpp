#include "utto/models/text_encoder.hpp"

#include "utto/core/error.hpp"

namespace utto::models {

core::MatrixXfR TextEmbeddings::Prototypes() const {
    core::MatrixXfR t = core::MatrixXfR::Zero(num_classes, Dim());
    for (int64_t c = 0; c < num_classes; ++c) {
        for (int64_t k = 0; k < num_templates; ++k) t.row(c) += rows.row(Index(c, k));
    }
    NormalizeRows(&t);
    return t;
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
