// Vector files of what a render window draws, through VTK's GL2PS capture
// but without the raster background VTK's exporter puts under every page
// (in VTK 9.1's OpenGL2 backend it always does): charts come out on a
// transparent page, as a journal's layout wants them.
#pragma once

#include <filesystem>
#include <string>

class vtkRenderWindow;

namespace granmix::viewer {

enum class VectorFormat { pdf, svg, eps, ps };

// Writes `window`'s 2-D vector content (charts, text) to `file` (the exact
// name) on a transparent page. Text as text in SVG; in PDF and PostScript as
// glyph outlines (glyph_outlines.hpp): GL2PS writes their text in the 14
// standard fonts only, without Greek letters and with other widths than the
// ones the layout measured. 3-D props are left out: this is for figures.
// Returns false when GL2PS fails or the file cannot be written.
bool write_gl2ps_page(vtkRenderWindow* window, const std::filesystem::path& file, VectorFormat format,
                      const char* title);

// GL2PS writes each text of an SVG as <text ...>TEXT</text> with TEXT as
// given, so a label holding '<' or '&' made the file malformed XML. Returns
// `svg` with '&', '<' and '>' in every text element's content written as
// entities.
std::string escape_gl2ps_svg_text(const std::string& svg);

}  // namespace granmix::viewer
