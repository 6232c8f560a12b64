#pragma once
// Per-vertex label files: the ScanNet benchmark's one-id-per-line text files and PLYs with a
// per-vertex integer property; user label-set files.

#include <span>
#include <string>
#include <vector>

#include "utto/core/types.hpp"
#include "utto/eval/label_set.hpp"

namespace utto::eval::io {

/// Labels of a vertex set, with its positions when the file had them (0 rows for text files).
struct LabelledVertices {
    std::string source;           ///< the file the labels came from
    core::Points3f positions;     ///< empty for one-id-per-line files
    std::vector<int32_t> labels;  ///< one id per vertex
    bool text = false;            ///< read from a one-id-per-line file: errors name lines
};

/// Reads one integer id per line. Throws FileError naming the line of a non-integer value and
/// for a file without any id.
std::vector<int32_t> ReadLabelText(const std::string& path);

/// Writes one id per line atomically.
void WriteLabelText(const std::string& path, std::span<const int32_t> labels);

/// Reads a PLY whose vertices carry the integer property `property`; throws FileError when it is
/// missing, not integral, or the PLY has no vertices.
LabelledVertices ReadLabelPly(const std::string& path, const std::string& property = "label");

/// Reads labels by extension: ".txt" -> ReadLabelText, anything else -> ReadLabelPly.
LabelledVertices ReadLabels(const std::string& path);

/// Throws FileError naming the vertex (or line) of the first id outside 0..set.max_id. With
/// `allow_no_prediction` (a prediction's labels), -1 is accepted too: no prediction for that vertex
/// (what `utto fuse2d` writes where no frame saw it), scored as a miss.
void CheckIds(const LabelledVertices& v, const LabelSet& set, bool allow_no_prediction = false);

/// Reads a label-set file: tab-separated rows "id<TAB>name[<TAB>r<TAB>g<TAB>b]" (an optional header
/// row naming the columns id or nyu40id, name, r, g, b), '#' comments, and optional directives
/// "# space: nyu40|scannet200|custom" and "# max_id: N". Throws FileError naming line and field.
LabelSet ReadLabelSetFile(const std::string& path);

/// A built-in label set by name, or the label-set file at `name_or_path`; throws ConfigError
/// listing the built-in names when it is neither.
LabelSet ResolveLabelSet(const std::string& name_or_path);

}  // namespace utto::eval::io
