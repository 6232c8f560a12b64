#include "utto/models/prompt_templates.hpp"

#include <filesystem>
#include <fstream>

#include "utto/core/error.hpp"

namespace utto::models {

const std::vector<std::string>& ClipImageNetTemplates() {
    static const std::vector<std::string> kTemplates = {
        "a bad photo of a {}.",
        "a photo of many {}.",
        "a sculpture of a {}.",
        "a photo of the hard to see {}.",
        "a low resolution photo of the {}.",
        "a rendering of a {}.",
        "graffiti of a {}.",
        "a bad photo of the {}.",
        "a cropped photo of the {}.",
        "a tattoo of a {}.",
        "the embroidered {}.",
        "a photo of a hard to see {}.",
        "a bright photo of a {}.",
        "a photo of a clean {}.",
        "a photo of a dirty {}.",
        "a dark photo of the {}.",
        "a drawing of a {}.",
        "a photo of my {}.",
        "the plastic {}.",
        "a photo of the cool {}.",
        "a close-up photo of a {}.",
        "a black and white photo of the {}.",
        "a painting of the {}.",
        "a painting of a {}.",
        "a pixelated photo of the {}.",
        "a sculpture of the {}.",
        "a bright photo of the {}.",
        "a cropped photo of a {}.",
        "a plastic {}.",
        "a photo of the dirty {}.",
        "a jpeg corrupted photo of a {}.",
        "a blurry photo of the {}.",
        "a photo of the {}.",
        "a good photo of the {}.",
        "a rendering of the {}.",
        "a {} in a video game.",
        "a photo of one {}.",
        "a doodle of a {}.",
        "a close-up photo of the {}.",
        "a photo of a {}.",
        "the origami {}.",
        "the {} in a video game.",
        "a sketch of a {}.",
        "a doodle of the {}.",
        "a origami {}.",
        "a low resolution photo of a {}.",
        "the toy {}.",
        "a rendition of the {}.",
        "a photo of the clean {}.",
        "a photo of a large {}.",
        "a rendition of a {}.",
        "a photo of a nice {}.",
        "a photo of a weird {}.",
        "a blurry photo of a {}.",
        "a cartoon {}.",
        "art of a {}.",
        "a sketch of the {}.",
        "a embroidered {}.",
        "a pixelated photo of a {}.",
        "itap of the {}.",
        "a jpeg corrupted photo of the {}.",
        "a good photo of a {}.",
        "a plushie {}.",
        "a photo of the nice {}.",
        "a photo of the small {}.",
        "a photo of the weird {}.",
        "the cartoon {}.",
        "art of the {}.",
        "a drawing of the {}.",
        "a photo of the large {}.",
        "a black and white photo of a {}.",
        "the plushie {}.",
        "a dark photo of a {}.",
        "itap of a {}.",
        "graffiti of the {}.",
        "a toy {}.",
        "itap of my {}.",
        "a photo of a cool {}.",
        "a photo of a small {}.",
        "a tattoo of the {}.",
    };
    return kTemplates;
}

const std::vector<std::string>& ClipSevenTemplates() {
    static const std::vector<std::string> kTemplates = {
        "itap of a {}.",
        "a bad photo of the {}.",
        "a origami {}.",
        "a photo of the large {}.",
        "a {} in a video game.",
        "art of the {}.",
        "a photo of the small {}.",
    };
    return kTemplates;
}

const std::vector<std::string>& SingleSceneTemplate() {
    static const std::vector<std::string> kTemplates = {"a {} in a scene"};
    return kTemplates;
}

std::vector<std::string> ReadTemplateFile(const std::string& path) {
    std::ifstream in(path);
    if (!in) throw core::FileError(path, "file", "cannot open the template file");
    std::vector<std::string> templates;
    std::string line;
    int line_no = 0;
    while (std::getline(in, line)) {
        ++line_no;
        if (!line.empty() && line.back() == '\r') line.pop_back();
        if (line.find_first_not_of(" \t") == std::string::npos || line[0] == '#') continue;
        const size_t at = line.find("{}");
        if (at == std::string::npos || line.find("{}", at + 2) != std::string::npos) {
            throw core::FileError(path, "line " + std::to_string(line_no),
                                  "a template needs exactly one \"{}\": '" + line + "'");
        }
        templates.push_back(line);
    }
    if (templates.empty()) throw core::FileError(path, "templates", "no template in the file");
    return templates;
}

std::vector<std::string> ResolveTemplates(const std::string& spec) {
    if (spec == "single") return SingleSceneTemplate();
    if (spec == "clip7") return ClipSevenTemplates();
    if (spec == "clip80") return ClipImageNetTemplates();
    if (spec == "bare") return {"{}"};
    if (!std::filesystem::exists(spec)) {
        throw core::ConfigError("templates = '" + spec +
                                "': expected single, clip7, clip80, bare or an existing file");
    }
    return ReadTemplateFile(spec);
}

}  // namespace utto::models
