#pragma once
// TIFF export and import through libtiff, with ImageJ hyperstack metadata
// (ImageJ=, images=, slices=, spacing=, unit=micron) and X/Y resolution =
// 1/pixel size, so Fiji and tifffile read the voxel size.
#include <string>
#include <vector>

#include "render/base/image.h"
#include "render/psf/psf.h"

namespace fluorosim {

// Float32; UInt16 rescaled so the maximum maps to 65535; UInt16Counts: values rounded and clipped
// to 0-65535 with no rescaling (ADU images from a camera of at most 16 bits keep their counts).
enum class TiffFormat { Float32, UInt16, UInt16Counts };

struct TiffVolume {
  int width = 0, height = 0, depth = 0;
  double pixelXUm = 0, pixelYUm = 0, spacingZUm = 0;  // 0: not in the file
  std::vector<float> data;                             // [(k * height + j) * width + i]
  std::string description;                             // the first page's ImageDescription
  double scale = 1;  // for uint16 files written by us: value = stored / scale
};

// Writes a volume (pages = z slices) atomically. UInt16 scales so the maximum
// maps to 65535 (scale recorded in the description as fluorosim_scale=; 1 for UInt16Counts).
void writeTiff(const std::string& path, const TiffVolume& volume, TiffFormat format);

// What a TIFF being read holds: its header's size (width × height × pages) is checked against the resource
// limits in force (sampling/limits.h) before any pixel is read: max_image_pixels, max_stack_planes and
// max_image_stack_bytes for images, max_psf_voxels for a PSF.
enum class TiffContent { ImageStack, Psf };

// Reads a multi-page grayscale TIFF (8/16/32-bit integers or 32/64-bit floats).
TiffVolume readTiff(const std::string& path, TiffContent content = TiffContent::ImageStack);

// Writes images of one geometry as pages; spacingZUm is the plane spacing (0 for one).
void writeImageTiff(const std::string& path, const std::vector<Image>& planes, double spacingZUm, TiffFormat format);

// A PSF as a TIFF stack and back (voxel size from the metadata; centre (n-1)/2).
void writePsfTiff(const std::string& path, const Psf& psf);
Psf readPsfTiff(const std::string& path);

}  // namespace fluorosim
