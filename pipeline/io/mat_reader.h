// Reader of MATLAB .mat files (v5, and v7.3 through matio's HDF5 support) as
// raw matrices: each requested numeric variable becomes one column-major
// RawMatrix (a row or column vector becomes one column). Flight-test exports
// hold either one matrix of columns (SIDPAC "fdata", ATTAS "fAttasElv1") or one
// vector per channel (SIDPAC "totter_lon_data.mat": time, v, alpha, ...).
//   RawFile raw = ReadMatFile("fAttasElv1.mat", {"fAttasElv1"});
//   const RawMatrix& m = raw.variables.at("fAttasElv1");   // 626 x 45
#pragma once

#include <string>
#include <vector>

#include "io/raw_table.h"

namespace aeroid {

// Reads the named variables (every numeric 2-D variable when `variables` is
// empty). A missing variable is an InputError naming the file and listing the
// variables it has; a non-numeric, complex, sparse or >2-D one is refused.
RawFile ReadMatFile(const std::string& path, const std::vector<std::string>& variables);

// Names of all variables in the file, in file order.
std::vector<std::string> MatVariableNames(const std::string& path);

}  // namespace aeroid
