#pragma once
// Lessons (docs/lessons.md): a scene plus scripted steps. A step changes what is
// shown (focal plane, algorithm, density, noise, PSF, camera, specimens, line
// profile, 3D view), shows text, may ask a question, and measures the rendered
// images; expectations on the measured values make up the lesson's check. Text
// quotes measured values through "{name}" placeholders, so no figure is typed by hand.
#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "render/analysis/analysis.h"
#include "render/base/image.h"
#include "render/base/json_util.h"
#include "render/pipeline/pipeline.h"
#include "render/scene/scene.h"

namespace fluorosim {

// The app's 3D view of the specimens (stored for the app; the checker ignores it).
struct ViewSpec {
  double azimuthDeg = 30, elevationDeg = 30, distanceUm = 0;  // 0: fit the scene
};

// One measurement of a step: type and its keys as written (validated at parse time).
struct LessonMeasure {
  std::string name, type;
  Json params = Json::object();
  std::string path;  // key path in the lesson file, for messages
};

// A condition on a measured value: value in [min, max], |value - equals| <= tolerance,
// value < other (less_than) or value > other (greater_than), other scaled by factor.
struct LessonExpect {
  std::string value;
  std::optional<double> min, max, equals;
  double tolerance = 0;
  std::string lessThan, greaterThan;
  double factor = 1;
  std::string why;   // the phenomenon this condition stands for
  std::string path;  // key path in the lesson file
};

// A condition on the student's state (docs/lessons.md, "task"): a leaf compares one quantity, a numeric scene
// key path ("scene": "psf.pinhole_au"), a display setting ("display": noise, algorithm, density_scale) or a
// measured value ("value", with every comparison of LessonExpect); all / any combine conditions.
struct LessonCondition {
  enum class Kind { All, Any, Scene, Display, Value } kind = Kind::Value;
  std::vector<LessonCondition> parts;  // all, any
  std::string key;                     // the scene key path or the display setting
  std::optional<double> min, max;
  Json equals;  // null: none; a number (with tolerance), true/false (noise) or a name (algorithm)
  double tolerance = 0;
  LessonExpect expect;  // Value
  std::string path;     // key path in the lesson file
};

// Something the student does, recognised by the app when the state meets the condition. The checker applies
// the solution's set (the grammar of a step's set) and requires the condition met there and not at the start.
struct LessonTask {
  std::string text;
  LessonCondition condition;
  bool stack = false;  // "image": "stack": measures see the step's focal planes, not the plane on screen
  Json solutionSet = Json::object();
  std::string path;
};

// The answer to a step's question: a choice, a typed number (a literal or a measured value's name, with a
// tolerance) or typed text (accepted strings, case-insensitive). because: a condition on the measured values
// that makes the answer right (the checker evaluates it).
struct LessonAnswer {
  enum class Kind { None, Choice, Number, Text } kind = Kind::None;
  std::vector<std::string> choices;
  int choice = -1;
  double number = 0;
  std::string numberName;  // the measured value the number quotes ("" : number)
  double tolerance = 0;
  std::vector<std::string> texts;
  std::optional<LessonCondition> because;
  std::string path;
};

struct LessonStep {
  std::string title, text, question, reveal;
  std::optional<LessonTask> task;
  LessonAnswer answer;
  Json set = Json::object();                  // the step's parameter changes (cumulative), validated
  std::vector<std::string> requiredFeatures;  // features this step needs (see lessonFeatureAvailable)
  std::vector<LessonMeasure> measures;        // in order; later measures may use earlier values
  std::vector<LessonExpect> expects;
};

struct Lesson {
  std::string name;  // file stem: "tube-ambiguity"
  std::string file;  // where it was read from
  std::string title, goal;
  Json sceneJson;  // the scene (inline, or read from scene_file)
  std::string baseDir;
  std::vector<std::string> requiredFeatures;  // features the whole lesson needs
  std::vector<LessonStep> steps;
};

// Parses and validates a lesson (unknown keys are errors with the key path). Every
// step's scene is built once so bad scene changes fail here, not during a class,
// unless a feature the lesson or step requiredFeatures is missing from this build.
Lesson parseLesson(const Json& json, const std::string& file, const std::string& baseDir);

// Reads lessons/NAME.json (or a path ending in .json).
Lesson loadLesson(const std::string& pathOrName, const std::string& lessonsDir);

// The lessons folder: $FLUOROSIM_LESSONS_DIR, ./lessons, or a lessons/ folder above
// the running executable, the first that holds a lesson file; "" when none is found.
std::string findLessonsDir();

// Names (file stems) of the lessons in a folder, sorted.
std::vector<std::string> listLessons(const std::string& lessonsDir);

// Whether this build has a feature: "geometry:tube", "psf:gibson-lanni",
// "camera:scmos", "labeling:volume", "labeling:expectation", "engine:fourier" (CPU).
// Unknown feature kinds throw Error.
bool lessonFeatureAvailable(const std::string& feature);

// What the app shows at a step: the scene with the step's changes (and those of
// every earlier step) applied, and the display settings.
struct LessonState {
  Json sceneJson;                   // the scene as it stands at this step
  Scene scene;                      // parsed from sceneJson (densities scaled)
  std::string algorithm = "auto";   // rendering algorithm on the CPU
  bool noise = false;               // apply the camera model
  double densityScale = 1;          // multiplies every specimen's density or count
  std::vector<int> shownSpecimens;  // empty: all
  std::optional<LineSpec> profile;  // the line-profile tool's endpoints
  ViewSpec view;
};

// The state after applying steps 0..step (step < lesson.steps.size()).
LessonState lessonStateAt(const Lesson& lesson, size_t step);
// The scene JSON of a state with its density scale written into every labeling (what the app's document holds).
Json lessonStepSceneJson(const LessonState& state);

// --- Running a lesson ---

struct LessonRunOptions {
  std::string algorithm;                 // "" : the lesson's choice ("auto" by default)
  std::optional<ImageModel> imageModel;  // over every step's scene (lesson --image-model); unset: the scenes'
  int threads = 0;
  bool keepImages = true;        // keep each step's images (for export and the app)
  Pipeline* pipeline = nullptr;  // the caller's pipeline (the app's worker), or null: the run's own
};

struct CheckResult {
  std::string description;  // "pair_peaks = 1 (expected 1)"
  std::string why;
  bool passed = false;
};

struct StepRun {
  std::string title, text, question, reveal, task;     // placeholders filled
  std::string skipped;                                 // why the step did not run ("" when it ran)
  std::string engine;                                  // engine used, and any fallback note
  ImageStack expected;                                 // noise-free images (photons)
  ImageStack shown;                                    // what the student sees (with noise when on)
  std::optional<Profile> profile;                      // along the step's line, on the shown image
  std::vector<std::pair<std::string, double>> values;  // measured in this step, in order
  std::vector<CheckResult> checks;
};

struct LessonRun {
  std::string name, title, goal;
  std::vector<std::string> missingFeatures;  // lesson-level features missing: nothing verified
  std::vector<StepRun> steps;
  std::map<std::string, double> values;  // every measured value by name
  // True when every check that ran passed (and there was at least one).
  bool passed() const;
  // True when the lesson or some step could not run for a missing feature.
  bool incomplete() const;
  int checksRun() const;
};

// Renders each step headless and evaluates its measures and expectations.
LessonRun runLesson(const Lesson& lesson, const LessonRunOptions& options = {});

// Fills "{name}" (3 significant digits, no exponent between 1e-4 and 1e7; whole numbers as such) and
// "{name:N}" (N decimals) from values;
// an unknown name throws Error naming it.
std::string fillLessonText(const std::string& text, const std::map<std::string, double>& values);

// Names used by placeholders in a text.
std::vector<std::string> lessonTextPlaceholders(const std::string& text);

// --- Tasks and answers (lessons/lesson_task.cpp) ---

// What a task's condition reads: the student's scene as Save would write it (densities applied; the focus at the
// plane on screen, or the step's planes for a stack task), the display settings, and the values (the lesson run's,
// overlaid by the step's measures re-evaluated on the student's image).
struct TaskState {
  Json sceneJson;
  std::string algorithm = "auto";
  bool noise = false;
  double densityScale = 1;
  std::map<std::string, double> values;
};
// Whether the state meets the condition; *report (when given) says what each leaf read ("top = 4 (expected >= 3.5)").
bool conditionMet(const LessonCondition& c, const TaskState& state, std::string* report = nullptr);
// The measured values a condition re-measures on the student's image: each value leaf's "value" (the names in
// less_than / greater_than are references, read from the lesson's run).
std::vector<std::string> conditionValues(const LessonCondition& c);
// The state a task sees at a lesson state: the scene JSON with densities applied (density scale 1 after: the
// caller keeps the lesson's for TaskState) and, unless stack, one focal plane: the first of the state's focus (the
// plane the app opens a step at).
LessonState taskStudentState(const Lesson& lesson, const LessonState& state, bool stack);
// Step k's measures that give names (and the earlier measures of the step they derive from) on a student's state,
// rendered as the runner renders a step; returns prior (the run's values) overlaid by the values measured.
std::map<std::string, double> measureStepLive(const Lesson& lesson, size_t step, const LessonState& student,
                                              const std::vector<std::string>& names,
                                              const std::map<std::string, double>& prior,
                                              const LessonRunOptions& options = {});
// Whether a student's answer is right: the choice's index as text for choices, a typed number (its leading
// number; a unit after it is ignored) within the tolerance, a typed text equal to an accepted one (case and
// surrounding spaces ignored). Unanswerable steps (Kind::None) and a named value not measured give false.
bool answerIsRight(const LessonAnswer& a, const std::string& given, const std::map<std::string, double>& values);
// The right answer as the reveal shows it: the choice, "4.00 ± 0.5", or the first accepted text.
std::string answerShown(const LessonAnswer& a, const std::map<std::string, double>& values);

}  // namespace fluorosim
