// Tasks and answers of lesson steps (docs/lessons.md): parsing, conditions on the student's state, the state a
// task sees, and checking typed or chosen answers.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "lessons/lesson.h"
#include "lessons/lesson_parse.h"
#include "render/base/error.h"
#include "render/engine/factory.h"

namespace fluorosim {

namespace {

std::string fmt(double v) {
  char b[64];
  std::snprintf(b, sizeof b, "%.4g", v);
  return b;
}

// min, max, equals + tolerance of a scene or numeric display leaf.
void parseNumericComparison(const JsonNode& n, LessonCondition& c) {
  if (n.has("min")) c.min = n["min"].number();
  if (n.has("max")) c.max = n["max"].number();
  if (n.has("equals")) c.equals = n["equals"].number();
  if (n.has("tolerance")) {
    if (c.equals.is_null()) n["tolerance"].fail("tolerance goes with equals");
    c.tolerance = n["tolerance"].nonNegative();
  }
  if (!c.min && !c.max && c.equals.is_null()) n.fail("a condition needs min, max or equals");
}

LessonCondition parseCondition(const JsonNode& n, const lesson_detail::NeedDefined& needDefined) {
  if (!n.value().is_object()) n.expected("an object (a condition: all, any, scene, display or value)");
  LessonCondition c;
  c.path = n.path();
  if (n.has("all") || n.has("any")) {
    const char* key = n.has("all") ? "all" : "any";
    n.requireObject({key});
    c.kind = n.has("all") ? LessonCondition::Kind::All : LessonCondition::Kind::Any;
    JsonNode parts = n[key];
    parts.requireArray();
    if (parts.size() == 0) parts.fail("give at least one condition");
    for (size_t i = 0; i < parts.size(); ++i) c.parts.push_back(parseCondition(parts[i], needDefined));
  } else if (n.has("scene")) {
    n.requireObject({"scene", "min", "max", "equals", "tolerance"});
    c.kind = LessonCondition::Kind::Scene;
    c.key = n["scene"].string();
    if (c.key.empty()) n["scene"].expected("a scene key path (\"focus.z_um\")");
    parseNumericComparison(n, c);
  } else if (n.has("display")) {
    c.kind = LessonCondition::Kind::Display;
    c.key = n["display"].oneOf({"noise", "algorithm", "density_scale"});
    if (c.key == "density_scale") {
      n.requireObject({"display", "min", "max", "equals", "tolerance"});
      parseNumericComparison(n, c);
    } else {
      n.requireObject({"display", "equals"});
      c.equals = c.key == "noise" ? Json(n["equals"].boolean()) : Json(n["equals"].string());
      if (c.key == "algorithm") {
        const auto& names = algorithmNames();
        if (std::find(names.begin(), names.end(), c.equals.get<std::string>()) == names.end())
          n["equals"].expected("an algorithm name");
      }
    }
  } else if (n.has("value")) {
    c.kind = LessonCondition::Kind::Value;
    c.expect = lesson_detail::parseExpect(n);
    needDefined(n["value"], c.expect.value);
    if (!c.expect.lessThan.empty()) needDefined(n["less_than"], c.expect.lessThan);
    if (!c.expect.greaterThan.empty()) needDefined(n["greater_than"], c.expect.greaterThan);
  } else {
    n.fail("a condition needs one of all, any, scene, display or value");
  }
  return c;
}

bool readsOnlyValues(const LessonCondition& c) {
  if (c.kind == LessonCondition::Kind::Scene || c.kind == LessonCondition::Kind::Display) return false;
  for (const auto& p : c.parts)
    if (!readsOnlyValues(p)) return false;
  return true;
}

bool compareNumber(const LessonCondition& c, double v, std::string& cond) {
  bool ok = std::isfinite(v);
  if (c.min) ok = ok && v >= *c.min, cond += " >= " + fmt(*c.min);
  if (c.max) ok = ok && v <= *c.max, cond += (cond.empty() ? "" : " and") + std::string(" <= ") + fmt(*c.max);
  if (c.equals.is_number()) {
    double e = c.equals.get<double>();
    ok = ok && std::fabs(v - e) <= c.tolerance;
    cond += " = " + fmt(e) + (c.tolerance > 0 ? " ± " + fmt(c.tolerance) : "");
  }
  return ok;
}

std::string lower(std::string s) {
  for (char& ch : s) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return s;
}

std::string trimmed(const std::string& s) {
  size_t a = s.find_first_not_of(" \t\r\n"), b = s.find_last_not_of(" \t\r\n");
  return a == std::string::npos ? "" : s.substr(a, b - a + 1);
}

}  // namespace

// One expectation of a step against the values measured so far.
CheckResult lesson_detail::evaluateExpect(const LessonExpect& e, const std::map<std::string, double>& values) {
  CheckResult c;
  c.why = e.why;
  auto get = [&](const std::string& n) {
    auto it = values.find(n);
    return it == values.end() ? NAN : it->second;
  };
  double v = get(e.value);
  char buf[256];
  std::string cond;
  bool ok = std::isfinite(v) || (v == INFINITY && (e.min || !e.greaterThan.empty()));
  auto fmt = [&](double d) {
    std::snprintf(buf, sizeof buf, "%.4g", d);
    return std::string(buf);
  };
  if (e.min) {
    ok = ok && v >= *e.min;
    cond += " >= " + fmt(*e.min);
  }
  if (e.max) {
    ok = ok && v <= *e.max;
    cond += (cond.empty() ? "" : " and") + std::string(" <= ") + fmt(*e.max);
  }
  if (e.equals) {
    ok = ok && std::fabs(v - *e.equals) <= e.tolerance;
    cond += " = " + fmt(*e.equals) + (e.tolerance > 0 ? " ± " + fmt(e.tolerance) : "");
  }
  auto scaled = [&](const std::string& other) {
    return (e.factor != 1 ? fmt(e.factor) + " × " : "") + other + " (" + fmt(e.factor * get(other)) + ")";
  };
  if (!e.lessThan.empty()) {
    ok = ok && v < e.factor * get(e.lessThan);
    cond += " < " + scaled(e.lessThan);
  }
  if (!e.greaterThan.empty()) {
    ok = ok && v > e.factor * get(e.greaterThan);
    cond += " > " + scaled(e.greaterThan);
  }
  c.passed = ok;
  c.description = e.value + " = " + fmt(v) + " (expected" + cond + ")";
  return c;
}

LessonTask lesson_detail::parseTask(const JsonNode& n, const NeedDefined& needDefined) {
  n.requireObject({"text", "condition", "image", "solution"});
  LessonTask t;
  t.path = n.path();
  t.text = n["text"].string();
  for (const auto& name : lessonTextPlaceholders(t.text)) needDefined(n["text"], name);
  t.condition = parseCondition(n["condition"], needDefined);
  if (n.has("image")) t.stack = n["image"].oneOf({"plane", "stack"}) == "stack";
  JsonNode sol = n["solution"];
  sol.requireObject({"set"});
  validateSet(sol["set"]);
  t.solutionSet = sol["set"].value();
  return t;
}

LessonAnswer lesson_detail::parseAnswer(const JsonNode& s, const NeedDefined& needDefined) {
  LessonAnswer a;
  const int kinds = (s.has("choices") || s.has("answer")) + s.has("answer_number") + s.has("answer_text");
  if (kinds == 0) {
    if (s.has("because")) s["because"].fail("because goes with an answer (answer, answer_number or answer_text)");
    return a;
  }
  if (kinds > 1) s.fail("give one answer: choices with answer, answer_number or answer_text");
  if (!s.has("question")) s.fail("an answer needs a question");
  a.path = s.path();
  if (s.has("choices") || s.has("answer")) {
    a.kind = LessonAnswer::Kind::Choice;
    JsonNode ch = s["choices"];
    ch.requireArray();
    if (ch.size() < 2) ch.fail("give at least two choices");
    for (size_t i = 0; i < ch.size(); ++i) a.choices.push_back(ch[i].string());
    long long k = s["answer"].integer();
    if (k < 0 || k >= static_cast<long long>(a.choices.size()))
      s["answer"].expected("the index of the right choice, from 0 to " + std::to_string(a.choices.size() - 1));
    a.choice = static_cast<int>(k);
  } else if (s.has("answer_number")) {
    a.kind = LessonAnswer::Kind::Number;
    JsonNode n = s["answer_number"];
    n.requireObject({"value", "tolerance"});
    if (n["value"].value().is_string()) {
      a.numberName = n["value"].string();
      needDefined(n["value"], a.numberName);
    } else {
      a.number = n["value"].number();
    }
    a.tolerance = n["tolerance"].nonNegative();
  } else {
    a.kind = LessonAnswer::Kind::Text;
    JsonNode t = s["answer_text"];
    if (t.value().is_string()) {
      a.texts.push_back(t.string());
    } else {
      t.requireArray();
      for (size_t i = 0; i < t.size(); ++i) a.texts.push_back(t[i].string());
    }
    if (a.texts.empty() || trimmed(a.texts[0]).empty()) t.expected("the accepted answers (non-empty strings)");
  }
  if (s.has("because")) {
    a.because = parseCondition(s["because"], needDefined);
    if (!readsOnlyValues(*a.because)) s["because"].fail("because reads measured values only (value conditions)");
  }
  return a;
}

bool conditionMet(const LessonCondition& c, const TaskState& st, std::string* report) {
  using K = LessonCondition::Kind;
  std::string r, cond;
  bool ok = false;
  if (c.kind == K::All || c.kind == K::Any) {
    ok = c.kind == K::All;
    for (const auto& p : c.parts) {
      std::string pr;
      bool met = conditionMet(p, st, &pr);
      ok = c.kind == K::All ? ok && met : ok || met;
      r += (r.empty() ? "" : c.kind == K::All ? "; and " : "; or ") + pr;
    }
    if (c.parts.size() > 1) r = "(" + r + ")";
  } else if (c.kind == K::Value) {
    CheckResult e = lesson_detail::evaluateExpect(c.expect, st.values);
    ok = e.passed;
    r = e.description;
  } else if (c.kind == K::Display && c.key != "density_scale") {
    Json have = c.key == "noise" ? Json(st.noise) : Json(st.algorithm);
    ok = have == c.equals;
    r = c.key + " = " + (have.is_string() ? have.get<std::string>() : have.dump()) + " (expected " +
        (c.equals.is_string() ? c.equals.get<std::string>() : c.equals.dump()) + ")";
  } else {
    double v = NAN;
    std::string absent;
    if (c.kind == K::Display) {
      v = st.densityScale;
    } else {
      try {
        v = jsonPathNumber(st.sceneJson, c.key, "scene");
      } catch (const Error& e) {
        absent = std::string(" (") + e.what() + ")";
      }
    }
    ok = compareNumber(c, v, cond);
    r = c.key + " = " + (absent.empty() ? fmt(v) : "absent" + absent) + " (expected" + cond + ")";
  }
  if (report) *report = r;
  return ok;
}

std::vector<std::string> conditionValues(const LessonCondition& c) {
  std::vector<std::string> out;
  if (c.kind == LessonCondition::Kind::Value) out.push_back(c.expect.value);
  for (const auto& p : c.parts)
    for (auto& n : conditionValues(p)) out.push_back(std::move(n));
  return out;
}

LessonState taskStudentState(const Lesson& lesson, const LessonState& state, bool stack) {
  LessonState out = state;
  out.sceneJson = lessonStepSceneJson(state);
  out.densityScale = 1;
  const std::string where = lesson.file + " (the student's scene)";
  out.scene = parseScene(out.sceneJson, where, lesson.baseDir);
  if (!stack) {
    out.sceneJson["focus"] = Json{{"z_um", out.scene.focusZUm.empty() ? 0.0 : out.scene.focusZUm.front()}};
    out.scene = parseScene(out.sceneJson, where, lesson.baseDir);
  }
  out.scene.imageModel = state.scene.imageModel;  // a runner's --image-model stays
  return out;
}

bool answerIsRight(const LessonAnswer& a, const std::string& given, const std::map<std::string, double>& values) {
  const std::string g = trimmed(given);
  if (a.kind == LessonAnswer::Kind::Choice) return g == std::to_string(a.choice);
  if (a.kind == LessonAnswer::Kind::Text) {
    for (const auto& t : a.texts)
      if (lower(trimmed(t)) == lower(g)) return true;
    return false;
  }
  if (a.kind != LessonAnswer::Kind::Number) return false;
  char* end = nullptr;
  const double x = std::strtod(g.c_str(), &end);
  if (end == g.c_str()) return false;
  double v = a.number;
  if (!a.numberName.empty()) {
    auto it = values.find(a.numberName);
    if (it == values.end()) return false;
    v = it->second;
  }
  return std::isfinite(x) && std::fabs(x - v) <= a.tolerance;
}

std::string answerShown(const LessonAnswer& a, const std::map<std::string, double>& values) {
  switch (a.kind) {
    case LessonAnswer::Kind::Choice:
      return a.choices[static_cast<size_t>(a.choice)];
    case LessonAnswer::Kind::Text:
      return a.texts.front();
    case LessonAnswer::Kind::Number: {
      auto it = a.numberName.empty() ? values.end() : values.find(a.numberName);
      if (!a.numberName.empty() && it == values.end()) return "(not measured)";
      std::map<std::string, double> v{{"v", it == values.end() ? a.number : it->second}, {"t", a.tolerance}};
      return fillLessonText(a.tolerance > 0 ? "{v} ± {t}" : "{v}", v);
    }
    case LessonAnswer::Kind::None:
      break;
  }
  return "";
}

}  // namespace fluorosim
