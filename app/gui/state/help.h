#pragma once
// The Help menu's content (window-less): every keyboard and mouse shortcut the app has, and the student primer,
// docs/primer.md, embedded at build time (one source of truth for the docs and the app) and split into sections,
// each with the lessons it links to.
#include <string>
#include <vector>

namespace fluorosim::app {

struct Shortcut {
  std::string keys;    // "Ctrl+S", "W or PgUp", "drag"
  std::string action;  // what it does
  std::string where;   // "anywhere", "3D view", "image view", "file dialog"
};
// In the order Help > Keyboard shortcuts lists them.
const std::vector<Shortcut>& keyboardShortcuts();

// docs/primer.md as built into the app.
const std::string& primerMarkdown();

struct PrimerLesson {
  std::string name;  // the lesson's file name without .json (lessons/NAME.json)
  std::string text;  // the link's text
};
struct PrimerSection {
  std::string title;                    // the "## " heading
  std::vector<std::string> paragraphs;  // plain text for the app (see primerPlainText)
  std::vector<PrimerLesson> lessons;    // every link to ../lessons/NAME.json in the section, in order
};
// The page's title (the "# " heading) and its sections; text before the first section goes to a section
// with an empty title.
struct Primer {
  std::string title;
  std::vector<PrimerSection> sections;
};
Primer parsePrimer(const std::string& markdown);

// A markdown line as the app's font shows it: links become their text, ` and * marks go, and
// characters outside Latin-1 (the default ImGui font's range) are spelled out: λ lambda, σ sigma, π pi,
// √ sqrt, ≈ ~, ≤ <=, ≥ >=, − -, → ->, ≪ <<, ″ and ′ as quotes; any other becomes '?'.
std::string primerPlainText(const std::string& markdownLine);

}  // namespace fluorosim::app
