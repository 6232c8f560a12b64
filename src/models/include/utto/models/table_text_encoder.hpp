#pragma once
// Precomputed text embeddings ("table:T.npy[,NAMES.txt]"): a float .npy of C x d (one row per
// class) or C x K x d (K templates per class), e.g. written by another tool's CLIP. With a names
// file (a class list, one name per line, row order) the requested classes are looked up by name
// (case-insensitive); without one the table's rows are the requested classes in order. The
// templates are part of the precomputed table, so Encode's `templates` are not applied (a note
// says so). Rows are L2-normalised.

#include <string>
#include <vector>

#include "utto/models/text_encoder.hpp"

namespace utto::models {

class TableTextEncoder : public TextEncoder {
  public:
    /// Loads the table (and the names, when `names_path` is not empty); throws FileError.
    TableTextEncoder(std::string npy_path, std::string names_path);
    [[nodiscard]] TextEmbeddings Encode(const std::vector<std::string>& class_names,
                                        const std::vector<std::string>& templates) const override;
    [[nodiscard]] std::string Describe() const override;

  private:
    std::string npy_path_;
    std::string names_path_;
    std::vector<std::string> names_;  ///< empty when no names file was given
    int64_t classes_ = 0, templates_ = 0, dim_ = 0;
    core::MatrixXfR rows_;  ///< (classes_ * templates_) x dim_
};

}  // namespace utto::models
