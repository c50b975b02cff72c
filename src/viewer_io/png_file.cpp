#include "viewer_io/png_file.hpp"

#include "io/atomic_file.hpp"

namespace granmix::viewer_io {

void write_png(const viewer::Image& image, const std::filesystem::path& file, double dpi) {
  io::check_output_path(file);  // names a missing directory (per frame: stats, no trial file)
  const std::string png = viewer::encode_png(image, dpi, file);
  io::AtomicFile out(file);
  io::write_text(out, png);  // throws OutputError (a std::runtime_error) naming `file`, e.g. on a full disk
  out.commit(io::AtomicFile::Sync::no);  // a frame per commit: renamed, not flushed to disk (see commit)
}

}  // namespace granmix::viewer_io
