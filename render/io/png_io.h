#pragma once
// 8-bit PNG for quick looks (stb_image_write), auto-contrast from min to max.
#include <string>

#include "render/base/image.h"

namespace fluorosim {

// Writes the image atomically; a stack is written plane by plane by the caller.
void writePng(const std::string& path, const Image& image);

}  // namespace fluorosim
