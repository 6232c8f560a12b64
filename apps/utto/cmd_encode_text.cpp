// utto encode-text: class names through a text encoder into a C x K x d .npy.
#include <spdlog/spdlog.h>

#include "command_line.hpp"
#include "commands.hpp"
#include "utto/pipelines/encode_text.hpp"

namespace utto::app {

void RegisterEncodeText(CLI::App& app, const GlobalOptions& global) {
    auto config = std::make_shared<pipelines::EncodeTextConfig>();
    CLI::App* cmd = app.add_subcommand(
        "encode-text", "Encode class names x prompt templates into a C x K x d .npy");
    cmd->add_option("--classes", config->classes,
                    "Class-list file, or names separated by commas (\"sofa,chair\")")
        ->required();
    cmd->add_option("--text-encoder", config->text_encoder,
                    "builtin | clip:MODEL.pt[,VOCAB.txt.gz] | table:T.npy[,NAMES.txt]")
        ->capture_default_str();
    cmd->add_option("--templates", config->templates,
                    "single | clip7 | clip80 | bare | a file with one {} template per line")
        ->capture_default_str();
    cmd->add_option("--clip-vocab", config->clip_vocab,
                    "CLIP's bpe_simple_vocab_16e6.txt.gz (default: beside the model)");
    cmd->add_option("--wordnet-dir", config->wordnet_dir,
                    "WordNet database folder (default: $WNSEARCHDIR or /usr/share/wordnet)");
    cmd->add_option("--out", config->out,
                    "Output .npy (float32, C x K x d); the run record goes to OUT.json")
        ->required();
    cmd->callback([config, &global] {
        config->threads = global.threads;
        config->command_line = CommandLine();
        const pipelines::EncodeTextSummary s = pipelines::RunEncodeText(*config);
        if (!global.quiet) {
            for (const std::string& note : s.notes) spdlog::warn("{}", note);
            spdlog::info("{}", s.BriefReport(config->out));
        }
    });
}

}  // namespace utto::app
