// Archive manifests in CSV or TOML (see manifest.h and schemas/manifest.md).
#include "io/manifest.h"

#include <algorithm>
#include <charconv>
#include <filesystem>

#include "core/error.h"
#include "core/sha256.h"
#include "core/units.h"
#include "io/delimited_reader.h"
#include "io/options_toml.h"

namespace aeroid {
namespace {

namespace fs = std::filesystem;

std::string Key(const fs::path& p) { return fs::absolute(p).lexically_normal().string(); }

std::string Trim(std::string s) {
  auto sp = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '"'; };
  while (!s.empty() && sp(s.front())) s.erase(s.begin());
  while (!s.empty() && sp(s.back())) s.pop_back();
  return s;
}

std::vector<std::string> SplitCsv(const std::string& line) {
  std::vector<std::string> out;
  size_t start = 0;
  while (true) {
    size_t comma = line.find(',', start);
    out.push_back(
        Trim(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

double ParseDouble(const std::string& s, const std::string& where) {
  double v;
  auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (r.ec != std::errc() || r.ptr != s.data() + s.size())
    throw InputError(where, "'" + s + "' is not a number", "Give a plain number or leave it empty");
  return v;
}

std::map<std::string, std::string> ParseConfiguration(const std::string& s,
                                                      const std::string& where) {
  std::map<std::string, std::string> out;
  size_t start = 0;
  while (start < s.size()) {
    size_t semi = s.find(';', start);
    std::string item =
        Trim(s.substr(start, semi == std::string::npos ? std::string::npos : semi - start));
    start = semi == std::string::npos ? s.size() : semi + 1;
    if (item.empty()) continue;
    size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0)
      throw InputError(where, "configuration item '" + item + "' is not key=value",
                       "Write it like flaps=up;stores=clean");
    out[Trim(item.substr(0, eq))] = Trim(item.substr(eq + 1));
  }
  return out;
}

void Finish(ManifestEntry e, std::optional<double> altitude_raw, const std::string& unit,
            Manifest* m) {
  if (e.file.empty()) throw InputError(e.where, "no file given", "Every entry needs its file");
  if (altitude_raw)
    e.altitude = ConversionToSi(unit.empty() ? "m" : unit, "m", e.where + " altitude_unit")
                     .ToSi(*altitude_raw);
  if (e.mach && (*e.mach < 0 || *e.mach > 5))
    throw InputError(e.where, "mach " + std::to_string(*e.mach) + " is out of range 0..5",
                     "Check the column");
  const std::string key = Key(fs::path(m->path).parent_path() / e.file);
  if (m->index.count(key))
    throw InputError(
        e.where,
        "file '" + e.file + "' is listed twice (first at " + m->entries[m->index[key]].where + ")",
        "Keep one entry per file");
  m->index[key] = m->entries.size();
  m->entries.push_back(std::move(e));
}

void ReadCsv(const std::string& text, Manifest* m) {
  std::vector<std::string> header;
  int line_no = 0;
  size_t pos = 0;
  while (pos <= text.size()) {
    size_t nl = text.find('\n', pos);
    std::string line = text.substr(pos, nl == std::string::npos ? std::string::npos : nl - pos);
    pos = nl == std::string::npos ? text.size() + 1 : nl + 1;
    ++line_no;
    if (Trim(line).empty() || Trim(line)[0] == '#') continue;
    std::vector<std::string> f = SplitCsv(line);
    const std::string where = m->path + ":" + std::to_string(line_no);
    if (header.empty()) {
      header = f;
      for (const auto& h : header)
        if (h != "file" && h != "maneuver_type" && h != "mach" && h != "altitude" &&
            h != "altitude_unit" && h != "configuration")
          throw InputError(where, "unknown column '" + h + "'",
                           "Columns: file, maneuver_type, mach, altitude, altitude_unit, "
                           "configuration");
      if (std::find(header.begin(), header.end(), "file") == header.end())
        throw InputError(where, "the header has no 'file' column",
                         "The first line names the columns, e.g. file,maneuver_type,mach");
      continue;
    }
    if (f.size() != header.size())
      throw InputError(where,
                       "row has " + std::to_string(f.size()) + " fields, the header " +
                           std::to_string(header.size()),
                       "Give every column (empty where unknown)");
    ManifestEntry e;
    e.where = where;
    std::optional<double> alt;
    std::string alt_unit;
    for (size_t i = 0; i < f.size(); ++i) {
      const std::string& h = header[i];
      const std::string w = where + " column '" + h + "'";
      if (h == "file") e.file = f[i];
      if (h == "maneuver_type") e.maneuver_type = f[i];
      if (h == "mach" && !f[i].empty()) e.mach = ParseDouble(f[i], w);
      if (h == "altitude" && !f[i].empty()) alt = ParseDouble(f[i], w);
      if (h == "altitude_unit") alt_unit = f[i];
      if (h == "configuration") e.configuration = ParseConfiguration(f[i], w);
    }
    Finish(std::move(e), alt, alt_unit, m);
  }
}

void ReadToml(const std::string& text, Manifest* m) {
  const toml::table root = ParseTomlString(text, m->path);
  for (const auto& [k, v] : root)
    if (k.str() != "maneuver")
      throw InputError(TomlWhere(m->path, v), "unknown key '" + std::string(k.str()) + "'",
                       "A TOML manifest holds [[maneuver]] tables");
  const toml::node* arr_node = root.get("maneuver");
  if (!arr_node) return;
  const toml::array* arr = arr_node->as_array();
  if (!arr) throw InputError(m->path, "'maneuver' must be [[maneuver]] tables", "");
  for (const toml::node& n : *arr) {
    const toml::table* t = n.as_table();
    const std::string where = TomlWhere(m->path, n);
    if (!t) throw InputError(where, "each [[maneuver]] must be a table", "");
    ManifestEntry e;
    e.where = where;
    std::optional<double> alt;
    std::string alt_unit;
    for (const auto& [key, v] : *t) {
      const std::string k(key.str());
      const std::string w = TomlWhere(m->path, v) + " key '" + k + "'";
      if (k == "file" || k == "maneuver_type" || k == "altitude_unit") {
        std::string s;
        internal::ReadTomlValue(v, w, &s);
        (k == "file" ? e.file : k == "maneuver_type" ? e.maneuver_type : alt_unit) = s;
      } else if (k == "mach" || k == "altitude") {
        double d;
        internal::ReadTomlValue(v, w, &d);
        (k == "mach" ? e.mach : alt) = d;
      } else if (k == "configuration") {
        const toml::table* ct = v.as_table();
        if (!ct) throw InputError(w, "must be a table", "e.g. configuration = {flaps = \"up\"}");
        for (const auto& [ck, cv] : *ct) {
          std::string s;
          internal::ReadTomlValue(cv, w + "." + std::string(ck.str()), &s);
          e.configuration[std::string(ck.str())] = s;
        }
      } else {
        throw InputError(w, "unknown key",
                         "Keys: file, maneuver_type, mach, altitude, altitude_unit, configuration");
      }
    }
    Finish(std::move(e), alt, alt_unit, m);
  }
}

}  // namespace

const ManifestEntry* Manifest::Find(const std::string& data_path) const {
  auto it = index.find(Key(data_path));
  return it == index.end() ? nullptr : &entries[it->second];
}

Manifest ReadManifest(const std::string& path) {
  Manifest m;
  m.path = path;
  const std::string text = ReadWholeFile(path);
  m.sha256 = Sha256Hex(text);
  const std::string ext = fs::path(path).extension().string();
  if (ext == ".toml")
    ReadToml(text, &m);
  else if (ext == ".csv")
    ReadCsv(text, &m);
  else
    throw InputError(path, "manifest must be a .csv or .toml file", "Rename it accordingly");
  return m;
}

}  // namespace aeroid
