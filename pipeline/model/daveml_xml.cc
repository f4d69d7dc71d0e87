// pugixml helpers for the DAVE-ML reader (see daveml_xml.h).
#include "model/daveml_xml.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdlib>

#include "core/error.h"

namespace aeroid {

DaveMlXmlContext::DaveMlXmlContext(std::string source, std::string_view text)
    : source_(std::move(source)) {
  line_starts_.push_back(0);
  for (size_t i = 0; i < text.size(); ++i)
    if (text[i] == '\n') line_starts_.push_back(static_cast<std::ptrdiff_t>(i + 1));
}

int DaveMlXmlContext::LineOfOffset(std::ptrdiff_t offset) const {
  if (offset < 0) return 0;
  auto it = std::upper_bound(line_starts_.begin(), line_starts_.end(), offset);
  return static_cast<int>(it - line_starts_.begin());
}

std::string DaveMlXmlContext::Where(const pugi::xml_node& node) const {
  std::string where =
      source_ + ":" + std::to_string(LineOf(node)) + " <" + std::string(LocalName(node));
  for (const char* id : {"varID", "bpID", "gtID", "utID", "name"}) {
    pugi::xml_attribute attr = node.attribute(id);
    if (attr) {
      where += std::string(" ") + id + "=\"" + attr.value() + "\"";
      break;
    }
  }
  return where + ">";
}

std::string_view LocalName(const pugi::xml_node& node) {
  std::string_view name = node.name();
  size_t colon = name.find(':');
  return colon == std::string_view::npos ? name : name.substr(colon + 1);
}

pugi::xml_node ChildNamed(const pugi::xml_node& node, std::string_view local_name) {
  for (pugi::xml_node child : node.children())
    if (child.type() == pugi::node_element && LocalName(child) == local_name) return child;
  return pugi::xml_node();
}

std::string ElementText(const pugi::xml_node& node) {
  std::string text;
  for (pugi::xml_node child : node.children())
    if (child.type() == pugi::node_pcdata || child.type() == pugi::node_cdata) {
      text += child.value();
      text += ' ';
    }
  return text;
}

std::string Trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return std::string(s);
}

double ParseDaveMlNumber(std::string_view text, const std::string& where) {
  std::string t = Trim(text);
  if (!t.empty()) {
    errno = 0;
    char* end = nullptr;
    double v = std::strtod(t.c_str(), &end);
    if (end == t.c_str() + t.size() && errno != ERANGE) return v;
  }
  throw InputError(where, "'" + t + "' is not a number",
                   "Write a decimal number such as -0.25 or 1e-3");
}

std::vector<double> ParseDaveMlNumberList(std::string_view text, const std::string& where) {
  std::vector<double> values;
  size_t i = 0;
  auto separator = [](char c) { return c == ',' || std::isspace(static_cast<unsigned char>(c)); };
  while (i < text.size()) {
    while (i < text.size() && separator(text[i])) ++i;
    size_t start = i;
    while (i < text.size() && !separator(text[i])) ++i;
    if (i > start) values.push_back(ParseDaveMlNumber(text.substr(start, i - start), where));
  }
  return values;
}

}  // namespace aeroid
