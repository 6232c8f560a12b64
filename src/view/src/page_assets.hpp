#pragma once
// The files embedded at build time (src/view/assets and three.js from web/node_modules).

#include <string_view>

namespace utto::view {

std::string_view PageTemplate();         ///< src/view/assets/view.html
std::string_view PageScript();           ///< src/view/assets/view.js
std::string_view ThreeModule();          ///< three.module.min.js; empty when not installed
std::string_view OrbitControlsModule();  ///< OrbitControls.js; empty when not installed
std::string_view ThreeVersion();         ///< three's package version, empty when not installed

}  // namespace utto::view
