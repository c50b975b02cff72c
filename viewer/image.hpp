// RGB images in memory and as PNG files: what the headless renderer, the
// figures and the live viewer's screenshots and recordings write.
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

class vtkImageData;

namespace granmix::viewer {

// RGB pixels, top row first.
struct Image {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> rgb;  // [(y * width + x) * 3 + c]
  const std::uint8_t* at(int x, int y) const {
    return &rgb[(static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x)) * 3];
  }
};

// vtkImageData (bottom row first, 3 or 4 components of 8 bits) as an Image.
// Throws std::runtime_error for any other kind of image.
Image from_image_data(vtkImageData* data);

// The image averaged over factor x factor blocks (a supersampled drawing
// brought down to its size); the size is divided by `factor`, rounding down.
Image downsample(const Image& image, int factor);

// Writes the image as a PNG under a temporary name beside `file`, then renames
// it (io::AtomicFile): a killed program never leaves a truncated PNG under the
// final name, which a movie encoder reading frame_%05d.png would take for a
// frame. The directory must exist. Throws std::runtime_error naming `file`.
// With `dpi` > 0 the file says its print resolution (a pHYs chunk), as a
// figure's should; without, none (frames of a movie, screenshots).
void write_png(const Image& image, const std::filesystem::path& file, double dpi = 0.0);
// Does the name end in .png (in any case)?
bool names_a_png(const std::filesystem::path& file);
// Reads a PNG into RGB (an alpha channel is dropped). Throws std::runtime_error.
Image read_png(const std::filesystem::path& file);

}  // namespace granmix::viewer
