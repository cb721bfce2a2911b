#include "trifuse/data/image_format.hpp"

namespace trifuse::data {

const char* image_extension(ImageFormat format) { return format == ImageFormat::kPng ? ".png" : ".jpg"; }

}  // namespace trifuse::data
