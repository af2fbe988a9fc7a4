#include "sampling/fluorophores.h"

#include <cmath>
#include <string>

#include "render/base/error.h"

namespace fluorosim {

void validateFluorophores(const Fluorophores& f, const char* what) {
  for (size_t i = 0; i < f.size(); ++i) {
    if (!std::isfinite(f.x[i]) || !std::isfinite(f.y[i]) || !std::isfinite(f.z[i]))
      fail(what, "fluorophore " + std::to_string(i), "non-finite coordinate (NaN or infinity)");
    if (!std::isfinite(f.brightness[i]))
      fail(what, "fluorophore " + std::to_string(i), "non-finite brightness (NaN or infinity)");
  }
}

}  // namespace fluorosim
