#include "image.hpp"

#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPNGReader.h>
#include <vtkPNGWriter.h>
#include <vtkUnsignedCharArray.h>
#include <zlib.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>

#include "io/atomic_file.hpp"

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

void put_be32(std::string& bytes, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) bytes.push_back(static_cast<char>((v >> shift) & 0xffu));
}

// A PNG's pHYs chunk (PNG specification, 11.3.5.3): the pixels per metre, so
// that LaTeX or a word processor places a figure at its printed size. It goes
// right after IHDR, which is the first chunk of every PNG (8 bytes of
// signature, then 4 + 4 + 13 + 4 bytes).
void insert_resolution(std::string& png, double dpi) {
  constexpr std::size_t kAfterIhdr = 8 + 25;
  if (png.size() < kAfterIhdr || png.compare(12, 4, "IHDR") != 0) return;
  const auto per_metre = static_cast<std::uint32_t>(std::lround(dpi / 0.0254));
  std::string chunk;
  put_be32(chunk, 9);
  chunk += "pHYs";
  put_be32(chunk, per_metre);
  put_be32(chunk, per_metre);
  chunk.push_back(1);  // unit: the metre
  const auto* typed = reinterpret_cast<const Bytef*>(chunk.data() + 4);
  put_be32(chunk, static_cast<std::uint32_t>(crc32(crc32(0L, Z_NULL, 0), typed, 4 + 9)));
  png.insert(kAfterIhdr, chunk);
}

}  // namespace

void write_png(const Image& image, const fs::path& file, double dpi) {
  if (image.width <= 0 || image.height <= 0 || image.rgb.size() != static_cast<std::size_t>(image.width) * image.height * 3)
    throw std::runtime_error("cannot write '" + file.string() + "': empty image");
  io::check_output_path(file);  // names a missing directory (per frame: stats, no trial file)
  vtkNew<vtkImageData> data;
  data->SetDimensions(image.width, image.height, 1);
  data->AllocateScalars(VTK_UNSIGNED_CHAR, 3);
  auto* dst = static_cast<unsigned char*>(data->GetScalarPointer());
  const std::size_t row = static_cast<std::size_t>(image.width) * 3;
  for (int y = 0; y < image.height; ++y)
    std::memcpy(dst + static_cast<std::size_t>(image.height - 1 - y) * row, &image.rgb[static_cast<std::size_t>(y) * row], row);
  vtkNew<vtkPNGWriter> writer;
  writer->SetInputData(data);
  writer->WriteToMemoryOn();
  writer->Write();
  vtkUnsignedCharArray* encoded = writer->GetResult();
  if (writer->GetErrorCode() != 0 || encoded == nullptr || encoded->GetNumberOfValues() == 0)
    throw std::runtime_error("cannot write '" + file.string() + "': PNG encoding failed");
  std::string png(reinterpret_cast<const char*>(encoded->GetPointer(0)),
                  static_cast<std::size_t>(encoded->GetNumberOfValues()));
  if (dpi > 0.0) insert_resolution(png, dpi);
  io::AtomicFile out(file);
  io::write_text(out, png);  // throws OutputError (a std::runtime_error) naming `file`, e.g. on a full disk
  out.commit(io::AtomicFile::Sync::no);  // a frame per commit: renamed, not flushed to disk (see commit)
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
