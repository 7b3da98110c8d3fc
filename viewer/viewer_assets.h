#pragma once
// The viewer page's script and style sheet, compiled into mambosim (viewer/CMakeLists.txt bundles
// viewer/src with three.js and uPlot from npm at build time and embeds the result).

#include <string_view>

namespace mambosim::app {

/// False when the build could not bundle the viewer (no npm, or the npm registry unreachable).
bool ViewerAssetsAvailable();
/// Why not, for the error `mambosim view` gives then; empty when available.
std::string_view ViewerAssetsMissingReason();
/// The bundled script (ASCII; contains no "</script").
std::string_view ViewerScript();
/// The bundled style sheet.
std::string_view ViewerStyle();

}  // namespace mambosim::app
