#pragma once
// Disk cache of generated PSFs, keyed by every parameter that changes them (and the generator's version).
// Entries are written atomically; a corrupt or mismatched entry is regenerated, never trusted.
#include <string>

#include "render/psf/psf.h"
#include "render/psf/psf_model.h"

namespace fluorosim {

// The cache folder: $FLUOROSIM_CACHE_DIR, else $XDG_CACHE_HOME/fluorosim, else $HOME/.cache/fluorosim;
// "" (no cache) when FLUOROSIM_CACHE_DIR is "off" or no home is known.
std::string psfCacheDir();

// The text key of a generated spec: model, every optical parameter (17 significant digits), grid,
// normalisation and the generator version.
std::string psfCacheKey(const PsfSpec& spec);

// The cache file for a spec in dir: dir/psf-<64-bit hash of the key, hex>.bin.
std::string psfCachePath(const PsfSpec& spec, const std::string& dir);

// Returns the cached PSF for the spec from dir, or generates it (generatePsf) and stores it; dir "" generates
// without caching. hit (optional) tells whether the entry was used. Failing to write the cache is not an error.
Psf cachedPsf(const PsfSpec& spec, const std::string& dir, bool* hit = nullptr);

}  // namespace fluorosim
