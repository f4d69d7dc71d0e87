// The old name of a renamed option key, still read: an Options struct lists
// its renamed keys as
//   static constexpr RenamedKey kRenamedKeys[] = {{"inputs", "maneuvers"}};
// (the old spelling, the field's name now). The TOML reader
// (io/options_toml.h) and the stage CLI (stages/stage_cli.h) accept the old
// name, with a deprecation note for a config key, and refuse both at once.
#pragma once

namespace aeroid {

struct RenamedKey {
  const char* old_name;
  const char* new_name;
};

}  // namespace aeroid
