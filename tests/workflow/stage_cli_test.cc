// The stage executables' one interface (stages/stage_cli.h): every Options
// field is a flag of the config key's name (and its dashed spelling), the
// positional arguments fill the input list, flags override the config, and
// the Options' own validation names the bad value; one word per thing
// (`maneuvers` for maneuver artifacts, `free` for what is estimated), the old
// spellings still read with a note.
#include <fstream>

#include <gtest/gtest.h>

#include "stage_cli.h"
#include "core/progress.h"
#include "stages/estimate.h"
#include "stages/kinematic.h"
#include "support/test_support.h"

namespace aeroid {
namespace {

StageCliSpec Spec() {
  return {"kinematic", "test", "maneuvers", false, {{"output", "-o"}, {"num_threads", "-j"}}};
}

// Parses `args` (after the program name); the exit code if Parse said stop, else -1.
int Parse(StageCli<KinematicOptions>* cli, std::vector<std::string> args) {
  args.insert(args.begin(), "aeroid-kinematic");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  int code = -1;
  if (!cli->Parse(static_cast<int>(argv.size()), argv.data(), &code)) return code;
  return -1;
}

TEST(StageCli, EveryFieldIsAFlagOfItsConfigKeysNameAndFlagsOverrideTheConfig) {
  const std::string dir = testing::ScratchDir();
  std::ofstream(dir + "/k.toml") << "[kinematic]\nmax_iterations = 7\nnoise_cycles = 3\n"
                                    "free = [\"b_ax\"]\ngust_states = true\n";
  StageCli<KinematicOptions> cli(Spec());
  ASSERT_EQ(Parse(&cli, {"--config", dir + "/k.toml", "--max_iterations", "9", "--noise-cycles",
                         "1", "-o", "cal.h5", "--gust_states=false", "-j", "2", "m1.h5", "m2.h5"}),
            -1);
  const KinematicOptions o = cli.Resolve();
  EXPECT_EQ(o.max_iterations, 9);  // flag over config
  EXPECT_EQ(o.noise_cycles, 1);    // dashed spelling
  EXPECT_EQ(o.free, std::vector<std::string>{"b_ax"});  // config over default
  EXPECT_FALSE(o.gust_states);
  EXPECT_EQ(o.output, "cal.h5");
  EXPECT_EQ(o.num_threads, 2);
  EXPECT_EQ(o.inputs, (std::vector<std::string>{"m1.h5", "m2.h5"}));
  EXPECT_EQ(o.max_delay, KinematicOptions().max_delay);  // neither: the default
}

TEST(StageCli, HelpShowsEachFieldsDefaultAndBadValuesAreNamed) {
  StageCli<KinematicOptions> cli(Spec());
  const std::string help = cli.app().help();
  EXPECT_NE(help.find("--max_iterations,--max-iterations"), std::string::npos) << help;
  EXPECT_NE(help.find("(default: 30)"), std::string::npos) << help;
  EXPECT_NE(help.find("--version"), std::string::npos);
  ASSERT_EQ(Parse(&cli, {"--max_iterations", "0", "m.h5"}), -1);
  try {
    cli.Resolve();
    ADD_FAILURE() << "max_iterations = 0 accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("max_iterations must be >= 1"), std::string::npos)
        << e.what();
  }
  StageCli<KinematicOptions> bad(Spec());
  EXPECT_EQ(Parse(&bad, {"--no_such_flag", "1"}), kExitBadUsage);
}

TEST(StageCli, AnUnknownConfigKeyIsAnErrorNamingTheLine) {
  const std::string dir = testing::ScratchDir();
  std::ofstream(dir + "/k.toml") << "[kinematic]\nmax_iteration = 7\n";
  StageCli<KinematicOptions> cli(Spec());
  ASSERT_EQ(Parse(&cli, {"--config", dir + "/k.toml", "m.h5"}), -1);
  try {
    cli.Resolve();
    ADD_FAILURE() << "unknown key accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("k.toml:2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("unknown key 'max_iteration'"), std::string::npos);
  }
}

TEST(StageCli, OneWordPerThingAndTheOldSpellingsStillReadWithANote) {
  // The same key in every stage for the same thing.
  EXPECT_EQ(OptionFields(KinematicOptions{}).front().name, "maneuvers");
  bool estimate_free = false;
  for (const OptionField& f : OptionFields(EstimateOptions{})) {
    EXPECT_NE(f.name, "free_parameters");
    estimate_free |= f.name == "free";
  }
  EXPECT_TRUE(estimate_free);

  const std::string dir = testing::ScratchDir();
  std::ofstream(dir + "/k.toml") << "[kinematic]\ninputs = [\"a.h5\", \"b.h5\"]\n";
  std::vector<std::string> notes;
  const ProgressSink old = SetProgressSink([&](const std::string& l) { notes.push_back(l); });
  StageCli<KinematicOptions> cli(Spec());
  ASSERT_EQ(Parse(&cli, {"--config", dir + "/k.toml"}), -1);
  const KinematicOptions o = cli.Resolve();
  SetProgressSink(old);
  EXPECT_EQ(o.inputs, (std::vector<std::string>{"a.h5", "b.h5"}));
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_NE(notes[0].find("k.toml:2: 'inputs' is the old name of 'maneuvers'"), std::string::npos)
      << notes[0];

  StageCli<KinematicOptions> flag(Spec());  // the old flag too
  ASSERT_EQ(Parse(&flag, {"--inputs", "c.h5"}), -1);
  EXPECT_EQ(flag.Resolve().inputs, std::vector<std::string>{"c.h5"});

  std::ofstream(dir + "/e.toml") << "[estimate]\nfree_parameters = [\"CL.alpha[1]\"]\n"
                                    "free = [\"Cm.q\"]\n";
  StageCli<EstimateOptions> both({"estimate", "test", "maneuvers", true, {}});
  std::vector<std::string> args = {"aeroid-estimate", "--config", dir + "/e.toml"};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  int code = -1;
  ASSERT_TRUE(both.Parse(static_cast<int>(argv.size()), argv.data(), &code));
  try {
    both.Resolve();
    ADD_FAILURE() << "both spellings accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("both 'free_parameters' and 'free' are given"),
              std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace aeroid
