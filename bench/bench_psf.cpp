// Times PSF generation (no disk cache): the default Gibson-Lanni PSF and the other models.
// usage: bench_psf [threads] [field]   prints one line per model: median ms of 3 runs (field: only the
// continuous fields of the pixel-integrated model).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "render/psf/psf_field.h"
#include "render/psf/psf_model.h"
#include "render/psf/psf_scalar.h"

using namespace fluorosim;

int main(int argc, char** argv) {
  int threads = argc > 1 ? std::atoi(argv[1]) : 0;
  const bool fieldOnly = argc > 2 && std::string(argv[2]) == "field";  // only the continuous-field lines
  struct Case {
    const char* name;
    PsfSpec spec;
  };
  std::vector<Case> cases;
  cases.push_back({"gibson-lanni default 150x150x41", defaultPsfSpec()});
  PsfSpec water = defaultPsfSpec();
  water.ns = 1.33, water.depthUm = 2;
  cases.push_back({"gibson-lanni 2 um in water", water});
  PsfSpec bead = defaultPsfSpec();
  bead.size[2] = 121;
  cases.push_back({"gibson-lanni 150x150x121 (+-6 um)", bead});
  PsfSpec bw = defaultPsfSpec();
  bw.model = PsfModel::BornWolf;
  cases.push_back({"born-wolf default grid", bw});
  PsfSpec conf = defaultPsfSpec();
  conf.model = PsfModel::Confocal;
  cases.push_back({"confocal (gibson-lanni, 1 AU)", conf});
  for (auto& c : cases) {
    if (fieldOnly) break;
    std::vector<double> ms;
    for (int r = 0; r < 3; ++r) {
      ScalarPsfOptions opt;
      opt.threads = threads;
      auto t0 = std::chrono::steady_clock::now();
      Psf p = makeScalarPsf(c.spec, opt);
      auto t1 = std::chrono::steady_clock::now();
      ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
      if (p.data.empty()) return 1;
    }
    std::sort(ms.begin(), ms.end());
    std::printf("%-36s %8.1f ms\n", c.name, ms[1]);
  }
  // Breakdown of the default PSF (one thread): the radial profiles, then the voxel integration.
  PsfSpec s = defaultPsfSpec();
  if (!fieldOnly) {
  Psf grid;
  grid.resize(s.size[0], s.size[1], s.size[2], s.voxelUm[0], s.voxelUm[1], s.voxelUm[2]);
  std::vector<double> offsets(grid.nz);
  for (int k = 0; k < grid.nz; ++k) offsets[k] = (k - grid.cz) * grid.dzUm;
  ScalarPsfOptions one;
  one.threads = 1;
  auto t0 = std::chrono::steady_clock::now();
  RadialProfiles P = radialProfiles(s, offsets, std::hypot(grid.reachXUm() + 0.0325, grid.reachYUm() + 0.0325), one);
  auto t1 = std::chrono::steady_clock::now();
  Psf p = psfFromProfiles(P, grid.nx, grid.ny, grid.dxUm, grid.dyUm, grid.dzUm, one);
  auto t2 = std::chrono::steady_clock::now();
  std::printf("default, 1 thread: radial profiles (%d radii) %.1f ms, voxel integration %.1f ms\n", P.nr,
              std::chrono::duration<double, std::milli>(t1 - t0).count(),
              std::chrono::duration<double, std::milli>(t2 - t1).count());
  if (p.data.empty()) return 1;
  }
  // The continuous PSF of the pixel-integrated model for a lesson-sized scene (offsets -1.5 .. 1.5 um, the
  // reach its energy needs, capped at 12 um): what the first image of such a scene waits for.
  for (int depthCase = 0; depthCase < 2; ++depthCase) {
    PsfSpec f = defaultPsfSpec();
    if (depthCase) f.ns = 1.33, f.depthUm = 2;
    std::vector<double> fm;
    int nodes = 0, radii = 0;
    double reach = 0;
    for (int r = 0; r < 3; ++r) {
      auto a = std::chrono::steady_clock::now();
      auto field = PsfField::make(f, -1.5, 1.5, 12, threads);
      fm.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - a).count());
      nodes = field->offsets(), radii = field->radii(), reach = field->reachUm();
    }
    std::sort(fm.begin(), fm.end());
    std::printf("continuous field %-20s %8.1f ms (%d offsets x %d radii, reach %.2f um)\n",
                depthCase ? "2 um in water" : "matched oil", fm[1], nodes, radii, reach);
  }
  return 0;
}
