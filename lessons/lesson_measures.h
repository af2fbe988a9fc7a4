#pragma once
// The one registry of lesson measure types: the keys a lesson file may give each type (checked
// on loading), the values each records, and the function that measures it on a step's images.
// A new measure is one entry here and its function in lesson_measures.cpp.
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "lessons/lesson.h"
#include "render/pipeline/pipeline.h"

namespace fluorosim {

// What a measure sees of the step being run.
struct MeasureContext {
  const Lesson& lesson;
  const LessonRunOptions& options;
  Pipeline& pipeline;
  const LessonState& state;
  const RenderSettings& settings;
  const Expected& rendered;               // the step's expected photons (the pipeline's render stage)
  StepRun& step;                          // its images (expected, shown) and the values recorded so far
  std::map<std::string, double>& values;  // every value recorded in the lesson so far

  void record(const std::string& name, double v);
  // A camera frame of one or more expected planes: frame offset frameOffset (the shown image is 0).
  ImageStack noisy(const ImageStack& clean, uint32_t frameOffset);
};

struct MeasureType {
  const char* type;
  std::vector<std::string> keys;     // the JSON keys a measure of this type may have
  std::vector<std::string> outputs;  // what it records beside its name: name + suffix
  std::function<void(MeasureContext&, const LessonMeasure&)> run;
};

// Every measure type, in documentation order.
const std::vector<MeasureType>& measureTypes();
// The type of that name, or null.
const MeasureType* findMeasureType(const std::string& type);
// The values a measure records: its name, then name + each output suffix.
std::vector<std::string> measureOutputs(const LessonMeasure& m);

}  // namespace fluorosim
