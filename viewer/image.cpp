#include "image.hpp"

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>
#include <png.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace granmix::viewer {
namespace fs = std::filesystem;

Image from_image_data(vtkImageData* data) {
  Image img;
  int dims[3];
  data->GetDimensions(dims);
  img.width = dims[0];
  img.height = dims[1];
  const int nc = data->GetNumberOfScalarComponents();
  auto* src = static_cast<const unsigned char*>(data->GetScalarPointer());
  if (src == nullptr || nc < 3 || data->GetScalarType() != VTK_UNSIGNED_CHAR)
    throw std::runtime_error("image has no 8-bit RGB pixels");
  img.rgb.resize(static_cast<std::size_t>(img.width) * static_cast<std::size_t>(img.height) * 3);
  for (int y = 0; y < img.height; ++y) {
    const unsigned char* row = src + static_cast<std::size_t>(img.height - 1 - y) * img.width * nc;
    std::uint8_t* out = &img.rgb[static_cast<std::size_t>(y) * img.width * 3];
    for (int x = 0; x < img.width; ++x)
      for (int c = 0; c < 3; ++c) out[x * 3 + c] = row[x * nc + c];
  }
  return img;
}

Image downsample(const Image& image, int factor) {
  if (factor <= 1) return image;
  Image out;
  out.width = image.width / factor;
  out.height = image.height / factor;
  out.rgb.resize(static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height) * 3);
  const int area = factor * factor;
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x)
      for (int c = 0; c < 3; ++c) {
        int sum = 0;
        for (int dy = 0; dy < factor; ++dy)
          for (int dx = 0; dx < factor; ++dx) sum += image.at(x * factor + dx, y * factor + dy)[c];
        out.rgb[(static_cast<std::size_t>(y) * out.width + x) * 3 + c] = static_cast<std::uint8_t>((sum + area / 2) / area);
      }
  return out;
}

namespace {

// The PNG writer's state, destroyed however the encoding ends.
struct PngWriter {
  png_structp png = nullptr;
  png_infop info = nullptr;
  ~PngWriter() { png_destroy_write_struct(&png, info ? &info : nullptr); }
};

extern "C" void append_to_string(png_structp png, png_bytep data, png_size_t size) {
  auto* out = static_cast<std::string*>(png_get_io_ptr(png));
  bool failed = false;
  try {
    out->append(reinterpret_cast<const char*>(data), size);
  } catch (...) {
    failed = true;
  }
  if (failed) png_error(png, "out of memory");  // longjmps: called outside the handler
}

extern "C" void no_flush(png_structp) {}

// The image as PNG bytes (libpng, zlib level 5), with a pHYs chunk of `dpi`
// when it is positive: the pixels per metre, so that LaTeX or a word
// processor places a figure at its printed size. false when libpng fails
// (its errors return here through longjmp, past no C++ object).
bool encode_with_libpng(const Image& image, double dpi, std::string& out) {
  PngWriter w;
  w.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  if (w.png) w.info = png_create_info_struct(w.png);
  if (!w.png || !w.info) return false;
  if (setjmp(png_jmpbuf(w.png))) return false;
  png_set_write_fn(w.png, &out, append_to_string, no_flush);
  png_set_compression_level(w.png, 5);
  png_set_IHDR(w.png, w.info, static_cast<png_uint_32>(image.width), static_cast<png_uint_32>(image.height), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  if (dpi > 0.0) {
    const auto per_metre = static_cast<png_uint_32>(std::lround(dpi / 0.0254));
    png_set_pHYs(w.png, w.info, per_metre, per_metre, PNG_RESOLUTION_METER);
  }
  png_write_info(w.png, w.info);
  for (int y = 0; y < image.height; ++y) png_write_row(w.png, image.at(0, y));
  png_write_end(w.png, nullptr);
  return true;
}

}  // namespace

std::string encode_png(const Image& image, double dpi, const fs::path& file) {
  if (image.width <= 0 || image.height <= 0 || image.rgb.size() != static_cast<std::size_t>(image.width) * image.height * 3)
    throw std::runtime_error("cannot write '" + file.string() + "': empty image");
  std::string png;
  if (!encode_with_libpng(image, dpi, png))
    throw std::runtime_error("cannot write '" + file.string() + "': PNG encoding failed");
  return png;
}

bool names_a_png(const fs::path& file) {
  std::string extension = file.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return extension == ".png";
}

Image read_png(const fs::path& file) {
  if (!fs::exists(file)) throw std::runtime_error("no such file '" + file.string() + "'");
  vtkNew<vtkPNGReader> reader;
  if (!reader->CanReadFile(file.string().c_str())) throw std::runtime_error("'" + file.string() + "' is not a PNG");
  reader->SetFileName(file.string().c_str());
  reader->Update();
  return from_image_data(reader->GetOutput());
}

}  // namespace granmix::viewer
