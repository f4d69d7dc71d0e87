// Small pugixml helpers shared by the DAVE-ML parser: line numbers from byte
// offsets, namespace-free element names, element text with comments skipped,
// number lists, and the "file:line <element id>" text messages start with.
// Internal to the DAVE-ML reader (pugixml stays a private dependency).
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include <pugixml.hpp>

namespace aeroid {

class DaveMlXmlContext {
 public:
  DaveMlXmlContext(std::string source, std::string_view text);

  const std::string& source() const { return source_; }
  // 1-based line of a byte offset into the parsed text.
  int LineOfOffset(std::ptrdiff_t offset) const;
  int LineOf(const pugi::xml_node& node) const { return LineOfOffset(node.offset_debug()); }
  // "F16_aero.dml:263 <variableDef varID="vt">" for messages.
  std::string Where(const pugi::xml_node& node) const;

 private:
  std::string source_;
  std::vector<std::ptrdiff_t> line_starts_;
};

// Element name without a namespace prefix ("mathml:apply" -> "apply").
std::string_view LocalName(const pugi::xml_node& node);
// Child element with this local name (first one), or an empty node.
pugi::xml_node ChildNamed(const pugi::xml_node& node, std::string_view local_name);
// Concatenated character data of the element's direct text children.
std::string ElementText(const pugi::xml_node& node);
// Whitespace-trimmed copy.
std::string Trim(std::string_view s);
// A number; throws InputError naming `where` if `text` is not one.
double ParseDaveMlNumber(std::string_view text, const std::string& where);
// Comma- and/or whitespace-separated numbers.
std::vector<double> ParseDaveMlNumberList(std::string_view text, const std::string& where);

}  // namespace aeroid
