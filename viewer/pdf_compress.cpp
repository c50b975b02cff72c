// Finishing a PDF written by GL2PS with qpdf. See pdf_compress.hpp.
#include "pdf_compress.hpp"

#include <qpdf/Buffer.hh>
#include <qpdf/QPDF.hh>
#include <qpdf/QPDFObjectHandle.hh>
#include <qpdf/QPDFWriter.hh>

#include <exception>
#include <memory>
#include <regex>
#include <string>

namespace granmix::viewer {
namespace {

QPDFObjectHandle new_graphics_state() {
  QPDFObjectHandle state = QPDFObjectHandle::newDictionary();
  state.replaceKey("/Type", QPDFObjectHandle::newName("/ExtGState"));
  return state;
}

// GL2PS writes a group's opacity as the operators `a ca` and `a CA`, which
// are keys of a graphics state dictionary, not operators (PDF 1.7, 8.4.5):
// readers skip them with an error and draw the group opaque. Each becomes
// `/GSca_k gs` (or `/GSCA_k`) selecting a state that holds the opacity;
// `k` counts on over all of a page's content streams, so no name repeats.
std::string states_for_opacity_operators(const std::string& content, QPDF& pdf, QPDFObjectHandle states, int& k) {
  const std::regex opacity(R"((^|[\s])([0-9]*\.?[0-9]+)\s+(ca|CA)(?=\s))");
  std::string out;
  std::size_t from = 0;
  for (std::sregex_iterator m(content.begin(), content.end(), opacity), end; m != end; ++m, ++k) {
    const std::string key = (*m)[3].str();  // ca (fill) or CA (stroke)
    std::string name("/GS");
    name += key;
    name += '_';
    name += std::to_string(k);
    QPDFObjectHandle state = new_graphics_state();
    std::string slash_key("/");
    slash_key += key;
    state.replaceKey(slash_key, QPDFObjectHandle::newReal((*m)[2].str()));
    states.replaceKey(name, pdf.makeIndirectObject(state));
    out.append(content, from, static_cast<std::size_t>(m->position(0)) - from);
    out += (*m)[1].str();
    out += name;
    out += " gs";
    from = static_cast<std::size_t>(m->position(0) + m->length(0));
  }
  out.append(content, from, std::string::npos);
  return out;
}

// GL2PS selects a graphics state (`/GSn gs`) before every group of
// primitives but writes a resource only for the groups with transparency;
// the others (the text outlines passed through gl2psSpecial) name states
// that do not exist, which a reader reports as an error and a preflight
// rejects. Those groups are opaque, so the missing states are defined
// empty (every entry of a graphics state dictionary is optional): the
// drawing is what every reader shows today.
void define_missing_states(const std::string& content, QPDF& pdf, QPDFObjectHandle states) {
  const std::regex selected(R"(/(\w+)\s+gs\b)");
  for (std::sregex_iterator m(content.begin(), content.end(), selected), end; m != end; ++m) {
    std::string name("/");
    name += (*m)[1].str();
    if (!states.hasKey(name)) states.replaceKey(name, pdf.makeIndirectObject(new_graphics_state()));
  }
}

// Every page's graphics states made valid: opacity through states, every
// selected state defined.
void repair_graphics_states(QPDF& pdf) {
  for (QPDFObjectHandle page : pdf.getAllPages()) {
    QPDFObjectHandle resources = page.getKey("/Resources");
    if (!resources.isDictionary()) continue;
    if (!resources.getKey("/ExtGState").isDictionary())
      resources.replaceKey("/ExtGState", QPDFObjectHandle::newDictionary());
    QPDFObjectHandle states = resources.getKey("/ExtGState");
    int opacity_states = 0;
    for (QPDFObjectHandle& stream : page.getPageContents()) {
      const std::shared_ptr<Buffer> data = stream.getStreamData(qpdf_dl_all);
      const std::string content(reinterpret_cast<const char*>(data->getBuffer()), data->getSize());
      const std::string repaired = states_for_opacity_operators(content, pdf, states, opacity_states);
      define_missing_states(repaired, pdf, states);
      if (repaired != content)
        stream.replaceStreamData(repaired, QPDFObjectHandle::newNull(), QPDFObjectHandle::newNull());
    }
  }
}

}  // namespace

std::string finish_gl2ps_pdf(const std::string& pdf) {
  try {
    QPDF reader;
    reader.setSuppressWarnings(true);
    reader.processMemoryFile("figure.pdf", pdf.data(), pdf.size());
    repair_graphics_states(reader);
    QPDFWriter writer(reader);
    writer.setOutputMemory();
    writer.setStreamDataMode(qpdf_s_compress);
    writer.setDeterministicID(true);  // the same drawing gives the same bytes
    writer.write();
    if (reader.anyWarnings()) return pdf;  // read by repairing it: keep what GL2PS wrote
    const std::shared_ptr<Buffer> out = writer.getBufferSharedPointer();
    return std::string(reinterpret_cast<const char*>(out->getBuffer()), out->getSize());
  } catch (const std::exception&) {
    return pdf;
  }
}

}  // namespace granmix::viewer
