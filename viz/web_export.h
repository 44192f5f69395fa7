// Web export data: everything the offline web viewer (web/, `augscope export-web`) draws of one or
// more runs of one scene, as a JSON header plus one binary buffer of typed arrays the header points
// into. The page only places and colours what it is given: forward kinematics, contact marks and
// the exact penetration check run here, in C++, with the same functions the figures use.
//
// Conventions:
// - World frame, metres, z up. A transform is a row-major 3×4 world matrix [R | c + t − R c]
//   (se3.h's worldMatrix for the run's centroid c): M p = X.apply(p, c).
// - An array reference in the header is {"type": "f32"|"u32"|"u16"|"u8", "offset": bytes,
//   "count": elements}, with "buffer": 1 when it points into the deferred buffer; every offset is
//   a multiple of 4, the buffers are little-endian.
// - Two buffers: `binary` (data.js) holds what the first frame draws; `deferred` (contacts.js,
//   loaded after the first frame) the steps' contact marks, hidden by default and most of the
//   bytes.
// - Per step: the transform X, the phase, the weighted cost of each arrow group (NaN: robot
//   before IK), the per-point contributions (moved-point index, contribution kind, the weighted
//   vector β·(−g_q), see contribution_arrows.h), the weighted 6-D gradient of each rigid group
//   (target, valid, total; the page evaluates its motion field −(g_t + g_ω × (q − c')) at the rope
//   points), the contact marks of the rope at X (contact_marks.h) and, from IK on, the tube
//   segments the exact check calls newly penetrating.
// - Robot: per state, the world pose (3×4) of every link visual and whether the link is within
//   the collision margin; for the recorded joints (the original, shown before IK) and for each
//   augmentation's IK joints.
//
// The format is documented field by field in web/README.md.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pipeline/run_data.h"

namespace viz {

inline constexpr const char* kWebFormat = "augscope.web";
inline constexpr int kWebVersion = 2;

struct WebData {
  nlohmann::json header;
  std::string binary;    // the typed arrays the header refers to (buffer 0)
  std::string deferred;  // the steps' contact marks (buffer 1)
};

// The data of runs of one scene (core::InputError when their scenes differ, or there are no runs).
WebData webData(const std::vector<const pipeline::RunData*>& runs);

// The script the page loads: `window.AUGSCOPE_DATA = {"header": ..., "binary": "<base64>"};`.
// Every '<' in the JSON is written as \u003c, so no text in it (an example named "</script>")
// can end a script element, even if the file is inlined.
std::string webDataScript(const WebData& data);

// The script the page loads after its first frame: `window.AUGSCOPE_DEFERRED = "<base64>";`.
std::string webDeferredScript(const WebData& data);

std::string base64(const std::string& bytes);

}  // namespace viz
