// The physical image (issue 18's table): Gibson-Lanni, NA 1.4 oil, 520 nm, matched oil medium, 60 emitters at
// random sub-pixel positions (in focus, then at random depths), rendered with the scenes' default model through
// the pipeline, against an image computed here from scratch: the scalar pupil integral
//   I(r, w) = 4 |∫₀¹ J0(k NA r ρ) exp(i k w (n − sqrt(n² − NA² ρ²))) ρ dρ|² · (k NA)² / 4π
// (composite Simpson, 2000 panels; a matched medium has no other aberration), integrated over each pixel by a
// 10 x 10 Gauss-Legendre rule. The old point-lookup model is shown to sit 1-15% away from it.
#include <catch2/catch.hpp>

#include "render/pipeline/pipeline.h"
#include "tests/render/physical_image.h"

using namespace fluorosim;
using namespace fluorosim::physics_test;

TEST_CASE("the default image is the physical image at every pixel size and emitter position", "[physics]") {
  static const Independent ind;
  PsfSpec spec = defaultPsfSpec();  // gibson-lanni, NA 1.4, 520 nm, oil, emitter at the coverslip
  Pipeline pipeline;
  for (bool randomZ : {false, true})
    for (double p : {0.0325, 0.065, 0.1, 0.16}) {
      Case c = emitters(p, randomZ, 17);
      std::vector<double> truth = physicalImage(ind, c);
      auto f = std::make_shared<const Fluorophores>(c.f);
      RenderSettings rs;
      rs.algorithm = Algorithm::Auto;
      rs.imageModel = ImageModel::PixelIntegrated;
      Expected e = pipeline.expected(f, nullptr, c.g, {0.0}, rs, &spec);
      double err = relL2(e.stack->planes[0], truth);
      INFO("pixel " << p << (randomZ ? ", random z" : ", in focus") << ": relative L2 " << err << " (" << e.engine
                    << ")");
      CHECK(err < 1e-3);
      // The paper's model on the default 65 x 65 x 100 nm grid is what the issue measured: 1-15% off.
      PsfSpec grid = spec;
      grid.size = {121, 121, 41};
      auto psf = std::make_shared<const Psf>(makePsf(grid));
      RenderSettings pl = rs;
      pl.algorithm = Algorithm::Reference;
      pl.imageModel = ImageModel::PointLookup;
      double old = relL2(pipeline.expected(f, psf, c.g, {0.0}, pl).stack->planes[0], truth);
      INFO("point-lookup: " << old);
      CHECK(old > 5e-3);
    }
}
