// Image ids as COLMAP's database numbers them (colmap::image_t), without depending on COLMAP.
#pragma once

#include <cstdint>

namespace colmapx {

using ImageId = uint32_t;

}  // namespace colmapx
