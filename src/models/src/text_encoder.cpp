#include "utto/models/text_encoder.hpp"

namespace utto::models {

core::MatrixXfR TextEmbeddings::Prototypes() const {
    core::MatrixXfR t = core::MatrixXfR::Zero(num_classes, Dim());
    for (int64_t c = 0; c < num_classes; ++c) {
        for (int64_t k = 0; k < num_templates; ++k) t.row(c) += rows.row(Index(c, k));
    }
    NormalizeRows(&t);
    return t;
}

}  // namespace utto::models
