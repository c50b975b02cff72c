// Text in a vector file as filled glyph outlines, for PDF and PostScript
// pages captured through GL2PS (gl2ps_page.hpp). GL2PS writes text there in
// the 14 standard fonts only (no Greek, another font's widths), and VTK
// 9.1's own outlines leave out every character beyond ASCII (its UTF-8
// string path skips them; the deprecated vtkUnicodeString path does not),
// so labels are written as outlines here, one run at a time.
#pragma once

#include <string>

class vtkTextProperty;

namespace granmix::viewer {

// True while a GL2PS capture of a PDF or PostScript page runs: text must go
// through draw_glyph_outlines (an SVG page keeps text as text).
bool glyph_outlines_wanted();
// During such a capture: `utf8` in `tprop`'s font, size, colour and
// orientation (left and bottom justified), its box's bottom left corner at
// window pixel (x, y).
void draw_glyph_outlines(vtkTextProperty* tprop, const std::string& utf8, double x, double y, int dpi);

}  // namespace granmix::viewer
