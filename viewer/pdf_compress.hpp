// Deflate the streams of a PDF written by GL2PS. Debian's GL2PS is built
// without zlib, so VTK's vector export writes every stream raw: the white
// page raster that VTK's OpenGL2 exporter always embeds (1 MB for a 2 x 2
// figure) and the outlines of the text. This rewrites such a file with each
// unfiltered stream /FlateDecode-compressed and a new cross-reference table;
// the drawing is unchanged, the file about ten times smaller.
#pragma once

#include <map>
#include <string>

namespace granmix::viewer {

// Returns the compressed PDF, or `pdf` itself unchanged when it is not laid
// out as expected (a classic xref table, objects at its offsets, direct or
// indirect /Length): the result is always a valid file when the input is.
std::string deflate_pdf_streams(const std::string& pdf);

// For tests: every object of a PDF with a classic xref table, by number, as
// its dictionary text and its stream decoded (inflated when /FlateDecode).
// Empty when an xref offset does not point at its object or a stream does
// not decode: a check that a reader can walk the file.
struct PdfObject {
  std::string dictionary;
  std::string stream;
  bool has_stream = false;
};
std::map<long, PdfObject> pdf_objects(const std::string& pdf);

}  // namespace granmix::viewer
