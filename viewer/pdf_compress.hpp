// Finish a PDF written by GL2PS. Debian's GL2PS is built without zlib, so
// VTK's vector export writes every stream raw (the outlines of the text
// alone are hundreds of kB), and GL2PS writes graphics states a reader
// rejects (states it never defines, opacity as a bare `ca` operator). qpdf
// (libqpdf) rewrites such a file with every stream /FlateDecode-compressed
// and valid graphics states; the file is some fifty times smaller and free
// of reader errors, and groups meant to be translucent are drawn so.
#pragma once

#include <string>

namespace granmix::viewer {

// Returns the finished PDF, or `pdf` itself unchanged when qpdf cannot
// read it without complaint (then nothing is rewritten from a guess).
std::string finish_gl2ps_pdf(const std::string& pdf);

}  // namespace granmix::viewer
