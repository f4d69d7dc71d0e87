// The file-system half of an atomic artifact write: a unique temporary name
// beside the final one, and "make it durable, then rename it into place":
//   std::string temp = TemporaryPathFor("out/m001.h5");  // out/.m001.h5.tmp.<pid>.<n>
//   ... write temp completely, close it ...
//   PublishFile(temp, "out/m001.h5");  // fsync file, rename, fsync folder
// A kill at any moment leaves either the old file or the new one under the
// final name; a temporary file may be left behind (IsTemporaryArtifactName).
#pragma once

#include <string>

namespace aeroid {

// A name in the same folder as `path`, unique within this machine's running
// processes: ".<name>.tmp.<pid>.<counter>".
std::string TemporaryPathFor(const std::string& path);

// True for names TemporaryPathFor makes (leftovers of a killed writer).
bool IsTemporaryArtifactName(const std::string& file_name);

// fsyncs `temp`, renames it onto `path` and fsyncs the folder. Throws
// InputError naming `path` on failure (then `path` keeps what it had).
void PublishFile(const std::string& temp, const std::string& path);

}  // namespace aeroid
