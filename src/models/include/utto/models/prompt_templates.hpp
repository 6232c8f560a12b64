#pragma once
// Prompt templates for class names. The lists are CLIP's (Radford et al. 2021, openai/CLIP
// notebooks/Prompt_Engineering_for_ImageNet.ipynb: the 80 ImageNet templates and the 7 chosen
// from them) and the single template "a {} in a scene" of OpenScene, Mosaic3D and SAS.

#include <string>
#include <vector>

namespace utto::models {

/// CLIP's 80 ImageNet prompt templates, in the notebook's order.
const std::vector<std::string>& ClipImageNetTemplates();
/// CLIP's 7-template subset of the 80.
const std::vector<std::string>& ClipSevenTemplates();
/// The single OpenScene template {"a {} in a scene"}.
const std::vector<std::string>& SingleSceneTemplate();

/// Reads templates from a file: one per line, "{}" marks the name; blank lines and lines
/// starting with '#' are skipped. Throws FileError on a line without exactly one "{}".
std::vector<std::string> ReadTemplateFile(const std::string& path);

/// "single", "clip7", "clip80", "bare" ({"{}"}) or a template file path.
std::vector<std::string> ResolveTemplates(const std::string& spec);

}  // namespace utto::models
