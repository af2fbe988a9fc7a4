#pragma once
// The typed choices of the pipeline: which algorithm, on which backend. Text becomes one of these
// where it enters (scene, flags, GUI) through parseAlgorithm / parseBackend, with the messages
// users have always seen; below that, code switches on the enum, never on a string.
#include <string>
#include <vector>

namespace fluorosim {

enum class Algorithm { Reference, Gather, Splat, Fourier, FourierPaper, Auto };
enum class Backend { Cpu, Cuda, Gl, Auto };

// "reference", "gather", "splat", "fourier", "fourier-paper", "auto".
const char* algorithmName(Algorithm a);
// "cpu", "cuda", "gl", "auto".
const char* backendName(Backend b);

// The enum of a name; throws Error "unknown algorithm 'x' (choose ...)" / "unknown backend ...".
Algorithm parseAlgorithm(const std::string& name);
Backend parseBackend(const std::string& name);

// Every algorithm / backend, in the order of the names above.
const std::vector<Algorithm>& allAlgorithms();
const std::vector<Backend>& allBackends();

}  // namespace fluorosim
