#pragma once
// Asks the scene parsers themselves which keys and choices an object accepts, so the
// app's editors pick up new geometry types, PSF models and camera keys by name with no
// app change. Works from the parsers' error messages ("known keys here: ...",
// "expected one of ..."); returns {} when a message does not have that shape.
#include <functional>
#include <string>
#include <vector>

#include "render/base/json_util.h"

namespace fluorosim::app {

// Validates one JSON object the way the scene does (throws Error).
using ObjectParser = std::function<void(const Json&)>;

// The parsers of the scene's sub-objects (base dir "." for relative files).
ObjectParser geometryParser();
ObjectParser psfParser();
ObjectParser cameraParser();
ObjectParser labelingParser();

// The keys `parse` accepts in obj (obj as it stands, e.g. with its "type" or "model" set).
std::vector<std::string> probeKeys(const ObjectParser& parse, const Json& obj);

// The string values `parse` accepts for obj[key].
std::vector<std::string> probeChoices(const ObjectParser& parse, const Json& obj, const std::string& key);

// The error parse gives for obj ("" when it is valid).
std::string parseError(const ObjectParser& parse, const Json& obj);

}  // namespace fluorosim::app
