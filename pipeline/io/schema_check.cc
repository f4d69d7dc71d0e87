// CheckArtifactAgainstSchema (see schema_check.h): loads the schema TOML (with
// its includes), walks every group, dataset and attribute of the file in name
// order, and lists what is missing, wrong or undocumented.
#include "io/schema_check.h"

#include <algorithm>
#include <filesystem>
#include <set>

#include "core/channels.h"
#include "core/error.h"
#include "core/units.h"
#include "io/hdf5_support.h"
#include "io/options_toml.h"

namespace aeroid {
namespace fs = std::filesystem;
using hdf5::Handle;

namespace {

struct ObjectRule {
  std::vector<std::string> path;  // segments, "*" = any one name
  bool is_group = false;
  std::string type, unit;  // datasets only
  int rank = -1;           // -1 = any
  bool required = true;
  std::string where;  // schema file:line, for messages about the schema
};

struct AttributeRule {
  std::vector<std::string> object;
  std::string name, type;
  bool required = true;
};

struct Schema {
  std::string name;
  int version = -1;
  std::vector<ObjectRule> objects;
  std::vector<AttributeRule> attributes;
};

bool Matches(const std::vector<std::string>& pattern, const std::vector<std::string>& path) {
  if (pattern.size() != path.size()) return false;
  for (size_t i = 0; i < path.size(); ++i)
    if (pattern[i] != "*" && pattern[i] != path[i]) return false;
  return true;
}

int Wildcards(const std::vector<std::string>& pattern) {
  return static_cast<int>(std::count(pattern.begin(), pattern.end(), "*"));
}

// ---- loading the schema -------------------------------------------------------

std::string GetString(const toml::table& t, const char* key, const std::string& where,
                      bool needed) {
  const toml::node* n = t.get(key);
  if (!n) {
    if (needed) throw InputError(where, std::string("missing key '") + key + "'", "Add it");
    return "";
  }
  std::string v;
  internal::ReadTomlValue(*n, TomlWhere(where, *n) + " key '" + key + "'", &v);
  return v;
}

void CheckKeys(const toml::table& t, const std::string& where, std::set<std::string> known) {
  known.insert("doc");
  for (const auto& [key, node] : t)
    if (!known.count(std::string(key.str())))
      throw InputError(TomlWhere(where, node), "unknown key '" + std::string(key.str()) + "'",
                       "Use only the keys schemas/README.md describes");
}

void CheckChoice(const std::string& value, std::initializer_list<const char*> allowed,
                 const std::string& where, const char* key) {
  std::string list;
  for (const char* a : allowed) {
    if (value == a) return;
    list += (list.empty() ? "" : ", ") + std::string(a);
  }
  throw InputError(where, std::string(key) + " '" + value + "' is not one of " + list,
                   "Fix the schema file");
}

std::vector<std::string> PathKey(const toml::table& t, const char* key, const std::string& where) {
  const std::string p = GetString(t, key, where, true);
  if (!hdf5::IsValidObjectPath(p))
    throw InputError(where, "'" + p + "' is not an absolute object path", "Write it like /a/b");
  return hdf5::SplitObjectPath(p);
}

void LoadSchema(const std::string& file, bool top, Schema* schema, int depth) {
  if (depth > 8) throw InputError(file, "includes nest too deeply", "Look for an include cycle");
  const toml::table root = ParseTomlFile(file);
  CheckKeys(root, file, {"schema", "schema_version", "include", "group", "dataset", "attribute"});
  if (top) {
    schema->name = GetString(root, "schema", file, true);
    const toml::node* v = root.get("schema_version");
    if (!v) throw InputError(file, "missing key 'schema_version'", "Add it");
    internal::ReadTomlValue(*v, TomlWhere(file, *v) + " key 'schema_version'", &schema->version);
  }
  if (const toml::node* inc = root.get("include")) {
    std::vector<std::string> includes;
    internal::ReadTomlValue(*inc, TomlWhere(file, *inc) + " key 'include'", &includes);
    for (const std::string& i : includes)
      LoadSchema((fs::path(file).parent_path() / i).string(), false, schema, depth + 1);
  }
  auto entries = [&](const char* key, auto&& add) {
    const toml::node* n = root.get(key);
    if (!n) return;
    const toml::array* array = n->as_array();
    if (!array)
      throw InputError(TomlWhere(file, *n), std::string(key) + " must be [[" + key + "]]");
    for (const toml::node& e : *array) {
      if (!e.is_table()) throw InputError(TomlWhere(file, e), "expected a table");
      add(*e.as_table(), TomlWhere(file, e));
    }
  };
  auto required = [](const toml::table& t, const std::string& where) {
    bool r = true;
    if (const toml::node* n = t.get("required")) internal::ReadTomlValue(*n, where, &r);
    return r;
  };
  entries("group", [&](const toml::table& t, const std::string& where) {
    CheckKeys(t, where, {"path", "required"});
    ObjectRule r{PathKey(t, "path", where), true, "", "", -1, required(t, where), where};
    schema->objects.push_back(r);
  });
  entries("dataset", [&](const toml::table& t, const std::string& where) {
    CheckKeys(t, where, {"path", "type", "rank", "unit", "required"});
    ObjectRule r{PathKey(t, "path", where),
                 false,
                 GetString(t, "type", where, true),
                 GetString(t, "unit", where, true),
                 -1,
                 required(t, where),
                 where};
    CheckChoice(r.type, {"double", "int", "string"}, where, "type");
    if (const toml::node* n = t.get("rank")) internal::ReadTomlValue(*n, where, &r.rank);
    if (r.rank < -1 || r.rank > 2) throw InputError(where, "rank must be 0, 1 or 2");
    schema->objects.push_back(r);
  });
  entries("attribute", [&](const toml::table& t, const std::string& where) {
    CheckKeys(t, where, {"object", "name", "type", "required", "unit"});
    AttributeRule r{PathKey(t, "object", where), GetString(t, "name", where, true),
                    GetString(t, "type", where, true), required(t, where)};
    CheckChoice(r.type, {"string", "double", "int", "double_array"}, where, "type");
    if (r.name == "*") r.required = false;
    schema->attributes.push_back(r);
  });
  for (const ObjectRule& r : schema->objects)
    if (r.required && !r.path.empty() && r.path.back() == "*")
      throw InputError(r.where, "a path ending in * cannot be required", "Add required = false");
}

// ---- walking the file -----------------------------------------------------------

struct Found {
  std::string path;
  std::vector<std::string> segments;
  hdf5::ObjectKind kind;
};

void Walk(hid_t file, const std::string& group, std::vector<Found>* out) {
  Handle g(H5Gopen2(file, group.c_str(), H5P_DEFAULT));
  for (const std::string& name : hdf5::ChildNames(g.get())) {
    const std::string path = hdf5::JoinObjectPath(group, name);
    const hdf5::ObjectKind kind = hdf5::KindOf(file, path);
    out->push_back({path, hdf5::SplitObjectPath(path), kind});
    if (kind == hdf5::ObjectKind::kGroup) Walk(file, path, out);
  }
}

// Type of a stored attribute or dataset in the schema's words ("" if none fits).
std::string TypeWord(hid_t type, hid_t space, bool attribute) {
  const H5T_class_t c = H5Tget_class(type);
  const int rank = H5Sget_simple_extent_ndims(space);
  const std::string base = c == H5T_FLOAT     ? "double"
                           : c == H5T_INTEGER ? "int"
                           : c == H5T_STRING  ? "string"
                                              : "";
  if (!attribute) return base;
  if (rank == 0) return base;
  if (rank == 1 && base == "double") return "double_array";
  return base + "[rank " + std::to_string(rank) + "]";
}

class Checker {
 public:
  Checker(const std::string& h5_path, const Schema& schema, hid_t file)
      : path_(h5_path), schema_(schema), file_(file) {}

  void Run() {
    std::vector<Found> found{{"/", {}, hdf5::ObjectKind::kGroup}};
    Walk(file_, "/", &found);
    std::set<std::string> present;
    for (const Found& f : found) present.insert(f.path);
    CheckRoot();
    for (const Found& f : found) {
      if (f.path != "/") CheckObject(f);
      CheckAttributes(f);
    }
    for (const ObjectRule& r : schema_.objects) {
      if (!r.required) continue;
      const std::vector<std::string> parent(r.path.begin(), r.path.end() - 1);
      for (const Found& f : found) {
        if (f.kind != hdf5::ObjectKind::kGroup || !Matches(parent, f.segments)) continue;
        const std::string want = hdf5::JoinObjectPath(f.path, r.path.back());
        if (!present.count(want))
          Add(want, std::string("missing required ") + (r.is_group ? "group" : "dataset"));
      }
    }
  }

  std::vector<std::string> problems;

 private:
  void Add(const std::string& object, const std::string& problem) {
    problems.push_back(path_ + ":" + object + ": " + problem);
  }

  void CheckRoot() {
    Handle root(H5Oopen(file_, "/", H5P_DEFAULT));
    std::vector<std::string> s;
    if (H5Aexists(root.get(), "schema") > 0) {
      Handle a(H5Aopen(root.get(), "schema", H5P_DEFAULT));
      Handle type(H5Aget_type(a.get()));
      hdf5::ReadFixedStrings(type.get(), 1, &s,
                             [&](hid_t m, void* b) { return H5Aread(a.get(), m, b); });
    }
    if (s.size() == 1 && s[0] != schema_.name)
      Add("/", "schema is \"" + s[0] + "\" but the schema file describes \"" + schema_.name + "\"");
    if (H5Aexists(root.get(), "schema_version") > 0) {
      Handle a(H5Aopen(root.get(), "schema_version", H5P_DEFAULT));
      int version = -1;
      H5Aread(a.get(), H5T_NATIVE_INT, &version);
      if (version != schema_.version)
        Add("/", "schema_version is " + std::to_string(version) +
                     " but the schema file describes " + std::to_string(schema_.version));
    }
  }

  const ObjectRule* RuleFor(const Found& f) const {
    const ObjectRule* best = nullptr;
    for (const ObjectRule& r : schema_.objects)
      if (Matches(r.path, f.segments) && (!best || Wildcards(r.path) < Wildcards(best->path)))
        best = &r;
    return best;
  }

  void CheckObject(const Found& f) {
    const bool is_group = f.kind == hdf5::ObjectKind::kGroup;
    const char* kind = is_group ? "group" : "dataset";
    const ObjectRule* r = RuleFor(f);
    if (!r) return Add(f.path, std::string("undocumented ") + kind);
    if (f.kind == hdf5::ObjectKind::kOther) return Add(f.path, "is neither a group nor a dataset");
    if (r->is_group != is_group)
      return Add(f.path, std::string("is a ") + kind + " but the schema documents a " +
                             (r->is_group ? "group" : "dataset"));
    if (is_group) return;
    Handle ds(H5Dopen2(file_, f.path.c_str(), H5P_DEFAULT));
    Handle type(H5Dget_type(ds.get()));
    Handle space(H5Dget_space(ds.get()));
    const std::string word = TypeWord(type.get(), space.get(), false);
    if (word != r->type)
      Add(f.path, "holds " + (word.empty() ? "an unsupported type" : word) +
                      " but the schema says " + r->type);
    const int rank = H5Sget_simple_extent_ndims(space.get());
    if (r->rank >= 0 && rank != r->rank)
      Add(f.path,
          "has rank " + std::to_string(rank) + " but the schema says " + std::to_string(r->rank));
    CheckUnit(f, ds.get(), *r);
  }

  void CheckUnit(const Found& f, hid_t ds, const ObjectRule& r) {
    if (H5Aexists(ds, "unit") <= 0) return Add(f.path, "has no 'unit' attribute");
    Handle a(H5Aopen(ds, "unit", H5P_DEFAULT));
    Handle type(H5Aget_type(a.get()));
    std::vector<std::string> unit;
    if (!hdf5::ReadFixedStrings(type.get(), 1, &unit,
                                [&](hid_t m, void* b) { return H5Aread(a.get(), m, b); }))
      return Add(f.path, "its 'unit' attribute is not a text");
    std::string want = r.unit;
    if (r.unit == "channel") {
      const auto channel = FindChannel(f.segments.back());
      if (!channel) return Add(f.path, "'" + f.segments.back() + "' is not a canonical channel");
      want = std::string(channel->unit);
    }
    if (r.unit == "*") {
      bool si = false;
      try {
        const ParsedUnit u = ParseUnit(unit[0]);
        si = u.scale == 1.0 && u.offset == 0.0;
      } catch (const InputError&) {
      }
      if (!si) Add(f.path, "unit \"" + unit[0] + "\" is not an SI unit string");
    } else if (unit[0] != want) {
      Add(f.path, "has unit \"" + unit[0] + "\" but the schema says \"" + want + "\"");
    }
  }

  void CheckAttributes(const Found& f) {
    Handle o(H5Oopen(file_, f.path.c_str(), H5P_DEFAULT));
    const bool dataset = f.kind == hdf5::ObjectKind::kDataset;
    std::set<std::string> names;
    for (const std::string& name : hdf5::AttributeNames(o.get())) {
      names.insert(name);
      if (dataset && name == "unit") continue;
      const AttributeRule* rule = nullptr;
      for (const AttributeRule& r : schema_.attributes)
        if (Matches(r.object, f.segments) && (r.name == name || (r.name == "*" && !rule)))
          rule = &r;
      if (!rule) {
        Add(f.path, "undocumented attribute '" + name + "'");
        continue;
      }
      Handle a(H5Aopen(o.get(), name.c_str(), H5P_DEFAULT));
      Handle type(H5Aget_type(a.get()));
      Handle space(H5Aget_space(a.get()));
      const std::string word = TypeWord(type.get(), space.get(), true);
      if (word != rule->type)
        Add(f.path, "attribute '" + name + "' holds " +
                        (word.empty() ? "an unsupported type" : word) + " but the schema says " +
                        rule->type);
    }
    for (const AttributeRule& r : schema_.attributes)
      if (r.required && Matches(r.object, f.segments) && !names.count(r.name))
        Add(f.path, "missing required attribute '" + r.name + "'");
  }

  std::string path_;
  const Schema& schema_;
  hid_t file_;
};

}  // namespace

std::vector<std::string> CheckArtifactAgainstSchema(const std::string& h5_path,
                                                    const std::string& schema_toml_path) {
  Schema schema;
  LoadSchema(schema_toml_path, true, &schema, 0);
  std::error_code ec;
  if (!fs::is_regular_file(h5_path, ec)) return {h5_path + ": no such file"};
  auto lock = hdf5::Lock();
  if (H5Fis_hdf5(h5_path.c_str()) <= 0) return {h5_path + ": not an HDF5 file"};
  const Handle fapl = hdf5::FileAccess();
  Handle file(H5Fopen(h5_path.c_str(), H5F_ACC_RDONLY, fapl.get()));
  if (!file.valid()) return {h5_path + ": cannot open" + hdf5::ReasonSuffix()};
  Checker checker(h5_path, schema, file.get());
  checker.Run();
  return checker.problems;
}

}  // namespace aeroid
