// Contact sheets and filmstrips: images laid out on a grid.
#pragma once

#include <vector>

#include "engine/image/image.h"

namespace atlas {

/// `images` (all of one size and channel count) left to right, top to bottom, `columns` to a
/// row, with `gap` pixels of `fill` between and around them. Throws std::invalid_argument when
/// there are none or their sizes differ.
Image contact_sheet(const std::vector<Image>& images, int columns, int gap, float fill);

}  // namespace atlas
