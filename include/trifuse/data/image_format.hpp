// ImageFormat: how a dataset stores its camera frames on disk.
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace trifuse::data {

/// Encoding of the stereo images of a dataset: lossy JPEG (the default, small) or lossless PNG.
enum class ImageFormat { kJpeg, kPng };

/// File extension with the dot: ".jpg" or ".png".
const char* image_extension(ImageFormat format);

}  // namespace trifuse::data

namespace trifuse::config {
template <class E>
struct EnumNames;
template <>
struct EnumNames<trifuse::data::ImageFormat> {
  static std::vector<std::pair<trifuse::data::ImageFormat, const char*>> items() {
    return {{trifuse::data::ImageFormat::kJpeg, "jpeg"}, {trifuse::data::ImageFormat::kPng, "png"}};
  }
};
}  // namespace trifuse::config
