#pragma once
// The typed choices of the pipeline: which algorithm, on which backend. Text becomes one of these
// where it enters (scene, flags, GUI) through parseAlgorithm / parseBackend, with the messages
// users have always seen; below that, code switches on the enum, never on a string.
#include <string>
#include <vector>

namespace fluorosim {

enum class Algorithm { Reference, Gather, Splat, Fourier, FourierPaper, Auto };
enum class Backend { Cpu, Cuda, Gl, Auto };
// The image model (docs/conventions.md): PixelIntegrated, a pixel holds brightness x the integral over its
// area of the continuous PSF at the emitter's exact offset (the default of scenes); PointLookup, the
// paper's model: the PSF grid looked up trilinearly at the pixel centre, zero beyond the grid.
enum class ImageModel { PixelIntegrated, PointLookup };

// "reference", "gather", "splat", "fourier", "fourier-paper", "auto".
const char* algorithmName(Algorithm a);
// "cpu", "cuda", "gl", "auto".
const char* backendName(Backend b);

// "pixel-integrated", "point-lookup".
const char* imageModelName(ImageModel m);
// Throws Error "unknown image model 'x' (choose pixel-integrated or point-lookup)".
ImageModel parseImageModel(const std::string& name);

// The enum of a name; throws Error "unknown algorithm 'x' (choose ...)" / "unknown backend ...".
Algorithm parseAlgorithm(const std::string& name);
Backend parseBackend(const std::string& name);

// Every algorithm / backend, in the order of the names above.
const std::vector<Algorithm>& allAlgorithms();
const std::vector<Backend>& allBackends();

}  // namespace fluorosim
