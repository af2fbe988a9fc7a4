#!/usr/bin/env python3
"""Every hand-built control of the app has a tooltip (issue 23: "tooltips with units on every control").

In app/gui/panels/*.cpp and app/gui/views/*.cpp each ImGui input, drag, slider, checkbox, radio button, combo and
button call must be followed by a tooltip call (tooltip(...), schemaTooltipOnHover(...), ImGui::SetTooltip(...)
or ImGui::BeginTooltip()) before the next widget (a control, a Selectable or a MenuItem) or the end of the
function. Comments and string literals are ignored. Usage: check_tooltips.py REPO_ROOT; prints each offender as
FILE:LINE: CALL and exits 1 when there is one.
"""
import glob
import os
import re
import sys

CONTROL = re.compile(
    r"\bImGui::(Button|SmallButton|Checkbox|RadioButton|Combo|BeginCombo|(?:Slider|Drag|Input)\w*)\s*\(")
OTHER_WIDGET = re.compile(r"\bImGui::(Selectable|MenuItem|BeginMenu)\s*\(")
TOOLTIP = re.compile(r"\b(tooltip|schemaTooltipOnHover|ImGui::SetTooltip|ImGui::BeginTooltip)\s*\(")
FUNCTION_END = re.compile(r"^\}", re.M)


def blank_comments_and_strings(text):
    """text with comments and string/char literals replaced by spaces (line breaks kept)."""
    pattern = re.compile(r'//[^\n]*|/\*.*?\*/|"(?:\\.|[^"\\\n])*"|\'(?:\\.|[^\'\\\n])*\'', re.S)
    return pattern.sub(lambda m: re.sub(r"[^\n]", " ", m.group(0)), text)


def offenders(source):
    """(line, call) of each control in source (C++ text) without a tooltip before the next widget."""
    text = blank_comments_and_strings(source)
    bounds = sorted([m.start() for m in CONTROL.finditer(text)] + [m.start() for m in OTHER_WIDGET.finditer(text)] +
                    [m.start() for m in FUNCTION_END.finditer(text)] + [len(text)])
    tips = [m.start() for m in TOOLTIP.finditer(text)]
    found = []
    for m in CONTROL.finditer(text):
        end = next(b for b in bounds if b > m.start())
        if not any(m.start() < t < end for t in tips):
            found.append((text.count("\n", 0, m.start()) + 1, m.group(1)))
    return found


SELF_TEST = """void f() {
  ImGui::Checkbox("a", &a);  // ImGui::Button("in a comment") is no widget
  tooltip("what a does");
  if (ImGui::Button("b")) go();
  ImGui::SameLine();
  if (ImGui::BeginCombo("c", "ImGui::SetTooltip(")) {
    ImGui::Selectable("x", true);
    ImGui::SetTooltip("the item's tip is not the combo's");
  }
  ImGui::DragFloat("d", &d);
}
void g() {
  schemaTooltipOnHover(key);
}
"""


def self_test():
    """The checker finds exactly the controls of SELF_TEST that lack a tooltip (b, c and d)."""
    found = offenders(SELF_TEST)
    expected = [(4, "Button"), (6, "BeginCombo"), (10, "DragFloat")]
    if found != expected:
        print(f"check_tooltips self-test: found {found}, expected {expected}")
        return 1
    return 0


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else "."
    if self_test():
        return 1
    files = sorted(glob.glob(os.path.join(root, "app/gui/panels/*.cpp")) +
                   glob.glob(os.path.join(root, "app/gui/views/*.cpp")))
    if not files:
        print(f"check_tooltips: no app/gui/panels or app/gui/views sources under {root}")
        return 1
    bad = 0
    for f in files:
        for line, call in offenders(open(f, encoding="utf-8").read()):
            print(f"{os.path.relpath(f, root)}:{line}: ImGui::{call} has no tooltip")
            bad += 1
    print(f"check_tooltips: {bad} controls without a tooltip in {len(files)} files")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())
