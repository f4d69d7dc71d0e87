// Writes the binary seeds of the fuzz corpus (fuzz/corpus/): tiny .mat files
// of each version matio writes (v4, v5, v5 compressed, v7.3) and a tiny
// maneuver artifact (and its copy in HDF5's earliest format), each written by
// the code the readers are meant for, so
// the seeds are valid files of today's layout. Run after a layout change:
//   build/fuzz/aeroid_fuzz_make_seeds fuzz/corpus
#include <hdf5.h>
#include <matio.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "io/maneuver_artifact.h"

namespace {

bool WriteMat(const std::string& path, mat_ft version, matio_compression compression) {
  mat_t* m = Mat_CreateVer(path.c_str(), nullptr, version);
  if (!m) return false;
  // A 4 x 3 matrix of columns (time, alpha, q) and a 1 x 4 single row vector.
  double fdata[12] = {0.0, 0.05, 0.1, 0.15, 0.02, 0.03, 0.05, 0.04, 0.0, 0.01, -0.01, 0.0};
  size_t dims[2] = {4, 3};
  matvar_t* v = Mat_VarCreate("fdata", MAT_C_DOUBLE, MAT_T_DOUBLE, 2, dims, fdata, 0);
  Mat_VarWrite(m, v, compression);
  Mat_VarFree(v);
  float alpha[4] = {1.5f, 2.5f, 3.5f, 4.5f};
  size_t rdims[2] = {1, 4};
  v = Mat_VarCreate("alpha", MAT_C_SINGLE, MAT_T_SINGLE, 2, rdims, alpha, 0);
  Mat_VarWrite(m, v, compression);
  Mat_VarFree(v);
  if (version != MAT_FT_MAT4) {
    int16_t counts[3] = {1, -2, 3};
    size_t cdims[2] = {3, 1};
    v = Mat_VarCreate("counts", MAT_C_INT16, MAT_T_INT16, 2, cdims, counts, 0);
    Mat_VarWrite(m, v, compression);
    Mat_VarFree(v);
  }
  Mat_Close(m);
  return true;
}

void WriteManeuver(const std::string& path) {
  aeroid::Maneuver m;
  m.info.id = "m0001";
  m.info.source_file = "raw/m0001.csv";
  m.info.source_sha256 = std::string(64, '0');
  m.info.aircraft = "hfb320";
  m.info.maneuver_type = "3211";
  m.info.mach = 0.4;
  m.info.configuration["flaps"] = "up";
  m.info.sample_rate = 10.0;
  m.time = Eigen::VectorXd::LinSpaced(4, 0.0, 0.3);
  m.channels["alpha"] = Eigen::VectorXd::Constant(4, 0.05);
  m.channels["q"] = Eigen::VectorXd::LinSpaced(4, -0.01, 0.02);
  m.sensors["alpha_vane"].position_body = Eigen::Vector3d(4.0, 0.0, -0.2);
  m.quality.push_back({aeroid::Severity::kWarning, "range", "alpha", "alpha above 0.04 rad", 4});
  aeroid::Provenance p;
  p.stage = "ingest";
  p.inputs.push_back({"raw/m0001.csv", std::string(64, '0'), "raw_data"});
  p.options.push_back({"resample_rate", "double", "10", "Hz", ""});
  aeroid::WriteManeuverArtifact(path, m, p);
}

// The same artifact in HDF5's earliest file format (as h5py and older tools
// write by default): object headers without checksums, so that the fuzzer's
// mutations reach HDF5's parsing of them instead of failing the checksum.
bool CopyToEarliestFormat(const std::string& from, const std::string& to) {
  hid_t src = H5Fopen(from.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  hid_t dst = H5Fcreate(to.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (src < 0 || dst < 0) return false;
  bool ok = true;
  H5G_info_t info;
  H5Gget_info(src, &info);
  for (hsize_t i = 0; i < info.nlinks; ++i) {
    char name[256];
    H5Lget_name_by_idx(src, "/", H5_INDEX_NAME, H5_ITER_INC, i, name, sizeof name, H5P_DEFAULT);
    ok = ok && H5Ocopy(src, name, dst, name, H5P_DEFAULT, H5P_DEFAULT) >= 0;
  }
  H5O_info_t root;
  H5Oget_info(src, &root);
  for (hsize_t i = 0; i < root.num_attrs; ++i) {  // the root attributes, fixed-size types only
    hid_t a = H5Aopen_by_idx(src, "/", H5_INDEX_NAME, H5_ITER_INC, i, H5P_DEFAULT, H5P_DEFAULT);
    char name[256];
    H5Aget_name(a, sizeof name, name);
    hid_t type = H5Aget_type(a), space = H5Aget_space(a);
    std::vector<char> buffer(H5Aget_storage_size(a) + 1);
    ok = ok && H5Aread(a, type, buffer.data()) >= 0;
    hid_t b = H5Acreate2(dst, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
    ok = ok && b >= 0 && H5Awrite(b, type, buffer.data()) >= 0;
    H5Aclose(b);
    H5Sclose(space);
    H5Tclose(type);
    H5Aclose(a);
  }
  H5Fclose(dst);
  H5Fclose(src);
  return ok;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: %s CORPUS_FOLDER (fuzz/corpus)\n", argv[0]);
    return 2;
  }
  const std::filesystem::path corpus(argv[1]);
  std::filesystem::create_directories(corpus / "mat");
  std::filesystem::create_directories(corpus / "artifact");
  bool ok = WriteMat((corpus / "mat/seed_v5.mat").string(), MAT_FT_MAT5, MAT_COMPRESSION_NONE) &&
            WriteMat((corpus / "mat/seed_v5_compressed.mat").string(), MAT_FT_MAT5,
                     MAT_COMPRESSION_ZLIB) &&
            WriteMat((corpus / "mat/seed_v4.mat").string(), MAT_FT_MAT4, MAT_COMPRESSION_NONE) &&
            WriteMat((corpus / "mat/seed_v73.mat").string(), MAT_FT_MAT73, MAT_COMPRESSION_NONE);
  if (!ok) {
    std::fprintf(stderr, "make_seeds: matio could not write the .mat seeds\n");
    return 1;
  }
  WriteManeuver((corpus / "artifact/seed_maneuver.h5").string());
  if (!CopyToEarliestFormat((corpus / "artifact/seed_maneuver.h5").string(),
                            (corpus / "artifact/seed_maneuver_earliest_format.h5").string())) {
    std::fprintf(stderr, "make_seeds: could not copy the artifact to the earliest format\n");
    return 1;
  }
  std::printf("make_seeds: wrote the .mat and artifact seeds under %s\n", corpus.c_str());
  return 0;
}
