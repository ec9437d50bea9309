// The charting library of the HTML reports, compiled in at build time
// (CMake embeds plotly.js's cartesian bundle from web/node_modules), so that
// a report is one file that opens without a network.
#pragma once

#include <string>
#include <string_view>

namespace bifctl {

// The minified plotly.js source (the cartesian bundle).
const std::string& PlotlyLibrary();
// Its version, from its package.json ("unknown" if that was missing).
std::string_view PlotlyVersion();

}  // namespace bifctl
