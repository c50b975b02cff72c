// PNG files of viewer/'s images, written atomically: what `granmix render`,
// `granmix figures` and the live viewer's screenshots and recordings write.
#pragma once

#include <filesystem>

#include "image.hpp"

namespace granmix::viewer_io {

// Writes the image as a PNG under a temporary name beside `file`, then renames
// it (io::AtomicFile): a killed program never leaves a truncated PNG under the
// final name, which a movie encoder reading frame_%05d.png would take for a
// frame. The directory must exist. Throws std::runtime_error naming `file`.
// With `dpi` > 0 the file says its print resolution (a pHYs chunk), as a
// figure's should; without, none (frames of a movie, screenshots).
void write_png(const viewer::Image& image, const std::filesystem::path& file, double dpi = 0.0);

}  // namespace granmix::viewer_io
