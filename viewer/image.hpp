// RGB images in memory and as PNG files: what the headless renderer, the
// figures and the live viewer's screenshots and recordings write.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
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

// The image as the bytes of a PNG file (libpng). With `dpi` > 0 the file says
// its print resolution (a pHYs chunk), as a figure's should; without, none
// (frames of a movie, screenshots). Throws std::runtime_error naming `file`,
// the file the bytes are for, when the image is empty or libpng fails.
// (Writing them safely is the program's: src/viewer_io/png_file.hpp.)
std::string encode_png(const Image& image, double dpi, const std::filesystem::path& file);
// Does the name end in .png (in any case)?
bool names_a_png(const std::filesystem::path& file);
// Reads a PNG into RGB (an alpha channel is dropped). Throws std::runtime_error.
Image read_png(const std::filesystem::path& file);

}  // namespace granmix::viewer
