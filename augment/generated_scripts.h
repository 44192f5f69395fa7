// Generated scripts: recording scripts (augment/recording_script.h) placed relative to the parts
// of a generated engine bay (augment/engine_bay_layout.h), one per category of the bundled
// recordings: rope draped over the engine top or the alternator, lying on the platform (dragged,
// or pushed together), hanging free in front of the engine or above its lift tabs, snagged on the
// pulley or the tank's filler tube, pulled through the tunnel under the engine.
//
// Every initial rope is a polyline exactly as long as the rope (0.8 m), so the grippers start at
// its ends; waypoints are gripper moves of 2 to 20 cm. A draw is kept only when scriptProblem()
// finds nothing wrong (the rope clear of the parts by the solids' exact distances, grippers in
// the robot's reach and clear of the parts, grippers never farther apart than the rope allows);
// otherwise the next sub-draw is tried, a bounded number of times.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "augment/engine_bay_layout.h"
#include "augment/recording_script.h"

namespace augment {

// The script names (also the recordings' names), in the order a scene lists them.
const std::vector<std::string>& generatedScriptNames();

// Draws script `name` for the bay. Draw 0 is the scene's own; draws 1, 2, ... are redraws (what
// `augscope generate-scene` tries after the simulator rejected a draw). Each draw is a pure
// function of (scene_seed, name, draw). Empty when no sub-draw passes scriptProblem(); then
// `problem` (when given) receives the last sub-draw's problem.
std::optional<RecordingScript> generateScript(const EngineBayLayout& layout,
                                              const std::vector<BayPart>& parts,
                                              std::uint64_t scene_seed, const std::string& name,
                                              int draw, std::string* problem = nullptr);

// Empty when the script is plausible in the bay, else the first thing wrong with it.
std::string scriptProblem(const RecordingScript& script, const std::vector<BayPart>& parts);

// The script file's JSON (the keys loadRecordingScript reads), `scene` as given.
nlohmann::ordered_json scriptJson(const RecordingScript& script, const std::string& scene_ref);

}  // namespace augment
