#include "engine/image/contact_sheet.h"

#include <algorithm>
#include <stdexcept>

namespace atlas {

Image contact_sheet(const std::vector<Image>& images, int columns, int gap, float fill) {
  if (images.empty()) throw std::invalid_argument("contact sheet: no images");
  const Image& first = images.front();
  for (const Image& im : images)
    if (im.width != first.width || im.height != first.height || im.channels != first.channels)
      throw std::invalid_argument("contact sheet: the images differ in size or channels");
  columns = std::clamp(columns, 1, int(images.size()));
  const int rows = (int(images.size()) + columns - 1) / columns;
  Image sheet = Image::filled(columns * first.width + (columns + 1) * gap, rows * first.height + (rows + 1) * gap,
                              first.channels, fill);
  for (size_t k = 0; k < images.size(); ++k) {
    const int ox = gap + int(k % columns) * (first.width + gap), oy = gap + int(k / columns) * (first.height + gap);
    for (int y = 0; y < first.height; ++y)
      std::copy_n(&images[k].pixels[size_t(y) * first.width * first.channels], size_t(first.width) * first.channels,
                  &sheet.pixels[(size_t(oy + y) * sheet.width + ox) * first.channels]);
  }
  return sheet;
}

}  // namespace atlas
