#pragma once
// Measured PSFs: a 3D TIFF stack (float or integer; voxel size from its ImageJ metadata or the spec), with
// optional background subtraction, centring and normalisation (docs/psf.md).
#include <string>

#include "render/psf/psf.h"
#include "render/psf/psf_model.h"

namespace fluorosim {

// Reads spec.file and prepares it as processMeasuredPsf does; errors name the file and the problem.
Psf importMeasuredPsf(const PsfSpec& spec);

// Applies spec.voxelUm (when spec.voxelGiven), spec.background, spec.center and spec.normalize to a stack read
// from file (the name is for messages). Throws Error for a single image, a zero voxel size or all zeros.
void processMeasuredPsf(Psf& psf, const PsfSpec& spec, const std::string& file);

}  // namespace fluorosim
