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
    std::string
        scene_dir;  ///< a `utto synth --text-items` scene folder (scene.json, pose/, depth/)
    std::string recon_dir;  ///< optional `utto reconstruct` output of its depth: the mesh modality
    std::string segment_dir;  ///< optional `utto segment` output of that mesh: the segment modality
    std::string d2rgb_dir;    ///< optional images generated from depth, DIR/N.png for frame N
    std::string d2rgb_shuffled_dir;  ///< optional: the same, shuffled across frames
    std::string out_dir;
    std::string engine = "tesseract";  ///< an OCR spec (utto/ocr/ocr.hpp)
    double min_confidence = 0.95;      ///< OCR lines below are dropped (METHOD.md §5)
    double engine_timeout_s = 600.0;
    /// The colour recogniser: "builtin" (DominantColourName) or cmd:'PROG {in} {out}', a program
    /// that reads the crop {in} and writes {"colour": NAME} to {out} (the paper's VLM cannot ship).
    std::string attributes = "builtin";
    int views = 3;                ///< frames per item, those that see its glyphs largest
    double crop_glyph_px = 56.0;  ///< capital height in the rectified crops, pixels
    int threads = 0;
    std::string command_line;
    /// Throws ConfigError naming the field and the bound.
    void Validate() const;
};

struct PrivacyModality {
    std::string name;    ///< rgb, depth, mesh, phi, segment, d2rgb, d2rgb-shuffled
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

/// The relief sweep: where a depth camera starts to read embossed text. For every glyph height,
/// relief and distance, a plate with two random five-character strings on a wall, seen frontally
/// from that distance by the synthetic depth camera (640 x 480, f = 577.6) under its noise model;
/// the depth crop's three renderings (as `utto privacy`'s depth modality) read by the OCR engine.
struct ReliefSweepConfig {
    std::vector<double> glyphs_cm = {1, 2, 3, 5, 7, 10};
    std::vector<double> reliefs_mm = {0, 0.5, 1, 2, 3, 5, 10, 20};
    std::vector<double> distances_m = {0.5, 1, 1.5, 2, 3};
    std::string engine = "tesseract";
    double min_confidence = 0.95;
    double engine_timeout_s = 600.0;
    double crop_glyph_px = 56.0;
    uint64_t seed = 0;  ///< the strings and the sensor noise of every cell derive from it
    std::string out_dir;
    std::string command_line;
    void Validate() const;
};

struct ReliefSweepCell {
    double glyph_m = 0, relief_m = 0, distance_m = 0;
    bool in_view = false;   ///< the whole plate inside the image (else not read)
    double glyph_px = 0.0;  ///< capital height in the depth image
    int strings = 0, exact = 0;
    double char_similarity = 0.0;
};

struct ReliefSweepSummary {
    std::vector<ReliefSweepCell> cells;
    std::string table_markdown;              ///< OUT/table.md
    double smallest_relief_at_1m_mm = -1.0;  ///< with an exact read at 1 m, any glyph; -1: none
};

/// Writes OUT/{sweep.json, table.md, sweep_1m.png, run.json, crops/}.
ReliefSweepSummary RunReliefSweep(const ReliefSweepConfig& config);

/// The built-in colour recogniser (the stand-in for the paper's VLM): the name of the dominant
/// colour of RGB pixels (white, black, grey, red, orange, yellow, green, blue, purple).
std::string DominantColourName(const std::vector<uint8_t>& rgb);

}  // namespace utto::pipelines
