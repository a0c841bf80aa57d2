#pragma once
// The page `swarm view` serves at /: one HTML document with its script and style inline (canvas
// drawing, no library, nothing fetched from another host). It reads /api/info once (again when
// the swarm leaves the field's sampled bounds) and /api/frames?from=STEP until the run is
// finished. It marks what it drew on <body> for tests and scripts: data-agents (agents drawn at
// the current step), data-frames (frames received), data-step (the step shown), data-errors
// (script errors and failed requests). docs/VIEW.md.
#include <string>

namespace swarm::view {

const std::string& page_html();

}  // namespace swarm::view
