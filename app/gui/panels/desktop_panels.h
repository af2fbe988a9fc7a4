#pragma once
// The desktop habits' windows: Save figure's options, Help's keyboard shortcuts and primer, and the Add mesh
// dialog. Each a function of the state it draws (panels.h style); the app carries out what they ask.
#include <string>
#include <vector>

#include "app/gui/figure.h"
#include "app/gui/state/help.h"
#include "app/gui/state/mesh_dialog.h"

namespace fluorosim::app {

// File > Save figure: width, scale bar, profile, annotations and title; true when "Save as PNG..." was pressed.
bool figureWindow(FigureOptions& options, bool& open, bool haveImage, bool haveProfile);
// Help > Keyboard shortcuts.
void shortcutsWindow(bool& open);
// Help > Primer: the sections and a button per lesson linked; returns the lesson to open ("" : none).
// lessons: the lessons folder's names (a link to one not there is shown disabled).
std::string primerWindow(bool& open, const Primer& primer, const std::vector<std::string>& lessons);
// The Add mesh dialog (while d.open): extent, triangles, closed and manifold, scale or fit to N µm; true when Add
// was pressed with nothing in the way (meshDialogProblem).
bool meshDialogWindow(MeshDialogState& d);

}  // namespace fluorosim::app
