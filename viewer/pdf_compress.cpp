#include "pdf_compress.hpp"

#include <zlib.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <optional>
#include <regex>
#include <vector>

namespace granmix::viewer {
namespace {

struct Object {
  long number = 0;
  std::size_t begin = 0;  // offset of "N 0 obj"
  std::size_t end = 0;    // just past "endobj"
};

// The integer in `s` starting at `pos` (after spaces), or nothing.
std::optional<long> integer_at(const std::string& s, std::size_t pos) {
  while (pos < s.size() && (s[pos] == ' ' || s[pos] == '\n' || s[pos] == '\r')) ++pos;
  std::size_t end = pos;
  while (end < s.size() && s[end] >= '0' && s[end] <= '9') ++end;
  if (end == pos) return std::nullopt;
  return std::strtol(s.c_str() + pos, nullptr, 10);
}

std::optional<std::string> deflate(const std::string& data) {
  uLongf size = compressBound(static_cast<uLong>(data.size()));
  std::string out(size, '\0');
  if (compress2(reinterpret_cast<Bytef*>(out.data()), &size, reinterpret_cast<const Bytef*>(data.data()),
                static_cast<uLong>(data.size()), 9) != Z_OK)
    return std::nullopt;
  out.resize(size);
  return out;
}

// The in-use objects of the classic cross-reference table that startxref
// points at, the table's size and where the trailer starts; false when the
// file is not laid out so.
bool read_xref(const std::string& pdf, std::vector<Object>* objects, long* count, std::size_t* trailer,
               std::size_t* startxref) {
  const std::size_t sx = pdf.rfind("startxref");
  if (sx == std::string::npos) return false;
  const auto xref_at = integer_at(pdf, sx + 9);
  if (!xref_at || static_cast<std::size_t>(*xref_at) >= pdf.size() || pdf.compare(*xref_at, 4, "xref") != 0) return false;
  std::size_t p = static_cast<std::size_t>(*xref_at) + 4;
  const auto first = integer_at(pdf, p);
  if (!first || *first != 0) return false;
  p = pdf.find_first_of(" ", pdf.find_first_not_of("\r\n ", p));
  const auto n = integer_at(pdf, p);
  if (!n || *n < 1 || *n > 1000000) return false;
  p = pdf.find('\n', p) + 1;
  for (long i = 0; i < *n; ++i, p += 20) {
    if (p + 20 > pdf.size()) return false;
    if (pdf[p + 17] != 'n') continue;  // a free entry
    Object o;
    o.number = i;
    o.begin = static_cast<std::size_t>(std::strtol(pdf.c_str() + p, nullptr, 10));
    const std::string head = std::to_string(i) + " 0 obj";
    if (o.begin >= pdf.size() || pdf.compare(o.begin, head.size(), head) != 0) return false;
    const std::size_t e = pdf.find("endobj", o.begin);
    if (e == std::string::npos) return false;
    o.end = e + 6;
    objects->push_back(o);
  }
  *count = *n;
  *trailer = pdf.find("trailer", static_cast<std::size_t>(*xref_at));
  *startxref = sx;
  return *trailer != std::string::npos && !objects->empty();
}

// An object's dictionary and the extent of its stream data, if it has one.
struct Parts {
  std::size_t dict_open = 0, dict_close = 0;  // "<<" ... ">>" (past it)
  bool has_stream = false;
  std::size_t data_begin = 0, data_end = 0;
  std::smatch length;  // the /Length entry in the dictionary text
  std::string dictionary;
  std::size_t object_end = 0;  // just past "endobj"
};

bool split(const std::string& pdf, const Object& o, const std::map<long, long>& values, Parts* out) {
  static const std::regex length_re(R"(/Length\s+(\d+)(\s+0\s+R)?)");
  const std::size_t body = o.begin + std::to_string(o.number).size() + 6;
  const std::size_t st = pdf.find("stream", body);
  out->dict_open = pdf.find("<<", body);
  out->has_stream = st != std::string::npos && st < o.end && out->dict_open < st;
  out->object_end = o.end;
  if (!out->has_stream) return true;
  const std::size_t close = pdf.rfind(">>", st);
  if (close == std::string::npos || close < out->dict_open) return false;
  out->dict_close = close + 2;
  out->dictionary = pdf.substr(out->dict_open, out->dict_close - out->dict_open);
  if (!std::regex_search(out->dictionary, out->length, length_re)) return false;
  long length = std::stol(out->length[1]);
  if (out->length[2].matched) {
    const auto it = values.find(length);
    if (it == values.end()) return false;
    length = it->second;
  }
  std::size_t s = st + 6;
  if (pdf.compare(s, 2, "\r\n") == 0) s += 2;
  else if (s < pdf.size() && pdf[s] == '\n') s += 1;
  out->data_begin = s;
  out->data_end = s + static_cast<std::size_t>(length);
  if (out->data_end > pdf.size()) return false;
  // "endstream" right after the data (bytes inside the data may look like
  // "endobj", so the object ends after it, not at the first "endobj").
  const std::size_t es = pdf.find_first_not_of("\r\n ", out->data_end);
  if (es == std::string::npos || pdf.compare(es, 9, "endstream") != 0) return false;
  const std::size_t eo = pdf.find("endobj", es);
  if (eo == std::string::npos) return false;
  out->object_end = eo + 6;
  return true;
}

// Objects that are a bare integer (indirect stream lengths).
std::map<long, long> integer_objects(const std::string& pdf, const std::vector<Object>& objects) {
  std::map<long, long> values;
  for (const Object& o : objects) {
    const std::size_t body = o.begin + std::to_string(o.number).size() + 6;
    const std::size_t st = pdf.find("stream", body);
    if (st != std::string::npos && st < o.end) continue;
    if (const auto v = integer_at(pdf, body)) values[o.number] = *v;
  }
  return values;
}

std::optional<std::string> inflate(const std::string& data) {
  z_stream z{};
  if (inflateInit(&z) != Z_OK) return std::nullopt;
  std::string out;
  char buf[65536];
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(data.data()));
  z.avail_in = static_cast<uInt>(data.size());
  int rc = Z_OK;
  while (rc == Z_OK) {
    z.next_out = reinterpret_cast<Bytef*>(buf);
    z.avail_out = sizeof buf;
    rc = ::inflate(&z, Z_NO_FLUSH);
    out.append(buf, sizeof buf - z.avail_out);
  }
  inflateEnd(&z);
  if (rc != Z_STREAM_END) return std::nullopt;
  return out;
}

}  // namespace

std::string deflate_pdf_streams(const std::string& pdf) {
  std::vector<Object> objects;
  long count = 0;
  std::size_t trailer = 0, sx = 0;
  if (!read_xref(pdf, &objects, &count, &trailer, &sx)) return pdf;
  const std::map<long, long> values = integer_objects(pdf, objects);
  std::size_t header_end = objects.front().begin;
  for (const Object& o : objects) header_end = std::min(header_end, o.begin);
  std::string out = pdf.substr(0, header_end);
  std::vector<std::pair<long, std::size_t>> offsets;
  for (const Object& o : objects) {
    offsets.emplace_back(o.number, out.size());
    Parts parts;
    if (!split(pdf, o, values, &parts)) return pdf;
    std::optional<std::string> packed;
    if (parts.has_stream && parts.dictionary.find("/Filter") == std::string::npos)
      packed = deflate(pdf.substr(parts.data_begin, parts.data_end - parts.data_begin));
    if (!packed || packed->size() >= parts.data_end - parts.data_begin) {  // no stream, filtered, or no gain
      out.append(pdf, o.begin, parts.object_end - o.begin);
      out += "\n";
      continue;
    }
    std::string dict = parts.dictionary;
    dict.replace(static_cast<std::size_t>(parts.length.position(0)), static_cast<std::size_t>(parts.length.length(0)),
                 "/Length " + std::to_string(packed->size()) + " /Filter /FlateDecode");
    out += std::to_string(o.number) + " 0 obj\n" + dict + "\nstream\n" + *packed + "\nendstream\nendobj\n";
  }
  // A new cross-reference table with the same numbering.
  const std::size_t xref = out.size();
  out += "xref\n0 " + std::to_string(count) + "\n";
  std::vector<std::size_t> at(static_cast<std::size_t>(count), 0);
  std::vector<bool> used(static_cast<std::size_t>(count), false);
  for (const auto& [n, off] : offsets) {
    at[static_cast<std::size_t>(n)] = off;
    used[static_cast<std::size_t>(n)] = true;
  }
  char line[32];
  for (long i = 0; i < count; ++i) {
    if (used[static_cast<std::size_t>(i)]) std::snprintf(line, sizeof line, "%010zu 00000 n \n", at[static_cast<std::size_t>(i)]);
    else std::snprintf(line, sizeof line, "%010d 65535 f \n", 0);
    out += line;
  }
  out.append(pdf, trailer, sx - trailer);
  out += "startxref\n" + std::to_string(xref) + "\n%%EOF\n";
  return out;
}

std::map<long, PdfObject> pdf_objects(const std::string& pdf) {
  std::vector<Object> objects;
  long count = 0;
  std::size_t trailer = 0, sx = 0;
  if (!read_xref(pdf, &objects, &count, &trailer, &sx)) return {};
  const std::map<long, long> values = integer_objects(pdf, objects);
  std::map<long, PdfObject> out;
  for (const Object& o : objects) {
    Parts parts;
    if (!split(pdf, o, values, &parts)) return {};
    PdfObject& r = out[o.number];
    r.has_stream = parts.has_stream;
    if (!parts.has_stream) {
      const std::size_t body = o.begin + std::to_string(o.number).size() + 6;
      r.dictionary = pdf.substr(body, o.end - 6 - body);
      continue;
    }
    r.dictionary = parts.dictionary;
    r.stream = pdf.substr(parts.data_begin, parts.data_end - parts.data_begin);
    if (parts.dictionary.find("/FlateDecode") != std::string::npos) {
      auto d = inflate(r.stream);
      if (!d) return {};
      r.stream = std::move(*d);
    }
  }
  return out;
}

}  // namespace granmix::viewer
