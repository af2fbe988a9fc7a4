#pragma once
// Small ImGui helpers of the app: an editor for a JSON object driven by the scene schema's
// key table (render/scene/scene_schema.h: keys, choices, ranges, tooltips), and a minimal file-path dialog.
#include <string>
#include <vector>

#include "render/base/json_util.h"
#include "render/base/schema.h"

namespace fluorosim::app {

// Edits obj's keys in place (numbers, integers, booleans, strings with the schema's choices,
// number arrays), with schema's ranges as the controls' bounds and its description, unit and
// default as each control's tooltip; `fixed` keys are skipped (e.g. "type", "model"); absent
// keys of schema can be added as JSON text (keys obj has that schema lacks are shown, to be
// removed). schema: the object's view (schemaView(id, obj)). Returns true when obj changed;
// *active is set while a widget is being dragged/typed (for merging undo steps).
bool editJsonObject(const char* id, Json& obj, const SchemaObject& schema, const std::vector<std::string>& fixed,
                    bool* active);

// The key's schema tooltip (description, unit, default, range) while the last item is hovered.
void schemaTooltipOnHover(const SchemaKey& key);
// text as the tooltip while the last item is hovered, also when it is disabled: what an app-only control does and
// its unit (scripts/check_tooltips.py: every control of app/gui/panels and app/gui/views has one).
void tooltip(const std::string& text);

// A file dialog as a modal popup: open with openFileDialog, then call fileDialog every
// frame; it returns true once with the chosen path (or sets cancelled).
struct FileDialog {
  std::string title, directory, fileName;
  std::vector<std::string> extensions;  // lower case without the dot; empty: all
  bool saving = false;
  int purpose = 0;  // the caller's tag
  bool requestOpen = false;
  bool cancelled = false;  // set when the user pressed Cancel (cleared by openFileDialog)
};
void openFileDialog(FileDialog& d, const std::string& title, int purpose, bool saving,
                    const std::vector<std::string>& extensions, const std::string& suggestedName = "");
bool fileDialog(FileDialog& d, std::string& chosenPath);

// Lower-case extension of a path without the dot ("" if none).
std::string fileExtension(const std::string& path);

}  // namespace fluorosim::app
