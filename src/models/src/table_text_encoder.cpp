#include "utto/models/table_text_encoder.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>

#include "utto/core/error.hpp"
#include "utto/io/class_list.hpp"
#include "utto/io/npy.hpp"

namespace utto::models {
namespace {

std::string Key(const std::string& name) {
    std::string k;
    for (unsigned char c : name) {
        if (std::isspace(c) == 0)
            k.push_back(static_cast<char>(std::tolower(c)));
        else if (!k.empty() && k.back() != ' ')
            k.push_back(' ');
    }
    while (!k.empty() && k.back() == ' ') k.pop_back();
    return k;
}

}  // namespace

TableTextEncoder::TableTextEncoder(std::string npy_path, std::string names_path)
    : npy_path_(std::move(npy_path)), names_path_(std::move(names_path)) {
    std::vector<int64_t> shape;
    const std::vector<float> data = io::ReadNpyAsFloat(npy_path_, &shape);
    if (shape.size() != 2 && shape.size() != 3) {
        throw core::FileError(npy_path_, "shape",
                              "expected C x d or C x K x d text embeddings, got " +
                                  std::to_string(shape.size()) + " dimensions");
    }
    classes_ = shape[0];
    templates_ = shape.size() == 3 ? shape[1] : 1;
    dim_ = shape.back();
    if (classes_ < 1 || templates_ < 1 || dim_ < 1)
        throw core::FileError(npy_path_, "shape", "an empty table");
    rows_.resize(classes_ * templates_, dim_);
    std::memcpy(rows_.data(), data.data(), data.size() * sizeof(float));
    for (Eigen::Index r = 0; r < rows_.rows(); ++r) {
        if (!rows_.row(r).allFinite())
            throw core::FileError(npy_path_, "row " + std::to_string(r), "non-finite values");
        if (rows_.row(r).norm() == 0.0f)
            throw core::FileError(npy_path_, "row " + std::to_string(r), "an all-zero embedding");
    }
    NormalizeRows(&rows_);
    if (!names_path_.empty()) {
        names_ = io::ReadClassList(names_path_).names;
        if (static_cast<int64_t>(names_.size()) != classes_) {
            throw core::FileError(names_path_, "class names",
                                  std::to_string(names_.size()) + " names for the " +
                                      std::to_string(classes_) + " rows of " + npy_path_);
        }
    }
}

std::string TableTextEncoder::Describe() const {
    return "table:" + npy_path_ + (names_path_.empty() ? "" : "," + names_path_) + " (" +
           std::to_string(classes_) + " x " + std::to_string(templates_) + " x " +
           std::to_string(dim_) + ")";
}

TextEmbeddings TableTextEncoder::Encode(const std::vector<std::string>& class_names,
                                        const std::vector<std::string>& templates) const {
    if (class_names.empty()) throw core::ConfigError("classes: at least one class name is needed");
    std::vector<int64_t> source(class_names.size());
    TextEmbeddings out;
    if (names_.empty()) {
        if (static_cast<int64_t>(class_names.size()) != classes_) {
            throw core::FileError(npy_path_, "rows",
                                  "the table has " + std::to_string(classes_) + " classes but " +
                                      std::to_string(class_names.size()) +
                                      " were requested; give a names file (table:T.npy,NAMES.txt)");
        }
        for (size_t c = 0; c < source.size(); ++c) source[c] = static_cast<int64_t>(c);
        out.notes.push_back(
            "table " + npy_path_ +
            " has no names file: its rows are taken as the requested classes in order");
    } else {
        std::string missing;
        for (size_t c = 0; c < class_names.size(); ++c) {
            const auto it = std::find_if(names_.begin(), names_.end(), [&](const std::string& n) {
                return Key(n) == Key(class_names[c]);
            });
            if (it == names_.end())
                missing += (missing.empty() ? "'" : ", '") + class_names[c] + "'";
            else
                source[c] = it - names_.begin();
        }
        if (!missing.empty()) {
            std::string held;
            for (size_t k = 0; k < names_.size() && k < 12; ++k)
                held += (k ? ", " : "") + names_[k];
            if (names_.size() > 12) held += ", ...";
            throw core::FileError(
                names_path_, "class names",
                "no embedding for " + missing + " (the table holds: " + held + ")");
        }
    }
    if (!(templates.size() == 1 && templates[0] == "{}")) {
        out.notes.push_back("table " + npy_path_ + ": embeddings are precomputed, the " +
                            std::to_string(templates.size()) +
                            " requested templates were not applied (" + std::to_string(templates_) +
                            " per class in the table)");
    }
    out.num_classes = static_cast<int64_t>(class_names.size());
    out.num_templates = templates_;
    out.rows.resize(out.num_classes * templates_, dim_);
    for (int64_t c = 0; c < out.num_classes; ++c) {
        out.rows.middleRows(c * templates_, templates_) =
            rows_.middleRows(source[static_cast<size_t>(c)] * templates_, templates_);
    }
    return out;
}

}  // namespace utto::models
