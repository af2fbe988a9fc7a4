#pragma once
// Measured PSFs: a 3D TIFF stack (float or integer; voxel size from its ImageJ metadata or the spec), with
// optional background subtraction, centring and normalisation (docs/psf.md).
#include <string>

#include "render/psf/psf.h"
#include "render/psf/psf_model.h"

namespace fluorosim {

// Reads spec.file (spec.channel and spec.frame of a hyperstack) and prepares it as processMeasuredPsf does;
// errors name the file and the problem. Reports in one line where the voxel size came from ("bead.tif:
// voxel 0.065 x 0.065 x 0.1 um from ImageJ unit 'nm'"): into *report when given, else on stderr.
Psf importMeasuredPsf(const PsfSpec& spec, std::string* report = nullptr);

// Applies spec.voxelUm (when spec.voxelGiven), spec.background, spec.center and spec.normalize to a stack read
// from file (the name is for messages). Throws Error for a single image, a zero voxel size or all zeros.
void processMeasuredPsf(Psf& psf, const PsfSpec& spec, const std::string& file);

}  // namespace fluorosim
