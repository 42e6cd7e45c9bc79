// Reading and comparing images without OpenImageIO: PNG through libpng and EXR through OpenEXR
// (what twintrace writes, and what diff and regress read most), so those verbs start like render.
// Other formats go through the OpenImageIO module (core/image_io.h). The pixels and the
// comparison equal OpenImageIO's (ImageInput::read_image as float, ImageBufAlgo::compare and
// absdiff), checked against it in tests/test_image.cpp.
#pragma once

#include <string>

#include "core/image_io.h"

namespace tt::imageio {

// Every channel of the file as float: PNG natively (palette and low-bit grey expanded, 8 and 16
// bits scaled to [0, 1], no gamma applied; one with alpha through the module, which premultiplies), EXR natively when it has R, G, B (and A) or Y; any
// other file through the module. Throws std::runtime_error naming the path.
Pixels readPixels(const std::string& path);

// ImageBufAlgo::compare over every channel of two images of the same size and channel count.
Comparison comparePixels(const Pixels& a, const Pixels& b, float fail, float warn);

// |a - b| * gain, channel by channel.
Pixels absdiffScaled(const Pixels& a, const Pixels& b, float gain);

}  // namespace tt::imageio
