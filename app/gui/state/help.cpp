#include "app/gui/state/help.h"

#include <utility>

namespace fluorosim::app {

const char* embeddedPrimer();  // primer_embedded.cpp, written at build time from docs/primer.md

const std::vector<Shortcut>& keyboardShortcuts() {
  // Keys: App::handleKeys (app_actions.cpp); mouse: views/view3d_panel.cpp, views/image_view.cpp, gui_widgets.cpp.
  static const std::vector<Shortcut> s{
      {"Ctrl+O", "open a scene", "anywhere"},
      {"Ctrl+S", "save the scene (asks for a file when it has none)", "anywhere"},
      {"Ctrl+Z", "undo the last edit", "anywhere"},
      {"Ctrl+Y or Ctrl+Shift+Z", "redo", "anywhere"},
      {"W or PgUp", "focal plane up one step", "anywhere"},
      {"S or PgDn", "focal plane down one step", "anywhere"},
      {"Space", "play or stop the z sweep", "anywhere"},
      {"R", "reset the 3D view", "anywhere"},
      {"Delete", "delete the selected specimen", "anywhere"},
      {"F1", "this list (Help > Keyboard shortcuts)", "anywhere"},
      {"left drag", "orbit", "3D view"},
      {"right or middle drag", "pan", "3D view"},
      {"wheel", "zoom", "3D view"},
      {"double-click", "reset the view", "3D view"},
      {"wheel", "zoom about the cursor", "image view"},
      {"left or right drag", "pan (left drag draws the line while profile is ticked)", "image view"},
      {"hover", "x, y (µm), value and SNR of the pixel", "image view"},
      {"double-click a file, or Enter", "choose it", "file dialog (the app's own)"},
      {"drop a file", "a .json opens, a mesh is added (Add mesh dialog), a .tif loads as the experiment", "window"},
  };
  return s;
}

const std::string& primerMarkdown() {
  static const std::string text = embeddedPrimer();
  return text;
}

std::string primerPlainText(const std::string& md) {
  static const std::vector<std::pair<std::string, std::string>> spelled{
      {"λ", "lambda"}, {"σ", "sigma"}, {"π", "pi"}, {"√", "sqrt"},   {"≈", "~"},    {"≤", "<="}, {"≥", ">="},
      {"−", "-"},      {"→", "->"},    {"≪", "<<"}, {"″", "\""},     {"′", "'"},    {"–", "-"},  {"—", "-"},
      {"’", "'"},      {"“", "\""},    {"”", "\""}, {"Δ", "delta "}, {"θ", "theta"}};
  std::string out;
  for (size_t i = 0; i < md.size();) {
    const char c = md[i];
    if (c == '[') {  // [text](target) -> text
      size_t close = md.find("](", i);
      size_t end = close == std::string::npos ? close : md.find(')', close);
      if (end != std::string::npos) {
        out += primerPlainText(md.substr(i + 1, close - i - 1));
        i = end + 1;
        continue;
      }
    }
    if (c == '`' || c == '*') {  // code and emphasis marks
      ++i;
      continue;
    }
    const unsigned char u = static_cast<unsigned char>(c);
    if (u < 0x80) {
      out += c, ++i;
      continue;
    }
    bool done = false;
    for (const auto& [from, to] : spelled)
      if (md.compare(i, from.size(), from) == 0) {
        out += to, i += from.size(), done = true;
        break;
      }
    if (done) continue;
    size_t len = u >= 0xF0 ? 4 : u >= 0xE0 ? 3 : u >= 0xC0 ? 2 : 1;
    // Two-byte sequences C2 and C3 are Latin-1 (U+0080 to U+00FF): the default font has them.
    if (len == 2 && (u == 0xC2 || u == 0xC3))
      out += md.substr(i, 2);
    else
      out += '?';
    i += len;
  }
  return out;
}

Primer parsePrimer(const std::string& md) {
  Primer p;
  std::string para;
  auto flush = [&] {
    if (para.empty()) return;
    if (p.sections.empty()) p.sections.push_back({});
    p.sections.back().paragraphs.push_back(primerPlainText(para));
    para.clear();
  };
  size_t start = 0;
  while (start < md.size()) {
    size_t end = md.find('\n', start);
    if (end == std::string::npos) end = md.size();
    std::string line = md.substr(start, end - start);
    start = end + 1;
    if (line.rfind("# ", 0) == 0) {
      flush();
      p.title = primerPlainText(line.substr(2));
      continue;
    }
    if (line.rfind("## ", 0) == 0) {
      flush();
      p.sections.push_back({primerPlainText(line.substr(3)), {}, {}});
      continue;
    }
    // Lesson links anywhere in the line: [text](../lessons/NAME.json)
    for (size_t at = line.find("](../lessons/"); at != std::string::npos; at = line.find("](../lessons/", at + 1)) {
      size_t open = line.rfind('[', at), close = line.find(".json)", at);
      if (open == std::string::npos || close == std::string::npos) continue;
      if (p.sections.empty()) p.sections.push_back({});
      const size_t nameAt = at + 13;
      p.sections.back().lessons.push_back(
          {line.substr(nameAt, close - nameAt), primerPlainText(line.substr(open + 1, at - open - 1))});
    }
    const bool listItem = line.rfind("- ", 0) == 0;
    if (line.empty() || listItem) flush();
    const size_t text = line.find_first_not_of(' ');  // a list item's continuation lines are indented
    if (text != std::string::npos) para += (para.empty() ? "" : " ") + line.substr(text);
  }
  flush();
  return p;
}

}  // namespace fluorosim::app
