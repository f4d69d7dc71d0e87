// StageMain (see stage_cli.h).
#include "stage_cli.h"

#include <filesystem>
#include <iostream>

namespace aeroid {

int StageMain(const std::string& program, const std::function<int()>& body) {
  try {
    return body();
  } catch (const InputError& e) {
    std::cerr << program << ": " << e.what() << "\n";
    return kExitNothingDone;
  } catch (const std::filesystem::filesystem_error& e) {
    std::cerr << program << ": " << e.what()
              << ". Check that the output is writable and has free space\n";
    return kExitNothingDone;
  }
}

}  // namespace aeroid
