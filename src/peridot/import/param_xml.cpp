// A Peridigm deck in Teuchos ParameterList XML, read with expat:
//   <ParameterList name="Peridigm">
//     <ParameterList name="Materials"> ... </ParameterList>
//     <Parameter name="Density" type="double" value="7800.0"/>
//   </ParameterList>
// The outer list is the deck's root (an outer list that holds only a list named "Peridigm" is
// unwrapped). Every error names the file and the line expat or the element gives.
#include <expat.h>
#include <fmt/format.h>

#include <cstring>
#include <functional>
#include <memory>

#include "peridot/import/param_tree.hpp"

namespace peridot::peridigm {

namespace {

struct XmlState {
  XML_Parser parser = nullptr;
  std::string file;
  std::vector<Param*> stack;  // the open lists
  Param root;
  bool have_root = false;
  std::string error;  // the first error met in a handler (the parse is stopped)
  int error_line = 0;
};

std::string attribute(const XML_Char** atts, const char* name, bool& found) {
  for (int k = 0; atts[k]; k += 2)
    if (std::strcmp(atts[k], name) == 0) {
      found = true;
      return atts[k + 1];
    }
  found = false;
  return {};
}

void fail(XmlState& s, const std::string& message) {
  if (s.error.empty()) {
    s.error = message;
    s.error_line = static_cast<int>(XML_GetCurrentLineNumber(s.parser));
  }
  XML_StopParser(s.parser, XML_FALSE);
}

Param* add_child(XmlState& s, Param&& p) {
  Param& parent = *s.stack.back();
  for (const Param& c : parent.children)
    if (c.name == p.name) {
      fail(s, fmt::format("'{}' is given twice in '{}' (first at line {})", p.name, parent.path,
                          c.line));
      return nullptr;
    }
  p.path = parent.path + "." + p.name;
  parent.children.push_back(std::move(p));
  return &parent.children.back();
}

void on_start(void* user, const XML_Char* element, const XML_Char** atts) {
  auto& s = *static_cast<XmlState*>(user);
  const int line = static_cast<int>(XML_GetCurrentLineNumber(s.parser));
  const std::string tag = element;
  bool has_name = false;
  const std::string name = attribute(atts, "name", has_name);
  if (!s.stack.empty() && s.stack.back() == nullptr)
    return fail(s, fmt::format("<{}> inside a <Parameter>: a parameter holds no elements", tag));
  if (tag == "ParameterList") {
    if (s.stack.empty()) {
      if (s.have_root) return fail(s, "a second outer <ParameterList>: a deck has one");
      s.have_root = true;
      s.root.is_list = true;
      s.root.name = has_name ? name : "Peridigm";
      s.root.path = "Peridigm";
      s.root.line = line;
      s.stack.push_back(&s.root);
      return;
    }
    if (!has_name) return fail(s, "a <ParameterList> inside another needs a name attribute");
    Param p;
    p.name = name;
    p.is_list = true;
    p.line = line;
    Param* added = add_child(s, std::move(p));
    // The children vector of the parent may grow later, but the parent's children are only
    // added while this list is open and closed: the pointer stays valid until the list ends.
    if (added) s.stack.push_back(added);
    return;
  }
  if (tag == "Parameter") {
    if (s.stack.empty()) return fail(s, "a <Parameter> outside any <ParameterList>");
    bool has_type = false, has_value = false;
    Param p;
    p.name = name;
    p.type = attribute(atts, "type", has_type);
    p.value = attribute(atts, "value", has_value);
    p.line = line;
    if (!has_name) return fail(s, "a <Parameter> needs a name attribute");
    if (!has_value) return fail(s, fmt::format("<Parameter name=\"{}\"> has no value", name));
    add_child(s, std::move(p));
    s.stack.push_back(nullptr);  // a Parameter has no children: a marker until it closes
    return;
  }
  fail(s, fmt::format("unknown element <{}>: a Peridigm XML deck holds <ParameterList> and "
                      "<Parameter> elements",
                      tag));
}

void on_end(void* user, const XML_Char*) {
  auto& s = *static_cast<XmlState*>(user);
  if (!s.stack.empty()) s.stack.pop_back();
}

}  // namespace

Param read_param_xml(const std::string& text, const std::string& file) {
  XmlState s;
  s.file = file;
  std::unique_ptr<XML_ParserStruct, void (*)(XML_Parser)> parser(XML_ParserCreate(nullptr),
                                                                 XML_ParserFree);
  if (!parser) throw InputError(SourceLoc{file, 0, 0, ""}, "cannot create an XML parser");
  s.parser = parser.get();
  XML_SetUserData(parser.get(), &s);
  XML_SetElementHandler(parser.get(), on_start, on_end);
  const auto status = XML_Parse(parser.get(), text.data(), static_cast<int>(text.size()), 1);
  if (!s.error.empty())
    throw InputError(SourceLoc{file, s.error_line, 0, ""}, "malformed Peridigm XML: " + s.error);
  if (status != XML_STATUS_OK)
    throw InputError(
        SourceLoc{file, static_cast<int>(XML_GetCurrentLineNumber(parser.get())),
                  static_cast<int>(XML_GetCurrentColumnNumber(parser.get())) + 1, ""},
        std::string("malformed XML: ") + XML_ErrorString(XML_GetErrorCode(parser.get())));
  if (!s.have_root)
    throw InputError(SourceLoc{file, 1, 0, ""}, "no <ParameterList>: not a Peridigm XML deck");
  // <ParameterList><ParameterList name="Peridigm">...</ParameterList></ParameterList>
  if (s.root.children.size() == 1 && s.root.children[0].is_list &&
      s.root.children[0].name == "Peridigm") {
    Param inner = std::move(s.root.children[0]);
    inner.path = "Peridigm";
    const std::function<void(Param&)> repath = [&](Param& p) {
      for (Param& c : p.children) {
        c.path = p.path + "." + c.name;
        repath(c);
      }
    };
    repath(inner);
    return inner;
  }
  return std::move(s.root);
}

}  // namespace peridot::peridigm
