#include "render/io/tiff_io.h"

#include <tiffio.h>

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <cstring>
#include <sstream>

#include "render/base/error.h"
#include "render/base/limits.h"
#include "render/io/atomic_file.h"

namespace fluorosim {

namespace {
thread_local std::string gTiffMessage;

void tiffHandler(const char* module, const char* fmt, va_list ap) {
  char buf[512];
  std::vsnprintf(buf, sizeof buf, fmt, ap);
  gTiffMessage = buf;
  (void)module;
}

struct TiffHandlers {
  TIFFErrorHandler oldErr, oldWarn;
  TiffHandlers() {
    oldErr = TIFFSetErrorHandler(tiffHandler);
    oldWarn = TIFFSetWarningHandler(nullptr);
  }
  ~TiffHandlers() {
    TIFFSetErrorHandler(oldErr);
    TIFFSetWarningHandler(oldWarn);
  }
};

double parseKey(const std::string& desc, const std::string& key, double def) {
  std::istringstream in(desc);
  std::string line;
  while (std::getline(in, line)) {
    if (line.compare(0, key.size() + 1, key + "=") == 0) {
      try {
        return std::stod(line.substr(key.size() + 1));
      } catch (...) {
        return def;
      }
    }
  }
  return def;
}
}  // namespace

void writeTiff(const std::string& path, const TiffVolume& v, TiffFormat format) {
  if (v.width <= 0 || v.height <= 0 || v.depth <= 0) fail(path, "", "nothing to write (empty image)");
  double maxv = 0, minv = 0;
  if (!v.data.empty()) {
    auto mm = std::minmax_element(v.data.begin(), v.data.end());
    minv = *mm.first;
    maxv = *mm.second;
  }
  double scale = 1;
  if (format == TiffFormat::UInt16) scale = maxv > 0 ? 65535.0 / maxv : 1.0;
  const bool uint16 = format != TiffFormat::Float32;
  std::ostringstream desc;
  desc << "ImageJ=1.11a\n";
  if (v.depth > 1) desc << "images=" << v.depth << "\nslices=" << v.depth << "\n";
  desc << "unit=micron\n";
  if (v.spacingZUm > 0) desc << "spacing=" << v.spacingZUm << "\n";
  if (uint16) desc << "min=0\nmax=65535\n";
  else desc << "min=" << minv << "\nmax=" << maxv << "\n";
  desc << "loop=false\n";
  if (uint16) desc << "fluorosim_scale=" << scale << "\n";
  std::string description = desc.str();

  writeAtomically(path, [&](const std::string& tmp) {
    TiffHandlers handlers;
    TIFF* tif = TIFFOpen(tmp.c_str(), "w");
    if (!tif) fail(path, "", "cannot open for writing (" + gTiffMessage + ")");
    std::vector<uint16_t> row16(v.width);
    bool ok = true;
    for (int k = 0; k < v.depth && ok; ++k) {
      TIFFSetField(tif, TIFFTAG_IMAGEWIDTH, static_cast<uint32_t>(v.width));
      TIFFSetField(tif, TIFFTAG_IMAGELENGTH, static_cast<uint32_t>(v.height));
      TIFFSetField(tif, TIFFTAG_SAMPLESPERPIXEL, 1);
      TIFFSetField(tif, TIFFTAG_PHOTOMETRIC, PHOTOMETRIC_MINISBLACK);
      TIFFSetField(tif, TIFFTAG_PLANARCONFIG, PLANARCONFIG_CONTIG);
      TIFFSetField(tif, TIFFTAG_COMPRESSION, COMPRESSION_NONE);
      TIFFSetField(tif, TIFFTAG_ROWSPERSTRIP, static_cast<uint32_t>(v.height));
      if (format == TiffFormat::Float32) {
        TIFFSetField(tif, TIFFTAG_BITSPERSAMPLE, 32);
        TIFFSetField(tif, TIFFTAG_SAMPLEFORMAT, SAMPLEFORMAT_IEEEFP);
      } else {
        TIFFSetField(tif, TIFFTAG_BITSPERSAMPLE, 16);
        TIFFSetField(tif, TIFFTAG_SAMPLEFORMAT, SAMPLEFORMAT_UINT);
      }
      if (v.pixelXUm > 0 && v.pixelYUm > 0) {
        TIFFSetField(tif, TIFFTAG_XRESOLUTION, static_cast<float>(1.0 / v.pixelXUm));
        TIFFSetField(tif, TIFFTAG_YRESOLUTION, static_cast<float>(1.0 / v.pixelYUm));
        TIFFSetField(tif, TIFFTAG_RESOLUTIONUNIT, RESUNIT_NONE);
      }
      if (k == 0) TIFFSetField(tif, TIFFTAG_IMAGEDESCRIPTION, description.c_str());
      TIFFSetField(tif, TIFFTAG_SOFTWARE, "FluoroSim");
      if (v.depth > 1) {
        TIFFSetField(tif, TIFFTAG_SUBFILETYPE, FILETYPE_PAGE);
        TIFFSetField(tif, TIFFTAG_PAGENUMBER, static_cast<uint16_t>(k), static_cast<uint16_t>(v.depth));
      }
      for (int j = 0; j < v.height && ok; ++j) {
        const float* src = &v.data[(static_cast<size_t>(k) * v.height + j) * v.width];
        if (format == TiffFormat::Float32) {
          ok = TIFFWriteScanline(tif, const_cast<float*>(src), j, 0) >= 0;
        } else {
          for (int i = 0; i < v.width; ++i)
            row16[i] = static_cast<uint16_t>(std::clamp(std::lround(src[i] * scale), 0L, 65535L));
          ok = TIFFWriteScanline(tif, row16.data(), j, 0) >= 0;
        }
      }
      ok = ok && TIFFWriteDirectory(tif);
    }
    TIFFClose(tif);
    if (!ok) fail(path, "", "write failed (" + gTiffMessage + ")");
  });
}

TiffVolume readTiff(const std::string& path, TiffContent content) {
  TiffHandlers handlers;
  gTiffMessage.clear();
  TIFF* tif = TIFFOpen(path.c_str(), "r");
  if (!tif) fail(path, "", gTiffMessage.empty() ? "cannot open TIFF file" : "not a readable TIFF (" + gTiffMessage + ")");
  TiffVolume v;
  long long fileBytes = -1;
  if (FILE* f = std::fopen(path.c_str(), "rb")) {
    if (std::fseek(f, 0, SEEK_END) == 0) fileBytes = std::ftell(f);
    std::fclose(f);
  }
  struct Closer { TIFF* t; ~Closer() { TIFFClose(t); } } closer{tif};
  const ResourceLimits limits = resourceLimits();
  const uint64_t pages = TIFFNumberOfDirectories(tif);  // walks the directory offsets only, reads no pixels
  int page = 0;
  do {
    uint32_t w = 0, h = 0;
    uint16_t bps = 0, spp = 1, fmt = SAMPLEFORMAT_UINT, planar = PLANARCONFIG_CONTIG;
    TIFFGetField(tif, TIFFTAG_IMAGEWIDTH, &w);
    TIFFGetField(tif, TIFFTAG_IMAGELENGTH, &h);
    TIFFGetFieldDefaulted(tif, TIFFTAG_BITSPERSAMPLE, &bps);
    TIFFGetFieldDefaulted(tif, TIFFTAG_SAMPLESPERPIXEL, &spp);
    TIFFGetFieldDefaulted(tif, TIFFTAG_SAMPLEFORMAT, &fmt);
    TIFFGetFieldDefaulted(tif, TIFFTAG_PLANARCONFIG, &planar);
    std::string where = "page " + std::to_string(page);
    if (w == 0 || h == 0) fail(path, where, "zero image size");
    if (spp != 1) fail(path, where, std::to_string(spp) + " samples per pixel (only grayscale is supported)");
    bool supported = (fmt == SAMPLEFORMAT_IEEEFP && (bps == 32 || bps == 64)) ||
                     ((fmt == SAMPLEFORMAT_UINT || fmt == SAMPLEFORMAT_INT) && (bps == 8 || bps == 16 || bps == 32));
    if (!supported) fail(path, where, "unsupported sample type (" + std::to_string(bps) + "-bit, format " + std::to_string(fmt) + ")");
    if (page == 0) {
      if (content == TiffContent::Psf) {
        checkPsfSize(w, h, pages, path, where, limits);
      } else {
        checkImageSize(w, h, path, where, limits);
        checkStackDepth(pages, w, h, path, where, limits);
      }
      v.width = static_cast<int>(w);
      v.height = static_cast<int>(h);
      char* desc = nullptr;
      if (TIFFGetField(tif, TIFFTAG_IMAGEDESCRIPTION, &desc) && desc) v.description = desc;
      float xr = 0, yr = 0;
      if (TIFFGetField(tif, TIFFTAG_XRESOLUTION, &xr) && xr > 0 && std::isfinite(xr)) v.pixelXUm = 1.0 / xr;
      if (TIFFGetField(tif, TIFFTAG_YRESOLUTION, &yr) && yr > 0 && std::isfinite(yr)) v.pixelYUm = 1.0 / yr;
      uint16_t unit = RESUNIT_NONE;
      TIFFGetFieldDefaulted(tif, TIFFTAG_RESOLUTIONUNIT, &unit);
      if (unit == RESUNIT_CENTIMETER) { v.pixelXUm *= 1e4; v.pixelYUm *= 1e4; }
      else if (unit == RESUNIT_INCH && v.description.find("unit=micron") == std::string::npos) { v.pixelXUm = v.pixelYUm = 0; }
      v.spacingZUm = parseKey(v.description, "spacing", 0);
      v.scale = parseKey(v.description, "fluorosim_scale", 1);
      if (!(v.scale > 0) || !std::isfinite(v.scale)) v.scale = 1;
      if (static_cast<uint64_t>(w) * h > (1ull << 28)) fail(path, where, "image too large");
    } else if (static_cast<int>(w) != v.width || static_cast<int>(h) != v.height) {
      fail(path, where, "page size " + std::to_string(w) + "x" + std::to_string(h) + " differs from the first page");
    }
    uint16_t compression = COMPRESSION_NONE;
    TIFFGetFieldDefaulted(tif, TIFFTAG_COMPRESSION, &compression);
    // An uncompressed page must fit in the file: refuse a header that claims more before allocating.
    if (compression == COMPRESSION_NONE && fileBytes > 0 &&
        static_cast<uint64_t>(w) * h * (bps / 8) > static_cast<uint64_t>(fileBytes))
      fail(path, where, "truncated or corrupt: the page needs " + std::to_string(static_cast<uint64_t>(w) * h * (bps / 8)) +
                            " bytes of pixel data but the file has " + std::to_string(fileBytes));
    tmsize_t lineBytes = TIFFScanlineSize(tif);
    if (lineBytes < static_cast<tmsize_t>(w) * (bps / 8)) fail(path, where, "inconsistent scanline size");
    std::vector<unsigned char> line(lineBytes);
    size_t base = v.data.size();
    v.data.resize(base + static_cast<size_t>(w) * h);
    for (uint32_t j = 0; j < h; ++j) {
      if (TIFFReadScanline(tif, line.data(), j, 0) < 0) fail(path, where + ", row " + std::to_string(j), "truncated or corrupt data (" + gTiffMessage + ")");
      float* dst = &v.data[base + static_cast<size_t>(j) * w];
      for (uint32_t i = 0; i < w; ++i) {
        const unsigned char* p = line.data() + static_cast<size_t>(i) * (bps / 8);
        double val = 0;
        if (fmt == SAMPLEFORMAT_IEEEFP) {
          if (bps == 32) { float f; std::memcpy(&f, p, 4); val = f; } else { double d; std::memcpy(&d, p, 8); val = d; }
        } else if (bps == 8) {
          val = fmt == SAMPLEFORMAT_INT ? static_cast<int8_t>(*p) : *p;
        } else if (bps == 16) {
          uint16_t u; std::memcpy(&u, p, 2); val = fmt == SAMPLEFORMAT_INT ? static_cast<int16_t>(u) : u;
        } else {
          uint32_t u; std::memcpy(&u, p, 4); val = fmt == SAMPLEFORMAT_INT ? static_cast<int32_t>(u) : static_cast<double>(u);
        }
        dst[i] = static_cast<float>(val);
      }
    }
    if (bps == 16 && fmt == SAMPLEFORMAT_UINT && v.scale != 1)
      for (size_t n = base; n < v.data.size(); ++n) v.data[n] = static_cast<float>(v.data[n] / v.scale);
    ++page;
    if (page > 65535) fail(path, "", "too many pages");
  } while (TIFFReadDirectory(tif));
  v.depth = page;
  return v;
}

void writeImageTiff(const std::string& path, const std::vector<Image>& planes, double spacingZUm, TiffFormat format) {
  if (planes.empty()) fail(path, "", "nothing to write (no planes)");
  TiffVolume v;
  v.width = planes[0].geometry.width;
  v.height = planes[0].geometry.height;
  v.depth = static_cast<int>(planes.size());
  v.pixelXUm = v.pixelYUm = planes[0].geometry.pixelUm;
  v.spacingZUm = spacingZUm;
  for (const auto& p : planes) v.data.insert(v.data.end(), p.pixels.begin(), p.pixels.end());
  writeTiff(path, v, format);
}

void writePsfTiff(const std::string& path, const Psf& psf) {
  TiffVolume v;
  v.width = psf.nx; v.height = psf.ny; v.depth = psf.nz;
  v.pixelXUm = psf.dxUm; v.pixelYUm = psf.dyUm; v.spacingZUm = psf.dzUm;
  v.data = psf.data;
  writeTiff(path, v, TiffFormat::Float32);
}

Psf readPsfTiff(const std::string& path) {
  TiffVolume v = readTiff(path, TiffContent::Psf);
  Psf psf;
  psf.resize(v.width, v.height, v.depth, v.pixelXUm, v.pixelYUm, v.spacingZUm);
  psf.data = std::move(v.data);
  for (size_t n = 0; n < psf.data.size(); ++n)
    if (!std::isfinite(psf.data[n])) fail(path, "voxel " + std::to_string(n), "non-finite PSF value");
  return psf;
}

}  // namespace fluorosim
