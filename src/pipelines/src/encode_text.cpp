#include "utto/pipelines/encode_text.hpp"

#include <filesystem>
#include <sstream>

#include "utto/core/error.hpp"
#include "utto/core/stopwatch.hpp"
#include "utto/io/class_list.hpp"
#include "utto/io/npy.hpp"
#include "utto/io/provenance.hpp"
#include "utto/models/prompt_templates.hpp"
#include "utto/models/text_encoder.hpp"
#include "utto/pipelines/threading.hpp"

namespace utto::pipelines {
namespace {

std::string Trim(const std::string& s) {
    const size_t b = s.find_first_not_of(" \t");
    if (b == std::string::npos) return "";
    return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

/// Files named by a spec ("clip:a.pt,b.gz" -> a.pt, b.gz) that exist, for the run record.
std::vector<std::string> SpecFiles(const std::string& spec) {
    std::vector<std::string> files;
    const size_t colon = spec.find(':');
    if (colon == std::string::npos) return files;
    std::istringstream in(spec.substr(colon + 1));
    std::string part;
    while (std::getline(in, part, ',')) {
        if (std::filesystem::is_regular_file(part)) files.push_back(part);
    }
    return files;
}

}  // namespace

void EncodeTextConfig::Validate() const {
    if (Trim(classes).empty())
        throw core::ConfigError(
            "classes = '': give a class-list file or names separated by commas");
    if (out.empty()) throw core::ConfigError("out = '': the output .npy path is required");
    if (threads < 0)
        throw core::ConfigError("threads = " + std::to_string(threads) + ": must be >= 0");
}

std::string EncodeTextSummary::BriefReport(const std::string& out) const {
    std::ostringstream s;
    s.precision(3);
    s << class_names.size() << " classes x " << num_templates << " templates x " << dim
      << " dims in " << seconds << " s -> " << out;
    return s.str();
}

std::vector<std::string> ParseClassNames(const std::string& classes) {
    if (std::filesystem::is_regular_file(classes)) return io::ReadClassList(classes).names;
    // One entry that reads as a path (a folder separator, or a list file's extension) names a
    // file that is not there, not a class.
    const std::filesystem::path as_path(Trim(classes));
    const std::string ext = as_path.extension().string();
    if (classes.find(',') == std::string::npos &&
        (classes.find('/') != std::string::npos || ext == ".txt" || ext == ".tsv" || ext == ".csv"))
        throw core::FileError(classes, "classes",
                              "no such class-list file (expected a file, or names separated by "
                              "commas)");
    std::vector<std::string> names;
    std::istringstream in(classes);
    std::string part;
    while (std::getline(in, part, ',')) {
        const std::string name = Trim(part);
        if (name.empty())
            throw core::ConfigError("classes = '" + classes + "': an empty class name");
        names.push_back(name);
    }
    if (names.empty()) throw core::ConfigError("classes = '" + classes + "': no class names");
    return names;
}

EncodeTextSummary RunEncodeText(const EncodeTextConfig& config) {
    config.Validate();
    const core::Stopwatch clock;
    EncodeTextSummary summary;
    summary.class_names = ParseClassNames(config.classes);
    const std::vector<std::string> templates = models::ResolveTemplates(config.templates);
    models::TextEncoderOptions options;
    options.clip_vocab = config.clip_vocab;
    options.wordnet_dir = config.wordnet_dir;
    options.threads = config.threads;
    models::TextEmbeddings e;
    std::string described;
    RunInArena(config.threads, [&] {
        const auto encoder = models::MakeTextEncoder(config.text_encoder, options);
        described = encoder->Describe();
        e = encoder->Encode(summary.class_names, templates);
    });
    summary.num_templates = e.num_templates;
    summary.dim = e.Dim();
    summary.notes = e.notes;
    summary.seconds = clock.Seconds();

    nlohmann::json record = io::RunRecordHeader(config.command_line, false);
    nlohmann::json inputs = nlohmann::json::array();
    if (std::filesystem::is_regular_file(config.classes))
        inputs.push_back(io::DescribeInput(config.classes));
    if (std::filesystem::is_regular_file(config.templates))
        inputs.push_back(io::DescribeInput(config.templates));
    for (const std::string& f : SpecFiles(config.text_encoder))
        inputs.push_back(io::DescribeInput(f));
    if (!config.clip_vocab.empty()) inputs.push_back(io::DescribeInput(config.clip_vocab));
    record["inputs"] = inputs;
    record["parameters"] = {{"text_encoder", config.text_encoder},
                            {"templates", config.templates},
                            {"threads", config.threads}};
    record["text_encoder"] = described;
    record["output"] = {{"path", config.out},
                        {"shape", {e.num_classes, e.num_templates, e.Dim()}},
                        {"dtype", "float32"},
                        {"layout", "class, template, dim; rows L2-normalised"}};
    record["classes"] = summary.class_names;
    record["templates"] = templates;
    record["notes"] = summary.notes;
    record["seconds"] = summary.seconds;
    io::WriteNpy(config.out, e.rows.data(), {e.num_classes, e.num_templates, e.Dim()});
    summary.record_path = config.out + ".json";
    io::WriteJson(summary.record_path, record);
    return summary;
}

}  // namespace utto::pipelines
