#include "render/psf/psf_measured.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "render/base/error.h"
#include "render/io/tiff_io.h"

namespace fluorosim {

namespace {

// Median of the voxels on the stack's six outer faces (a robust background estimate for a bead image).
double edgeMedian(const Psf& p) {
  std::vector<float> v;
  for (int k = 0; k < p.nz; ++k)
    for (int j = 0; j < p.ny; ++j)
      for (int i = 0; i < p.nx; ++i)
        if (i == 0 || j == 0 || k == 0 || i == p.nx - 1 || j == p.ny - 1 || k == p.nz - 1) v.push_back(p.at(i, j, k));
  auto mid = v.begin() + v.size() / 2;
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

void processMeasuredPsf(Psf& psf, const PsfSpec& spec, const std::string& file) {
  if (psf.nz < 2)
    fail(file, "", "a single image, not a z stack (a PSF needs at least 2 slices; ImageJ: save the stack as TIFF)");
  if (spec.voxelGiven) {
    psf.dxUm = spec.voxelUm[0], psf.dyUm = spec.voxelUm[1], psf.dzUm = spec.voxelUm[2];
  }
  if (!(psf.dxUm > 0 && psf.dyUm > 0 && psf.dzUm > 0))
    fail(file, "", "zero or missing voxel size in the TIFF metadata; give psf.voxel_um in the scene or --voxel-um");
  double background = spec.background == "edge"    ? edgeMedian(psf)
                      : spec.background == "value" ? spec.backgroundValue
                                                   : 0;
  if (spec.background != "none")
    for (float& v : psf.data) v = std::max(0.0f, static_cast<float>(v - background));
  double total = 0;
  for (float v : psf.data) total += std::abs(v);
  if (!(total > 0))
    fail(file, "",
         spec.background != "none" ? "all voxels are zero after subtracting the background" : "all voxels are zero");
  if (spec.center == "peak") {
    size_t best = std::max_element(psf.data.begin(), psf.data.end()) - psf.data.begin();
    psf.cx = static_cast<double>(best % psf.nx);
    psf.cy = static_cast<double>((best / psf.nx) % psf.ny);
    psf.cz = static_cast<double>(best / (static_cast<size_t>(psf.nx) * psf.ny));
  } else if (spec.center == "centroid") {
    double s = 0, sx = 0, sy = 0, sz = 0;
    for (int k = 0; k < psf.nz; ++k)
      for (int j = 0; j < psf.ny; ++j)
        for (int i = 0; i < psf.nx; ++i) {
          double v = std::max(0.0f, psf.at(i, j, k));
          s += v, sx += v * i, sy += v * j, sz += v * k;
        }
    if (!(s > 0)) fail(file, "", "no positive voxels to take a centroid of");
    psf.cx = sx / s, psf.cy = sy / s, psf.cz = sz / s;
  }
  normalizePsf(psf, spec.normalize);
}

Psf importMeasuredPsf(const PsfSpec& spec, std::string* report) {
  std::string note;
  Psf psf = readPsfTiff(spec.file, PsfPlanes{spec.channel, spec.frame}, &note);
  processMeasuredPsf(psf, spec, spec.file);
  if (spec.voxelGiven) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "voxel %.6g x %.6g x %.6g um from psf.voxel_um", psf.dxUm, psf.dyUm, psf.dzUm);
    note = buf + std::string(" (the file's: ") + note.substr(6) + ")";
  }
  note = spec.file + ": " + note;
  if (report)
    *report = note;
  else
    std::fprintf(stderr, "%s\n", note.c_str());
  return psf;
}

}  // namespace fluorosim
