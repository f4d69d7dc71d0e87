// MATLAB .mat reading through matio (see mat_reader.h).
#include "io/mat_reader.h"

#include <matio.h>
#include <sys/wait.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string_view>

#include "core/error.h"
#include "core/sha256.h"
#include "io/hdf5_support.h"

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

[[noreturn]] void Truncated(const std::string& path, const std::string& detail) {
  throw InputError(path, "is truncated or damaged: " + detail,
                   "Copy the file again from its source (matio would read the missing part "
                   "as zeros)");
}

uint32_t Swap32(uint32_t v) {
  return (v >> 24) | ((v >> 8) & 0xff00u) | ((v << 8) & 0xff0000u) | (v << 24);
}

// matio reads a variable cut short by the end of the file as zeros and says
// nothing, so the element sizes are checked against the file size here. v5:
// after the 128-byte header, top-level data elements (8-byte tag: type, byte
// count), each of which must end within the file, and each numeric variable's
// data must hold the values its dimensions declare (CheckV5Matrix). v4: per variable a 20-byte
// header (type MOPT, rows, columns, imaginary flag, name length), the name and
// the data. v7.3 files are HDF5, which checks its own end of file on opening.
// Byte size of a v5 data type (miINT8 = 1 ... miUINT64 = 13); 0 if not numeric.
uint64_t V5TypeSize(uint32_t type) {
  switch (type) {
    case 1: case 2: return 1;            // miINT8, miUINT8
    case 3: case 4: return 2;            // miINT16, miUINT16
    case 5: case 6: case 7: return 4;    // miINT32, miUINT32, miSINGLE
    case 9: case 12: case 13: return 8;  // miDOUBLE, miINT64, miUINT64
    default: return 0;
  }
}

// One sub-element of a v5 miMATRIX: type, byte count and where its data is.
struct V5Element {
  uint32_t type = 0;
  uint64_t bytes = 0;
  uint64_t data = 0;  // offset of the data in the buffer
  uint64_t end = 0;   // offset after the element (padded to 8 bytes)
};

// Reads the sub-element at `pos` of `buf`; false if it does not fit.
bool ReadV5Element(const std::string& buf, uint64_t pos, bool swap, V5Element* e) {
  if (pos + 8 > buf.size()) return false;
  uint32_t tag[2];
  std::memcpy(tag, buf.data() + pos, sizeof tag);
  if (swap) tag[0] = Swap32(tag[0]), tag[1] = Swap32(tag[1]);
  if ((tag[0] >> 16) != 0) {  // small element: type and size in 4 bytes, data in the next 4
    e->type = tag[0] & 0xffffu;
    e->bytes = tag[0] >> 16;
    e->data = pos + 4;
    e->end = pos + 8;
    return e->bytes <= 4;
  }
  e->type = tag[0];
  e->bytes = tag[1];
  e->data = pos + 8;
  e->end = pos + 8 + (e->bytes + 7) / 8 * 8;
  return e->data + e->bytes <= buf.size();
}

// A miMATRIX element's content (`buf`, after its tag: array flags,
// dimensions, name, then the data of a numeric class) is checked against
// itself: matio allocates the values the dimensions declare and reads that
// many, so a data element holding fewer would fill the rest with the bytes
// after it (the next variable's header) or garbage, and say nothing.
void CheckV5Matrix(const std::string& path, const std::string& buf, bool swap, uint64_t at) {
  const std::string where = "the variable at byte " + std::to_string(at);
  V5Element flags, dims, name;
  if (!ReadV5Element(buf, 0, swap, &flags) || flags.bytes < 8 ||
      !ReadV5Element(buf, flags.end, swap, &dims) || !ReadV5Element(buf, dims.end, swap, &name))
    Truncated(path, where + " has a damaged header");
  uint32_t flag_word;
  std::memcpy(&flag_word, buf.data() + flags.data, 4);
  if (swap) flag_word = Swap32(flag_word);
  const uint32_t class_type = flag_word & 0xffu;
  const bool complex = (flag_word & 0x0800u) != 0;
  if (class_type < 6 || class_type > 15) return;  // not numeric (char, cell, struct, sparse, ...)
  if (dims.type != 5 || dims.bytes % 4 != 0 || dims.bytes == 0)
    Truncated(path, where + " has damaged dimensions");
  uint64_t count = 1;
  std::string shape;
  for (uint64_t i = 0; i < dims.bytes / 4; ++i) {
    uint32_t d;
    std::memcpy(&d, buf.data() + dims.data + 4 * i, 4);
    if (swap) d = Swap32(d);
    if (static_cast<int32_t>(d) < 0 || __builtin_mul_overflow(count, uint64_t{d}, &count))
      Truncated(path, where + " has impossible dimensions");
    shape += (shape.empty() ? "" : "x") + std::to_string(d);
  }
  uint64_t pos = name.end;
  for (int part = 0; part < (complex ? 2 : 1); ++part) {
    V5Element data;
    if (!ReadV5Element(buf, pos, swap, &data))
      Truncated(path, where + " (" + shape + ") has its data cut short");
    const uint64_t size = V5TypeSize(data.type);
    uint64_t need = 0;
    if (size == 0 || __builtin_mul_overflow(count, size, &need) || need != data.bytes)
      Truncated(path, where + " declares " + shape + " values" +
                          (size ? " (" + std::to_string(need) + " bytes)" : "") +
                          " but its data element holds " + std::to_string(data.bytes) +
                          " bytes of type " + std::to_string(data.type));
    pos = data.end;
  }
}

// The content of a miCOMPRESSED element, inflated; InputError if the stream
// is damaged. zlib packs at most ~1032:1, which bounds the memory.
std::string Inflate(const std::string& path, const std::string& packed, uint64_t at) {
  z_stream z{};
  if (inflateInit(&z) != Z_OK) throw std::bad_alloc();
  std::string out;
  z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(packed.data()));
  z.avail_in = static_cast<uInt>(packed.size());
  int rc = Z_OK;
  char chunk[16384];
  while (rc == Z_OK) {
    z.next_out = reinterpret_cast<Bytef*>(chunk);
    z.avail_out = sizeof chunk;
    rc = inflate(&z, Z_NO_FLUSH);
    out.append(chunk, sizeof chunk - z.avail_out);
    if (rc == Z_BUF_ERROR && z.avail_in == 0) break;  // the stream ends early
  }
  inflateEnd(&z);
  if (rc != Z_STREAM_END)
    Truncated(path, "the compressed variable at byte " + std::to_string(at) +
                        " does not inflate (zlib: " + (z.msg ? z.msg : "stream cut short") + ")");
  return out;
}

// A miCOMPRESSED element holds one miMATRIX element.
void CheckV5Compressed(const std::string& path, const std::string& packed, bool swap,
                       uint64_t at) {
  const std::string inner = Inflate(path, packed, at);
  V5Element matrix;
  if (!ReadV5Element(inner, 0, swap, &matrix) || matrix.data != 8)
    Truncated(path, "the compressed variable at byte " + std::to_string(at) +
                        " holds a damaged or cut-short element");
  if (matrix.type == 14) CheckV5Matrix(path, inner.substr(8, matrix.bytes), swap, at);
}

void CheckV5Complete(const std::string& path, std::ifstream& in, uint64_t size) {
  char header[128];
  if (size < 128 || !in.read(header, 128)) Truncated(path, "shorter than the 128-byte header");
  const bool swap = header[126] == 'M' && header[127] == 'I';
  uint64_t pos = 128;
  while (pos < size) {
    if (size - pos < 8) Truncated(path, "ends inside a data element's tag at byte " +
                                            std::to_string(pos));
    uint32_t tag[2];
    in.seekg(static_cast<std::streamoff>(pos));
    if (!in.read(reinterpret_cast<char*>(tag), sizeof tag))
      Truncated(path, "cannot read byte " + std::to_string(pos));
    if (swap) tag[0] = Swap32(tag[0]), tag[1] = Swap32(tag[1]);
    uint64_t length = 8;  // a small element: type and size in 4 bytes, data in the next 4
    if ((tag[0] >> 16) == 0) {
      const uint64_t bytes = tag[1];
      const bool compressed = tag[0] == 15;  // miCOMPRESSED is not padded
      length = 8 + (compressed ? bytes : (bytes + 7) / 8 * 8);
    }
    if (pos + length > size)
      Truncated(path, "the variable at byte " + std::to_string(pos) + " needs " +
                          std::to_string(length) + " bytes but the file has " +
                          std::to_string(size - pos) + " left (file size " +
                          std::to_string(size) + " bytes)");
    if ((tag[0] == 14 || tag[0] == 15) && length > 8) {  // miMATRIX, miCOMPRESSED
      std::string content(tag[1], '\0');
      if (!in.read(content.data(), static_cast<std::streamsize>(content.size())))
        Truncated(path, "cannot read the variable at byte " + std::to_string(pos));
      if (tag[0] == 14)
        CheckV5Matrix(path, content, swap, pos);
      else
        CheckV5Compressed(path, content, swap, pos);
    }
    pos += length;
  }
}

void CheckV4Complete(const std::string& path, std::ifstream& in, uint64_t size) {
  uint64_t pos = 0;
  while (pos < size) {
    int32_t h[5];
    in.seekg(static_cast<std::streamoff>(pos));
    if (size - pos < sizeof h || !in.read(reinterpret_cast<char*>(h), sizeof h))
      Truncated(path, "ends inside a variable header at byte " + std::to_string(pos));
    if (h[0] < 0 || h[0] > 9999)
      for (int32_t& v : h) v = static_cast<int32_t>(Swap32(static_cast<uint32_t>(v)));
    const int precision = (h[0] / 10) % 10;
    static constexpr uint64_t kBytes[] = {8, 4, 4, 2, 2, 1};
    if (h[0] < 0 || precision > 5 || h[1] < 0 || h[2] < 0 || h[4] < 0)
      Truncated(path, "bad variable header at byte " + std::to_string(pos));
    uint64_t values = 0, data = 0;
    if (__builtin_mul_overflow(static_cast<uint64_t>(h[1]), static_cast<uint64_t>(h[2]), &values) ||
        __builtin_mul_overflow(values, kBytes[precision] * (h[3] ? 2 : 1), &data))
      Truncated(path, "impossible dimensions in the variable header at byte " +
                          std::to_string(pos));
    const uint64_t length = sizeof h + static_cast<uint64_t>(h[4]) + data;
    if (pos + length > size)
      Truncated(path, "the variable at byte " + std::to_string(pos) + " needs " +
                          std::to_string(length) + " bytes but the file has " +
                          std::to_string(size - pos) + " left (file size " +
                          std::to_string(size) + " bytes)");
    pos += length;
  }
}

// A v7.3 file is HDF5 after a 512-byte user block; HDF5 compares the end of
// file its superblock records with the real size on opening (matio does not
// report that failure: it lists no variables). Checked before matio opens it.
void CheckV73Complete(const std::string& path) {
  char header[20] = {};
  std::ifstream(path, std::ios::binary).read(header, sizeof header);
  if (std::string_view(header, sizeof header) != "MATLAB 7.3 MAT-file,") return;
  auto lock = hdf5::Lock();
  // Default access properties, as matio's, which may hold the file open.
  hdf5::Handle file(H5Fopen(path.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT));
  if (!file.valid()) Truncated(path, "HDF5 cannot open its data" + hdf5::ReasonSuffix());
}

// libhdf5 1.10.8 crashes (SIGSEGV, a copy into a NULL buffer) on some
// damaged v7.3 files while matio lists their variables (found by fuzzing;
// fuzz/README.md). So a v7.3 file is first listed and read in a child
// process: if the child dies, the file is refused instead of taking the
// whole ingest down. The parent holds the HDF5 lock across the fork, so no
// other thread is inside HDF5 when the child's copy of it starts; the child
// calls only HDF5 and matio, and leaves with _exit.
bool IsV73(const std::string& path) {
  char header[20] = {};
  std::ifstream(path, std::ios::binary).read(header, sizeof header);
  return std::string_view(header, sizeof header) == "MATLAB 7.3 MAT-file,";
}

// matio reads a v7.3 file through HDF5, which is not thread-safe: the whole
// read holds the process-wide HDF5 lock (recursive), as every other HDF5 use
// in aeroid does; v4 and v5 files are read without it.
std::unique_lock<std::recursive_mutex> LockIfV73(const std::string& path) {
  return IsV73(path) ? hdf5::Lock() : std::unique_lock<std::recursive_mutex>();
}

void ProbeV73InChild(const std::string& path) {
  if (!IsV73(path)) return;
  auto lock = hdf5::Lock();
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid < 0) return;  // no probe possible: read as before
  if (pid == 0) {
    // A crash of the child is the answer, not an event: no handler of the
    // parent's (a crash reporter, a sanitizer) acts on it.
    for (int sig : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT}) std::signal(sig, SIG_DFL);
    if (mat_t* m = Mat_Open(path.c_str(), MAT_ACC_RDONLY)) {
      std::vector<std::string> names;
      while (matvar_t* v = Mat_VarReadNextInfo(m)) {
        if (v->name) names.emplace_back(v->name);
        Mat_VarFree(v);
      }
      for (const std::string& name : names) Mat_VarFree(Mat_VarRead(m, name.c_str()));
      Mat_Close(m);
    }
    _exit(0);
  }
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFSIGNALED(status))
    Truncated(path, "HDF5 crashes reading it (signal " + std::to_string(WTERMSIG(status)) +
                        " in a trial read of its variables)");
}

void CheckComplete(const std::string& path, mat_ft version) {
  if (version != MAT_FT_MAT5 && version != MAT_FT_MAT4) return;
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot be opened", "Check the permissions");
  const uint64_t size = std::filesystem::file_size(path);
  if (version == MAT_FT_MAT5)
    CheckV5Complete(path, in, size);
  else
    CheckV4Complete(path, in, size);
}

const char* kResave = "Check that the file is complete; re-save it from MATLAB with -v7 or -v7.3";

// matio takes a file without a v5 header (version 0x0100 or 0x0200 at byte
// 124, then "IM" or "MI") for
// v4 and, on opening it, allocates the first variable's name at the length
// its header gives (2 GB from a 200-byte file, found by fuzzing). Such a file
// is checked whole as v4 before matio sees it.
void CheckV4BeforeOpening(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "cannot be opened", "Check the permissions");
  const uint64_t size = std::filesystem::file_size(path);
  char header[128] = {};
  in.read(header, sizeof header);
  const std::string_view endian(header + 126, 2);
  uint16_t version;
  std::memcpy(&version, header + 124, 2);
  if (endian == "MI") version = static_cast<uint16_t>((version >> 8) | (version << 8));
  if (size >= 128 && (endian == "IM" || endian == "MI") && (version == 0x0100 || version == 0x0200))
    return;  // v5 or v7.3
  in.clear();
  try {
    CheckV4Complete(path, in, size);
  } catch (const InputError& e) {
    throw InputError(path,
                     "not a readable MATLAB .mat file (no v5/v7.3 header, and as v4 it " +
                         e.problem() + ")",
                     kResave);
  }
}

MatFile Open(const std::string& path) {
  if (!std::filesystem::exists(path))
    throw InputError(path, "file does not exist", "Check the path");
  CheckV73Complete(path);
  ProbeV73InChild(path);
  CheckV4BeforeOpening(path);
  MatFile m(Mat_Open(path.c_str(), MAT_ACC_RDONLY));
  if (!m)
    throw InputError(path,
                     "not a readable MATLAB .mat file (v4, v5 or v7.3), or one that is "
                     "truncated or damaged",
                     kResave);
  CheckComplete(path, Mat_GetVersion(m.get()));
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
  const auto lock = LockIfV73(path);
  MatFile m = Open(path);
  std::vector<std::string> names;
  while (matvar_t* raw = Mat_VarReadNextInfo(m.get())) {
    MatVar v(raw);
    if (v->name) names.emplace_back(v->name);
  }
  return names;
}

RawFile ReadMatFile(const std::string& path, const std::vector<std::string>& variables) {
  const auto lock = LockIfV73(path);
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
      const std::vector<std::string> there = MatVariableNames(path);
      if (std::find(there.begin(), there.end(), name) != there.end())
        throw InputError(where, "cannot be read (matio failed on its data)",
                         "Check that the file is complete and re-save it from MATLAB");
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
