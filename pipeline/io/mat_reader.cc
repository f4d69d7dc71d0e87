// MATLAB .mat reading through matio (see mat_reader.h).
#include "io/mat_reader.h"

#include <matio.h>

#include <cstdint>
#include <filesystem>
#include <memory>

#include "core/error.h"
#include "core/sha256.h"

namespace aeroid {
namespace {

struct MatCloser {
  void operator()(mat_t* m) const { Mat_Close(m); }
};
struct VarFreer {
  void operator()(matvar_t* v) const { Mat_VarFree(v); }
};
using MatFile = std::unique_ptr<mat_t, MatCloser>;
using MatVar = std::unique_ptr<matvar_t, VarFreer>;

MatFile Open(const std::string& path) {
  if (!std::filesystem::exists(path))
    throw InputError(path, "file does not exist", "Check the path");
  MatFile m(Mat_Open(path.c_str(), MAT_ACC_RDONLY));
  if (!m)
    throw InputError(path, "not a readable MATLAB .mat file (v4, v5 or v7.3)",
                     "Check that the file is complete; re-save it from MATLAB with -v7 or -v7.3");
  return m;
}

template <typename T>
void Copy(const void* data, size_t n, std::vector<double>* out) {
  const T* p = static_cast<const T*>(data);
  out->resize(n);
  for (size_t i = 0; i < n; ++i) (*out)[i] = static_cast<double>(p[i]);
}

RawMatrix ToMatrix(const matvar_t* v, const std::string& where) {
  if (v->isComplex) throw InputError(where, "is complex", "Store flight data as real numbers");
  if (v->rank != 2)
    throw InputError(where, "has " + std::to_string(v->rank) + " dimensions",
                     "Store each variable as a vector or a 2-D matrix");
  const size_t r = v->dims[0], c = v->dims[1], n = r * c;
  RawMatrix m;
  const void* d = v->data;
  if (n > 0 && !d) throw InputError(where, "has no data", "Re-save the file");
  switch (v->class_type) {
    case MAT_C_DOUBLE:
      Copy<double>(d, n, &m.values);
      break;
    case MAT_C_SINGLE:
      Copy<float>(d, n, &m.values);
      break;
    case MAT_C_INT8:
      Copy<int8_t>(d, n, &m.values);
      break;
    case MAT_C_UINT8:
      Copy<uint8_t>(d, n, &m.values);
      break;
    case MAT_C_INT16:
      Copy<int16_t>(d, n, &m.values);
      break;
    case MAT_C_UINT16:
      Copy<uint16_t>(d, n, &m.values);
      break;
    case MAT_C_INT32:
      Copy<int32_t>(d, n, &m.values);
      break;
    case MAT_C_UINT32:
      Copy<uint32_t>(d, n, &m.values);
      break;
    case MAT_C_INT64:
      Copy<int64_t>(d, n, &m.values);
      break;
    case MAT_C_UINT64:
      Copy<uint64_t>(d, n, &m.values);
      break;
    default:
      throw InputError(where, "is not a numeric matrix (a char array, cell, struct or sparse)",
                       "Map channels only to numeric variables");
  }
  // A row vector is one channel: store it as a column.
  if (r == 1 && c > 1) {
    m.rows = static_cast<int>(c);
    m.cols = 1;
  } else {
    m.rows = static_cast<int>(r);
    m.cols = static_cast<int>(c);
  }
  return m;
}

std::string List(const std::vector<std::string>& names) {
  std::string s;
  for (const auto& n : names) s += (s.empty() ? "" : ", ") + n;
  return s.empty() ? "(none)" : s;
}

}  // namespace

std::vector<std::string> MatVariableNames(const std::string& path) {
  MatFile m = Open(path);
  std::vector<std::string> names;
  while (matvar_t* raw = Mat_VarReadNextInfo(m.get())) {
    MatVar v(raw);
    if (v->name) names.emplace_back(v->name);
  }
  return names;
}

RawFile ReadMatFile(const std::string& path, const std::vector<std::string>& variables) {
  RawFile raw;
  raw.path = path;
  raw.sha256 = Sha256OfFile(path);
  raw.bytes = static_cast<int64_t>(std::filesystem::file_size(path));
  std::vector<std::string> wanted = variables;
  if (wanted.empty()) wanted = MatVariableNames(path);
  MatFile m = Open(path);
  for (const auto& name : wanted) {
    if (raw.variables.count(name)) continue;
    MatVar v(Mat_VarRead(m.get(), name.c_str()));
    const std::string where = path + " variable '" + name + "'";
    if (!v) {
      if (variables.empty()) continue;  // listing mode: skip what matio cannot read
      throw InputError(path, "has no variable '" + name + "'",
                       "Variables in this file: " + List(MatVariableNames(path)) +
                           "; fix the variable name in the channel map");
    }
    if (variables.empty() && (v->class_type == MAT_C_CHAR || v->class_type == MAT_C_CELL ||
                              v->class_type == MAT_C_STRUCT || v->class_type == MAT_C_SPARSE ||
                              v->isComplex || v->rank != 2))
      continue;
    raw.variables.emplace(name, ToMatrix(v.get(), where));
  }
  return raw;
}

}  // namespace aeroid
