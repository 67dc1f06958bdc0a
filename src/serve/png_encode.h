#pragma once

#include <string>

#include "render/renderer.h"

namespace lancer::serve {

// The image as the bytes of a PNG file (8-bit RGB), for sending rather than saving.
std::string EncodePng(const render::Image& image);

}  // namespace lancer::serve
