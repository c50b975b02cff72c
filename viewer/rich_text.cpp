#include "rich_text.hpp"

#include <vtkContext2D.h>
#include <vtkOpenGLGL2PSHelper.h>
#include <vtkNew.h>
#include <vtkStdString.h>
#include <vtkTextProperty.h>
#include <vtkTextRenderer.h>

#include <algorithm>
#include <array>
#include <cctype>

#include "glyph_outlines.hpp"

namespace granmix::viewer::rich {
namespace {

// Script size and baseline shifts, in units of the enclosing font size:
// about TeX's for text style (The TeXbook, appendix G: sup ~0.4, sub ~0.15
// of the quad), the subscript a little lower so that it reads at 6 pt.
constexpr double kScriptSize = 0.7;
constexpr double kSuperscriptRise = 0.38;
constexpr double kSubscriptDrop = 0.2;
// DejaVu Sans's capital height, 1493/2048 of its em.
constexpr double kCapHeight = 0.729;

bool is_letter(char c) { return std::isalpha(static_cast<unsigned char>(c)) != 0; }
// Letters, digits and the bytes of non-ASCII characters (an accented letter).
bool is_wordish(char c) { return std::isalnum(static_cast<unsigned char>(c)) != 0 || (c & 0x80) != 0; }

// The length of the UTF-8 sequence that starts with byte c.
std::size_t utf8_length(char c) {
  const auto u = static_cast<unsigned char>(c);
  if (u < 0x80) return 1;
  if ((u >> 5) == 0x6) return 2;
  if ((u >> 4) == 0xe) return 3;
  if ((u >> 3) == 0x1e) return 4;
  return 1;
}

class Parser {
 public:
  explicit Parser(std::string_view s) : s_(s), unicode_(style::have_unicode_font()) {}
  std::vector<Run> run() {
    sequence(1.0, 0.0, false);
    return std::move(out_);
  }

 private:
  void emit(std::string_view text, double size, double shift) {
    if (text.empty()) return;
    if (!out_.empty() && out_.back().size == size && out_.back().shift == shift) out_.back().text += text;
    else out_.push_back(Run{std::string(text), size, shift});
  }

  // Until the end, or the '}' that closes a group (consumed).
  void sequence(double size, double shift, bool in_group) {
    while (i_ < s_.size()) {
      const char c = s_[i_];
      if (c == '}') {
        ++i_;
        if (in_group) return;
        continue;  // a stray closing brace is dropped
      }
      if (c == '{') {
        ++i_;
        sequence(size, shift, true);
      } else if (c == '_' || c == '^') {
        ++i_;
        atom(size * kScriptSize, shift + (c == '^' ? kSuperscriptRise : -kSubscriptDrop) * size);
      } else if (c == '\\' || is_letter(c)) {
        word(size, shift, false);
      } else if (c == '-' && is_minus(i_)) {
        ++i_;
        emit(unicode_ ? "\xe2\x88\x92" : "-", size, shift);
      } else {
        character(size, shift);
      }
    }
  }

  // What a _ or ^ applies to: a group, a Greek word, or one character.
  void atom(double size, double shift) {
    if (i_ >= s_.size()) return;
    const char c = s_[i_];
    if (c == '{') {
      ++i_;
      sequence(size, shift, true);
    } else if (is_letter(c)) {
      word(size, shift, true);
    } else if (c == '-' && i_ + 1 < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_ + 1]))) {
      ++i_;  // "10^-3": the sign and its digits
      emit(unicode_ ? "\xe2\x88\x92" : "-", size, shift);
      while (i_ < s_.size() && std::isdigit(static_cast<unsigned char>(s_[i_]))) emit(s_.substr(i_++, 1), size, shift);
    } else if (c == '\\') {
      escaped(size, shift);
    } else {
      character(size, shift);
    }
  }

  // A run of letters (escaped letters included): a Greek letter when it is
  // the whole run, unescaped, and names one. With `one` (after _ or ^), a
  // run that is not Greek gives its first letter only.
  void word(double size, double shift, bool one) {
    std::string letters;
    bool any_escaped = false;
    std::size_t j = i_;
    while (j < s_.size()) {
      if (s_[j] == '\\' && j + 1 < s_.size() && is_letter(s_[j + 1])) {
        any_escaped = true;
        letters += s_[j + 1];
        j += 2;
      } else if (is_letter(s_[j])) {
        letters += s_[j++];
      } else {
        break;
      }
    }
    if (letters.empty()) {  // a backslash before something else
      escaped(size, shift);
      return;
    }
    if (!any_escaped) {
      if (const char* glyph = style::greek_letter(letters)) {
        emit(unicode_ ? std::string_view(glyph) : std::string_view(letters), size, shift);
        i_ = j;
        return;
      }
    }
    if (one) {
      if (s_[i_] == '\\') ++i_;
      emit(s_.substr(i_++, 1), size, shift);
      return;
    }
    emit(letters, size, shift);
    i_ = j;
  }

  void escaped(double size, double shift) {
    ++i_;  // the backslash
    if (i_ < s_.size()) character(size, shift);
  }

  void character(double size, double shift) {
    const std::size_t n = std::min(utf8_length(s_[i_]), s_.size() - i_);
    emit(s_.substr(i_, n), size, shift);
    i_ += n;
  }

  // A hyphen that starts a number or a term: not after a letter or digit,
  // and before a digit, a point or a letter.
  bool is_minus(std::size_t k) const {
    if (k > 0 && is_wordish(s_[k - 1])) return false;
    if (k + 1 >= s_.size()) return false;
    const char next = s_[k + 1];
    return std::isalnum(static_cast<unsigned char>(next)) || next == '.';
  }

  std::string_view s_;
  std::size_t i_ = 0;
  bool unicode_;
  std::vector<Run> out_;
};

void set_font(vtkTextProperty* t, int font_px, const style::Rgb& color, bool vertical) {
  style::apply_font(t, font_px);
  t->SetColor(color[0] / 255.0, color[1] / 255.0, color[2] / 255.0);
  t->SetJustificationToLeft();
  t->SetVerticalJustificationToBottom();
  t->SetOrientation(vertical ? 90.0 : 0.0);
}

struct FontMetrics {
  double ascent = 0.0, descent = 0.0;  // from the baseline, both positive
};

// Width of the text's box as VTK's text renderer measures it.
double box_width(vtkTextProperty* t, const std::string& text, int dpi, FontMetrics* m = nullptr) {
  vtkTextRenderer* tren = vtkTextRenderer::GetInstance();
  vtkTextRenderer::Metrics metrics;
  if (!tren || !tren->GetMetrics(t, vtkStdString(text), metrics, dpi)) return 0.0;
  if (m) {
    m->ascent = metrics.Ascent[1];
    m->descent = -metrics.Descent[1];
  }
  return metrics.BoundingBox[1] - metrics.BoundingBox[0] + 1;
}

// The pen's advance over `text`: the box of text + "x" less that of "x"
// (a box ends at the last glyph's ink, not at its advance).
double advance(vtkTextProperty* t, const std::string& text, int dpi) {
  return box_width(t, text + "x", dpi) - box_width(t, "x", dpi);
}

// Offsets of a label's baseline start from the anchor, along the text (du)
// and across it (dv, up the glyphs).
std::array<double, 2> anchor_offsets(const Layout& l, const Placement& p) {
  double du = 0.0, dv = 0.0;
  if (p.h == HAlign::center) du = -0.5 * l.width;
  else if (p.h == HAlign::right) du = -l.width;
  switch (p.v) {
    case VAlign::baseline: break;
    case VAlign::bottom: dv = l.descent; break;
    case VAlign::top: dv = -l.ascent; break;
    case VAlign::middle: dv = -0.5 * kCapHeight * l.font_px; break;
  }
  return {du, dv};
}

}  // namespace

std::vector<Run> parse(std::string_view markup) { return Parser(markup).run(); }

std::string escape(std::string_view literal) {
  std::string out;
  for (std::size_t k = 0; k < literal.size(); ++k) {
    const char c = literal[k];
    const bool starts_word = is_letter(c) && (k == 0 || !is_letter(literal[k - 1]));
    if (c == '_' || c == '^' || c == '{' || c == '}' || c == '\\' || starts_word) out += '\\';
    out += c;
  }
  return out;
}

std::string plain(std::string_view markup) {
  std::string out;
  for (std::size_t k = 0; k < markup.size(); ++k) {
    const char c = markup[k];
    if (c == '{' || c == '}') continue;
    if (c == '\\' && k + 1 < markup.size()) {
      out += markup[++k];
      continue;
    }
    out += c;
  }
  return out;
}

Layout layout(std::string_view markup, int font_px, int dpi) {
  Layout l;
  l.font_px = font_px;
  vtkNew<vtkTextProperty> t;
  double x = 0.0;
  bool first = true;
  for (const Run& r : parse(markup)) {
    const int px = std::max(1, static_cast<int>(std::lround(font_px * r.size)));
    set_font(t, px, style::kText, false);
    FontMetrics m;
    box_width(t, r.text, dpi, &m);
    const double rise = r.shift * font_px;
    l.runs.push_back(PlacedRun{r.text, px, x, rise, m.descent});
    x += advance(t, r.text, dpi);
    l.ascent = first ? rise + m.ascent : std::max(l.ascent, rise + m.ascent);
    l.descent = first ? m.descent - rise : std::max(l.descent, m.descent - rise);
    first = false;
  }
  l.width = x;
  return l;
}

std::array<double, 4> box(const Layout& l, const Placement& p) {
  const auto [du, dv] = anchor_offsets(l, p);
  if (!p.vertical) return {p.x + du, p.y + dv - l.descent, p.x + du + l.width, p.y + dv + l.ascent};
  // Turned a quarter counter-clockwise: along the text is up, up the glyphs is left.
  return {p.x - dv - l.ascent, p.y + du, p.x - dv + l.descent, p.y + du + l.width};
}

std::array<double, 4> draw(vtkContext2D* painter, const Layout& l, const Placement& p, const style::Rgb& color,
                           const std::array<double, 2>& page_origin) {
  const auto [du, dv] = anchor_offsets(l, p);
  vtkTextProperty* t = painter->GetTextProp();
  // A vector capture takes text in window pixels; the painter's are the viewport's.
  vtkOpenGLGL2PSHelper* gl2ps = vtkOpenGLGL2PSHelper::GetInstance();
  const bool capture = gl2ps && gl2ps->GetActiveState() == vtkOpenGLGL2PSHelper::Capture;
  const double ox = capture ? page_origin[0] : 0.0, oy = capture ? page_origin[1] : 0.0;
  const bool outlines = capture && glyph_outlines_wanted();
  for (const PlacedRun& r : l.runs) {
    set_font(t, r.font_px, color, p.vertical);
    // DrawString's anchor (left, bottom) is the bottom of the run's box, its
    // descent below its baseline.
    const double u = du + r.x, v = dv + r.rise - r.descent;
    const double x = ox + (p.vertical ? p.x - v : p.x + u), y = oy + (p.vertical ? p.y + u : p.y + v);
    if (outlines) draw_glyph_outlines(t, r.text, x, y, 72);
    else painter->DrawString(static_cast<float>(x), static_cast<float>(y), r.text);
  }
  t->SetOrientation(0.0);
  return box(l, p);
}

}  // namespace granmix::viewer::rich
