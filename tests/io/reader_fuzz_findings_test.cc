// Regression tests of what fuzzing the io readers found (fuzz/README.md):
// each input here once crashed a reader, made it allocate without bound or
// read garbage as data; each must now be an InputError naming the file (or a
// correct result). The inputs are also in fuzz/corpus/<target>/.
#include <hdf5.h>

#include <gtest/gtest.h>

#include <zlib.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <functional>
#include <string>

#include "core/error.h"
#include "io/artifact.h"
#include "io/channel_map.h"
#include "io/delimited_reader.h"
#include "io/mat_reader.h"
#include "io/options_toml.h"
#include "support/test_support.h"

namespace aeroid {
namespace {

// The InputError message of `f`, or "" (and a test failure) if it does not throw one.
std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not an InputError: " << e.what();
    return "";
  }
  ADD_FAILURE() << "no InputError";
  return "";
}

// Adds to an artifact a chunked dataset declaring `rows` doubles of which
// nothing is stored (HDF5 answers reads of it with fill values).
void AddUnwrittenDataset(const std::string& path, const char* name, hsize_t rows, hid_t type) {
  hid_t file = H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  hid_t space = H5Screate_simple(1, &rows, nullptr);
  hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
  const hsize_t chunk = 1024;
  H5Pset_chunk(dcpl, 1, &chunk);
  hid_t d = H5Dcreate2(file, name, type, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
  ASSERT_GE(d, 0);
  hid_t atype = H5Tcopy(H5T_C_S1);
  H5Tset_size(atype, 1);
  hid_t ascalar = H5Screate(H5S_SCALAR);
  hid_t a = H5Acreate2(d, "unit", atype, ascalar, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(H5Awrite(a, atype, "1"), 0);
  H5Aclose(a);
  H5Sclose(ascalar);
  H5Tclose(atype);
  H5Dclose(d);
  H5Pclose(dcpl);
  H5Sclose(space);
  H5Fclose(file);
}

TEST(ArtifactReaderFuzzFindings, RefusesADatasetDeclaringFarMoreValuesThanTheFileStores) {
  const std::string path = testing::ScratchDir() + "/declared.h5";
  {
    ArtifactWriter w(path, "aeroid.test", 1, {});
    w.WriteVector("/angles", Eigen::Vector2d(0.1, 0.2), "rad");
    w.Commit();
  }
  // 10^12 doubles (8 TB) declared in a file of a few KB: reading them used to
  // allocate 8 TB (std::bad_alloc, or the OOM killer).
  AddUnwrittenDataset(path, "/huge", 1000000000000ull, H5T_NATIVE_DOUBLE);
  hid_t str = H5Tcopy(H5T_C_S1);
  H5Tset_size(str, 16);
  AddUnwrittenDataset(path, "/names", 1000000000000ull, str);
  H5Tclose(str);
  ArtifactReader r(path, "aeroid.test", 1);
  const std::string huge = ErrorOf([&] { (void)r.ReadVector("/huge", "1"); });
  EXPECT_NE(huge.find(path), std::string::npos) << huge;
  EXPECT_NE(huge.find("declares 1000000000000 values"), std::string::npos) << huge;
  const std::string names = ErrorOf([&] { (void)r.ReadStrings("/names"); });
  EXPECT_NE(names.find("declares 1000000000000 values"), std::string::npos) << names;
  // The real data still reads.
  EXPECT_EQ(r.ReadVector("/angles", "rad").size(), 2);
}

// A MATLAB v5 file written byte by byte: the 128-byte header, then elements.
std::string V5Element(uint32_t type, const std::string& payload) {
  std::string e(8, '\0');
  const uint32_t tag[2] = {type, static_cast<uint32_t>(payload.size())};
  std::memcpy(e.data(), tag, 8);
  e += payload;
  e.resize(e.size() + (8 - payload.size() % 8) % 8, '\0');
  return e;
}
std::string V5Doubles(const std::string& name, int32_t rows, int32_t cols,
                      const std::vector<double>& values) {
  const uint32_t flags[2] = {6, 0};  // mxDOUBLE_CLASS
  const int32_t dims[2] = {rows, cols};
  return V5Element(14, V5Element(6, std::string(reinterpret_cast<const char*>(flags), 8)) +
                           V5Element(5, std::string(reinterpret_cast<const char*>(dims), 8)) +
                           V5Element(1, name) +
                           V5Element(9, std::string(reinterpret_cast<const char*>(values.data()),
                                                    8 * values.size())));
}
std::string V5Header() {
  std::string h = "MATLAB 5.0 MAT-file, written by aeroid's tests";
  h.resize(124, ' ');
  h += std::string("\x00\x01IM", 4);
  return h;
}
std::string Compressed(const std::string& element) {
  uLongf n = compressBound(element.size());
  std::string packed(n, '\0');
  EXPECT_EQ(compress(reinterpret_cast<Bytef*>(packed.data()), &n,
                     reinterpret_cast<const Bytef*>(element.data()), element.size()),
            Z_OK);
  packed.resize(n);
  std::string e(8, '\0');
  const uint32_t tag[2] = {15, static_cast<uint32_t>(n)};  // miCOMPRESSED, not padded
  std::memcpy(e.data(), tag, 8);
  return e + packed;
}
std::string WriteBytes(const std::string& dir, const std::string& name, const std::string& bytes) {
  const std::string path = dir + "/" + name;
  std::ofstream(path, std::ios::binary) << bytes;
  return path;
}

TEST(MatReaderFuzzFindings, RefusesAVariableWhoseDataHoldsFewerValuesThanItsDimensions) {
  // fdata says 4 x 3 but its data element holds 2 doubles: matio read the
  // next variable's header as the other 10 values (1 2 1.5e-312 ... 5 6).
  const std::string bytes =
      V5Header() + V5Doubles("fdata", 4, 3, {1.0, 2.0}) + V5Doubles("other", 1, 2, {5.0, 6.0});
  const std::string dir = testing::ScratchDir();
  const std::string plain = WriteBytes(dir, "short_data.mat", bytes);
  const std::string e = ErrorOf([&] { (void)ReadMatFile(plain, {"fdata"}); });
  EXPECT_NE(e.find(plain + ": is truncated or damaged"), std::string::npos) << e;
  EXPECT_NE(e.find("declares 4x3 values (96 bytes) but its data element holds 16"),
            std::string::npos) << e;
  // The same inside a compressed element, as MATLAB -v7 writes.
  const std::string packed = WriteBytes(
      dir, "short_data_z.mat", V5Header() + Compressed(V5Doubles("fdata", 4, 3, {1.0, 2.0})));
  const std::string z = ErrorOf([&] { (void)ReadMatFile(packed, {"fdata"}); });
  EXPECT_NE(z.find("declares 4x3 values"), std::string::npos) << z;
  // A compressed stream cut short inside the file.
  std::string cut = Compressed(V5Doubles("fdata", 2, 2, {1.0, 2.0, 3.0, 4.0}));
  cut.resize(cut.size() - 6);
  const uint32_t length = static_cast<uint32_t>(cut.size() - 8);
  std::memcpy(cut.data() + 4, &length, 4);
  const std::string cut_path = WriteBytes(dir, "cut_z.mat", V5Header() + cut);
  const std::string c = ErrorOf([&] { (void)ReadMatFile(cut_path, {"fdata"}); });
  EXPECT_NE(c.find("does not inflate"), std::string::npos) << c;
  // Well-formed files of the same layout read, compressed or not.
  const std::vector<double> v = {1, 2, 3, 4, 5, 6};
  for (const std::string& good :
       {V5Header() + V5Doubles("fdata", 3, 2, v), V5Header() + Compressed(V5Doubles("fdata", 3, 2, v))}) {
    const RawFile raw = ReadMatFile(WriteBytes(dir, "good.mat", good), {"fdata"});
    const RawMatrix& m = raw.variables.at("fdata");
    ASSERT_EQ(m.rows, 3);
    ASSERT_EQ(m.cols, 2);
    EXPECT_EQ(m.at(2, 1), 6.0);
  }
}

TEST(MatReaderFuzzFindings, RefusesAV4HeaderWhoseNameLengthIsBeyondTheFile) {
  // No v5 header, so matio takes it for v4 and allocated the first name at
  // the length the header says: 2 GB here (libFuzzer's out-of-memory).
  const int32_t header[5] = {0, 4, 3, 0, 2000000000};  // double, 4 x 3, real, name length
  std::string bytes(reinterpret_cast<const char*>(header), sizeof header);
  bytes += std::string("fdata\0", 6) + std::string(96, '\0');
  const std::string path = WriteBytes(testing::ScratchDir(), "name_length.mat", bytes);
  const std::string e = ErrorOf([&] { (void)ReadMatFile(path, {"fdata"}); });
  EXPECT_NE(e.find(path + ": not a readable MATLAB .mat file"), std::string::npos) << e;
  EXPECT_NE(e.find("needs 2000000116 bytes but the file has 122"), std::string::npos) << e;
  // Dimensions whose byte count overflows 64 bits are refused too.
  const int32_t wide[5] = {0, 2147483647, 2147483647, 1, 6};
  std::string w(reinterpret_cast<const char*>(wide), sizeof wide);
  w += std::string("fdata\0", 6);
  const std::string wide_path = WriteBytes(testing::ScratchDir(), "wide.mat", w);
  const std::string we = ErrorOf([&] { (void)ReadMatFile(wide_path, {"fdata"}); });
  EXPECT_NE(we.find("not a readable MATLAB .mat file"), std::string::npos) << we;
}

TEST(MatReaderFuzzFindings, RefusesADamagedV73FileOnWhichHdf5Crashes) {
  // libhdf5 1.10.8 copies into a NULL buffer while matio lists these two
  // fuzzed v7.3 files (SIGSEGV, the whole process); they are read in a child
  // process first.
  for (const char* name :
       {"finding_libhdf5_btree_null_read_1.mat", "finding_libhdf5_btree_null_read_2.mat"}) {
    const std::string path = testing::SourcePath(std::string("fuzz/corpus/mat/") + name);
    const std::string e = ErrorOf([&] { (void)MatVariableNames(path); });
    EXPECT_NE(e.find(path + ": is truncated or damaged: HDF5 crashes reading it"),
              std::string::npos) << e;
    const std::string r = ErrorOf([&] { (void)ReadMatFile(path, {"fdata"}); });
    EXPECT_NE(r.find("HDF5 crashes reading it"), std::string::npos) << r;
  }
  // An intact v7.3 file still reads.
  const RawFile raw = ReadMatFile(testing::SourcePath("fuzz/corpus/mat/seed_v73.mat"), {"fdata"});
  EXPECT_EQ(raw.variables.at("fdata").rows, 4);
}

TEST(ChannelMapFuzzFindings, AUnitExponentBeyondTheIntegerRangeIsAnInputError) {
  // std::stoi threw std::out_of_range (an uncaught exception: abort) on the
  // exponent of "deg^66666666666".
  const std::string map =
      "aircraft = \"x\"\n[time]\ncolumn = 1\nunit = \"s\"\n\n[[channel]]\nname = \"alpha\"\ncolumn = 2\n"
      "unit = \"deg^66666666666\"\n";
  const std::string e = ErrorOf([&] { (void)ParseChannelMap(map, "map.toml"); });
  EXPECT_NE(e.find("map.toml"), std::string::npos) << e;
  EXPECT_NE(e.find("exponent out of range ('66666666666')"), std::string::npos) << e;
  const std::string big = ErrorOf([&] {
    (void)ParseChannelMap(std::string(map).replace(map.find("66666666666"), 11, "65"), "map.toml");
  });
  EXPECT_NE(big.find("exponent out of range ('65')"), std::string::npos) << big;
}

TEST(ChannelMapFuzzFindings, ADottedKeyNestedDeeperThanAnyConfigIsRefusedBeforeTomlRecursesOnIt) {
  // 100,000 levels of a.a.a...b = 1 (200 KB): toml++ recursed once per level
  // and overflowed the stack (SIGSEGV), for every TOML aeroid reads.
  std::string deep = "aircraft = \"x\"\n";
  for (int i = 0; i < 100000; ++i) deep += "a.";
  deep += "b = 1\n";
  const std::string e = ErrorOf([&] { (void)ParseChannelMap(deep, "map.toml"); });
  EXPECT_NE(e.find("map.toml:2: a dotted key nests more than 64 levels"), std::string::npos)
      << e.substr(0, 300);
  // Dots in floats, dates, strings and comments, and keys a few levels deep
  // are no keys nested too deep.
  std::string text = "a.b.c = 1.5\nd = 1979-05-27T07:32:00.999Z\n";
  text += "s = \"" + std::string(200, '.') + "\"\nl = '" + std::string(200, '.') + "'\n";
  text += "m = \"\"\"\n" + std::string(200, '.') + "\n\"\"\"\n# " + std::string(200, '.') + "\n";
  text += "v = [1.5, 2.5, 3.5]\n[e.f]\n\"g.h\".i = 2\n";
  const toml::table t = ParseTomlString(text, "ok.toml");
  EXPECT_EQ(t["a"]["b"]["c"].value<double>(), 1.5);
  EXPECT_EQ(t["e"]["f"]["g.h"]["i"].value<int64_t>(), 2);
  EXPECT_EQ(t["s"].value<std::string>().value_or("").size(), 200u);
  EXPECT_EQ(t["l"].value<std::string>().value_or("").size(), 200u);
}

TEST(DelimitedReaderFuzzFindings, AWideFirstRowOverManyBlankLinesReadsWithoutAHugeReservation) {
  // One row of 400,001 fields, then 400,000 blank lines: the row buffer was
  // reserved for rows x columns = 1.6e11 doubles (1.3 TB), std::bad_alloc.
  std::string text = "1";
  for (int i = 0; i < 400000; ++i) text += ",2";
  text += std::string(400000, '\n');
  const RawMatrix m = ParseDelimited(text, "wide.csv", {});
  EXPECT_EQ(m.rows, 1);
  EXPECT_EQ(m.cols, 400001);
  EXPECT_EQ(m.at(0, 400000), 2.0);
}

TEST(DelimitedReaderFuzzFindings, AnOverflowingNumberFollowedByTextIsNotANumber) {
  // "1e400x" overflows from_chars; its fallback took the whole field as +Inf.
  for (const char* text : {"t,a\n0,1\n1,1e400x\n", "0 1\n1 1e400x\n", "0;1\n1;-1e999abc\n"}) {
    const std::string e = ErrorOf([&] { (void)ParseDelimited(text, "f.csv", {}); });
    EXPECT_NE(e.find("f.csv:"), std::string::npos) << text;
    EXPECT_NE(e.find("is not a number"), std::string::npos) << e;
  }
  // An overflowing number alone still reads as +-Inf, as before.
  const RawMatrix m = ParseDelimited("0,1\n1,-1e400\n", "f.csv", {});
  EXPECT_TRUE(std::isinf(m.at(1, 1)) && m.at(1, 1) < 0);
}

}  // namespace
}  // namespace aeroid
