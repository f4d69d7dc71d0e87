// Regression tests of what fuzzing the io readers found (fuzz/README.md):
// each input here once crashed a reader, made it allocate without bound or
// read garbage as data; each must now be an InputError naming the file (or a
// correct result). The inputs are also in fuzz/corpus/<target>/.
#include <hdf5.h>

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "core/error.h"
#include "io/artifact.h"
#include "io/delimited_reader.h"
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
