// One field visitor for every Options struct of aeroid (after Drake's
// serialise visitor). An Options struct lists its fields once:
//
//   struct IngestOptions {
//     int num_threads = 0;  // 0 = all cores
//     template <typename V> void VisitFields(V& v) {
//       v("num_threads", num_threads, "worker threads, 0 = all cores", "");
//     }
//     bool IsValid(std::string* error) const;
//   };
//
// and the same list then reads it from a workflow config (io/options_toml.h,
// config keys are exactly the field names), writes it into an artifact's
// provenance (io/artifact.h), prints it (OptionsText) and documents it
// (OptionFields). Field types: bool, int, double, std::string,
// std::vector<double>, std::vector<std::string>.
#pragma once

#include <string>
#include <type_traits>
#include <vector>

namespace aeroid {

// Visits the fields of a const Options (visitors that only read).
template <typename Options, typename Visitor>
void VisitOptions(const Options& options, Visitor& visitor) {
  const_cast<Options&>(options).VisitFields(visitor);
}

// Canonical, deterministic "name = value" lines (TOML syntax), one per field.
template <typename Options>
std::string OptionsText(const Options& options);

// Name, type, current value, unit and documentation of each field, for
// --help texts and schema documents.
struct OptionField {
  std::string name, type, value, unit, doc;
};
template <typename Options>
std::vector<OptionField> OptionFields(const Options& options);

// ---- implementation ---------------------------------------------------------

std::string FormatOptionValue(bool v);
std::string FormatOptionValue(int v);
std::string FormatOptionValue(double v);
std::string FormatOptionValue(const std::string& v);
std::string FormatOptionValue(const std::vector<double>& v);
std::string FormatOptionValue(const std::vector<std::string>& v);

template <typename T>
constexpr const char* OptionTypeName() {
  if constexpr (std::is_same_v<T, bool>)
    return "bool";
  else if constexpr (std::is_same_v<T, int>)
    return "int";
  else if constexpr (std::is_same_v<T, double>)
    return "double";
  else if constexpr (std::is_same_v<T, std::string>)
    return "string";
  else if constexpr (std::is_same_v<T, std::vector<double>>)
    return "array of double";
  else if constexpr (std::is_same_v<T, std::vector<std::string>>)
    return "array of string";
  else
    static_assert(sizeof(T) == 0, "unsupported Options field type");
}

namespace internal {
struct FieldCollector {
  std::vector<OptionField> fields;
  template <typename T>
  void operator()(const char* name, T& value, const char* doc, const char* unit) {
    fields.push_back({name, OptionTypeName<T>(), FormatOptionValue(value), unit, doc});
  }
};
}  // namespace internal

template <typename Options>
std::vector<OptionField> OptionFields(const Options& options) {
  internal::FieldCollector c;
  VisitOptions(options, c);
  return c.fields;
}

template <typename Options>
std::string OptionsText(const Options& options) {
  std::string s;
  for (const auto& f : OptionFields(options)) s += f.name + " = " + f.value + "\n";
  return s;
}

}  // namespace aeroid
