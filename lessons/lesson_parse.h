#pragma once
// Lesson-file pieces shared by the parser (lesson.cpp) and the tasks and answers (lesson_task.cpp); not for
// other modules.
#include <functional>
#include <string>
#include <vector>

#include "lessons/lesson.h"

namespace fluorosim::lesson_detail {

// As JsonNode::requireObject, for a key list held in a table.
void requireKeys(const JsonNode& n, const std::vector<std::string>& allowed);
// An expectation ({"value", "min", ...}); names are checked by the caller.
LessonExpect parseExpect(const JsonNode& n);
// One expectation against the values measured so far (NaN never passes).
CheckResult evaluateExpect(const LessonExpect& e, const std::map<std::string, double>& values);
// A step's set (or a task solution's): its keys and their types.
void validateSet(const JsonNode& n);
// Applies a validated set to a state (the scene JSON is re-parsed by the caller).
void applySet(LessonState& st, const JsonNode& set);

// Called with each measured value name a step's task or answer reads, and the node that names it.
using NeedDefined = std::function<void(const JsonNode&, const std::string&)>;
// A step's "task".
LessonTask parseTask(const JsonNode& n, const NeedDefined& needDefined);
// A step's answer keys ("choices" + "answer", "answer_number", "answer_text", "because"), Kind::None when none.
LessonAnswer parseAnswer(const JsonNode& step, const NeedDefined& needDefined);

}  // namespace fluorosim::lesson_detail
