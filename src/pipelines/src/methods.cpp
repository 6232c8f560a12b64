#include "utto/pipelines/methods.hpp"

#include "utto/core/error.hpp"

namespace utto::pipelines {

void MethodRegistry::Register(Method method) {
    if (method.name.empty() || method.name.find_first_of("/ \t,") != std::string::npos ||
        method.name[0] == '.' || method.name[0] == '_') {
        throw Error("method name '" + method.name +
                    "': must be non-empty, without '/', ',' or spaces, "
                    "and not start with '.' or '_'");
    }
    if (!method.run) throw Error("method " + method.name + ": no function");
    for (const auto& m : methods_) {
        if (m.name == method.name) throw Error("method " + method.name + " is registered twice");
    }
    methods_.push_back(std::move(method));
}

const Method& MethodRegistry::Find(const std::string& name) const {
    for (const auto& m : methods_) {
        if (m.name == name) return m;
    }
    std::string known;
    for (const auto& m : methods_) known += (known.empty() ? "" : ", ") + m.name;
    throw ConfigError("--methods: unknown method '" + name +
                      "' (registered: " + (known.empty() ? "none" : known) + ")");
}

std::vector<std::string> MethodRegistry::Names() const {
    std::vector<std::string> names;
    for (const auto& m : methods_) names.push_back(m.name);
    return names;
}

MethodRegistry BuiltinMethods() {
    MethodRegistry registry;
    // The pipeline stages register here as they land: refine, segment, reconstruct.
    return registry;
}

}  // namespace utto::pipelines
