#pragma once
// The engine factory (library fluorosim_engines): the one place that decides where work runs.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "render/engine/engine.h"
#include "render/engine/engine_types.h"

namespace fluorosim {

// The algorithms and backends that can be asked for by name.
const std::vector<std::string>& algorithmNames();
const std::vector<std::string>& backendNames();

// The engine factory, the one place that decides where work runs: creates the engine for
// (algorithm, backend); a backend that was not built or is absent, or an algorithm not available
// on it, throws a clear Error. Backend auto tries cuda, then gl, then cpu, and its engine's
// reports say what it chose and why. (A GPU engine that fails mid-render falls back to the CPU in
// the pipeline, render/pipeline.h.)
std::unique_ptr<Engine> makeEngine(Algorithm algorithm, Backend backend);

// What a caller may tell the factory about its setting (the app: its GL context).
struct EngineFactoryOptions {
  // GL engines use the calling thread's current context (the app's worker, whose context is
  // shared with the window's) instead of a headless EGL one.
  bool glUseCurrentContext = false;
};
std::unique_ptr<Engine> makeEngine(Algorithm algorithm, Backend backend, const EngineFactoryOptions& options);
// Backend auto over any factory (the pipeline's, which tests inject): make(algorithm, cuda), then
// gl, then cpu; the engine's reports say which it chose and why the others were not.
std::unique_ptr<Engine> makeAutoBackendEngine(Algorithm algorithm,
                                              const std::function<std::unique_ptr<Engine>(Algorithm, Backend)>& make);
// What backend auto chose and why ("" for an engine not made by backend auto).
std::string autoBackendChoice(const Engine& engine);
// The same by name, as text enters (flags, scene, GUI): unknown names throw parseAlgorithm's errors.
std::unique_ptr<Engine> makeEngine(const std::string& algorithm, const std::string& backend);

}  // namespace fluorosim
