#pragma once
// `utto privacy`: how much of a text-bearing SynthRooms scene's private text and appearance an
// attacker recovers from what each sensing setting keeps (the paper's §4.2, Table 2;
// docs/privacy.md). For every text item, the frames that see it best; from each, a crop of every
// modality rectified onto the item's face; OCR of each crop; exact recovery and character
// similarity per modality, with a shuffled control, and the accuracy of a colour recogniser.

#include <cstdint>
#include <string>
#include <vector>

namespace utto::pipelines {

struct PrivacyConfig {
    std::string scene_dir;  ///< a `utto synth --text-items` scene folder (scene.json, pose/, depth/)
    std::string recon_dir;  ///< optional `utto reconstruct` output of its depth: the mesh modality
    std::string d2rgb_dir;  ///< optional images generated from depth, DIR/N.png for frame N
    std::string d2rgb_shuffled_dir;  ///< optional: the same, shuffled across frames
    std::string out_dir;
    std::string engine = "tesseract";  ///< an OCR spec (utto/ocr/ocr.hpp)
    double min_confidence = 0.95;      ///< OCR lines below are dropped (METHOD.md §5)
    double engine_timeout_s = 600.0;
    int views = 3;                ///< frames per item, those that see its glyphs largest
    double crop_glyph_px = 56.0;  ///< capital height in the rectified crops, pixels
    int threads = 0;
    std::string command_line;
    /// Throws ConfigError naming the field and the bound.
    void Validate() const;
};

struct PrivacyModality {
    std::string name;    ///< rgb, depth, mesh, phi, d2rgb, d2rgb-shuffled
    std::string source;  ///< what its images are
    int items = 0;       ///< items with at least one crop
    int strings = 0;     ///< their reference strings
    int exact = 0;       ///< reference strings read exactly
    double exact_rate = 0.0;
    double char_similarity = 0.0;           ///< mean over the reference strings
    double char_similarity_shuffled = 0.0;  ///< the same against another item's readings
    double attribute_macro_accuracy = 0.0;  ///< colour names, macro-averaged over the colours
};

struct PrivacySummary {
    int items = 0;       ///< text items in the scene
    int seen_items = 0;  ///< of them, seen by at least one frame
    std::vector<PrivacyModality> modalities;
    std::string table_markdown;  ///< OUT/table.md
    std::string out_dir;
};

/// Runs the audit and writes OUT/{privacy.json, table.md, run.json, crops/}; nothing is left under
/// OUT on failure. Throws FileError naming the file and field for bad input (a scene without text
/// items, an unreadable image, a trajectory shorter than the scan) and the OCR engine's errors.
PrivacySummary RunPrivacy(const PrivacyConfig& config);

/// The built-in colour recogniser (the stand-in for the paper's VLM): the name of the dominant
/// colour of RGB pixels (white, black, grey, red, orange, yellow, green, blue, purple).
std::string DominantColourName(const std::vector<uint8_t>& rgb);

}  // namespace utto::pipelines
