#pragma once
// The PSF an engine actually works with for one scene (docs/accuracy.md): resampled
// laterally onto the image grid when the spacings differ, cropped axially to the
// slices the scene's depths and focal planes reach, and cropped laterally to the
// smallest window keeping a stated fraction of each slice's energy.
#include <cstdint>
#include <string>
#include <vector>

#include "render/base/image.h"
#include "render/psf/psf.h"
#include "sampling/fluorophores.h"

namespace fluorosim {

// The approximate lateral crop's default energy fraction (sum of |value| per slice).
constexpr double kPsfApproxKeepEnergy = 0.999;

// Inclusive voxel ranges of a crop.
struct PsfBox {
  int i0 = 0, i1 = -1, j0 = 0, j1 = -1, k0 = 0, k1 = -1;
  bool empty() const { return i1 < i0 || j1 < j0 || k1 < k0; }
};

// Slices [k0, k1] that trilinear lookups touch for emitter z in [zMinUm, zMaxUm] and
// focal planes in [focalMinUm, focalMaxUm], with one slice of margin; k1 < k0 if none.
void axialReach(const Psf& psf, double zMinUm, double zMaxUm, double focalMinUm, double focalMaxUm, int& k0, int& k1);

// Lateral window over slices k0..k1: greedy trimming of the edge row or column of least
// |energy| while every slice keeps >= keepEnergy of its energy, then one more voxel on
// each side where the grid has it. keepEnergy >= 1 trims only all-zero borders, so the
// crop then changes no lookup at all.
PsfBox lateralCrop(const Psf& psf, int k0, int k1, double keepEnergy);

// Copies box out of psf; the centre shifts so every offset keeps its value. With
// zeroRing the outermost lateral ring is set to 0 (so the zero-padded and the
// zero-outside-the-grid interpolations agree on the cropped PSF).
Psf cropPsf(const Psf& psf, const PsfBox& box, bool zeroRing);

// Resamples the PSF laterally onto spacing pixelUm (values = psf.sample at the new
// voxel offsets, same slices), with an all-zero outer ring beyond the PSF's reach.
Psf resamplePsfLaterally(const Psf& psf, double pixelUm);

// 64-bit fingerprint of a PSF (sizes, spacing, centre and data), for caches.
uint64_t psfFingerprint(const Psf& psf);

// The PSF prepared for one request.
struct PreparedPsf {
  Psf psf;                   // lateral spacing == the image pixel when resampled
  int k0 = 0;                // original slice of prepared slice 0
  int originalNz = 0;        // axial validity follows the original grid [0, originalNz - 1]
  bool resampled = false;    // lateral spacing differed from the pixel: resampled onto it
  bool edgeNonzero = false;  // the outermost lateral ring holds non-zero voxels
  PsfBox lateral;            // lateral window in the (resampled) grid
  uint64_t lateralKey = 0;   // identifies (PSF, resampling, lateral window): per-slice caches
  std::string report;        // "psf 150x150x41 -> 19x19x13 for this scene[; ...]"
  bool empty() const { return psf.nz == 0; }
};

// Prepares the PSF for emitters f seen at focalZUm on geometry g; keepEnergy as in
// lateralCrop (1: exact). An empty result (nz == 0) means no emitter reaches any plane.
PreparedPsf preparePsf(const Psf& psf, const Fluorophores& f, const ImageGeometry& g,
                       const std::vector<double>& focalZUm, double keepEnergy);

// True when the lateral spacings equal pixelUm to within 1e-6 relative (a TIFF's resolution is a
// rational read as a float: a PSF measured at the image's pitch is used as is, never resampled).
// The pipeline hands engines such a PSF with its spacing set to the pixel exactly.
bool psfMatchesPixel(const Psf& psf, double pixelUm);

}  // namespace fluorosim
