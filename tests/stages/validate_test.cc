// The validation stage on a small synthetic archive: an estimate from two of
// four maneuvers, validated on all four (two held out) plus bad inputs that
// fail alone; the artifact follows its schema and is the same whatever the
// thread count; the report opens in headless Chromium with the network off
// (skipped, saying so, when chromium is absent).
#include "stages/validate.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <unistd.h>

#include <gtest/gtest.h>
#include <tbb/global_control.h>

#include "core/error.h"
#include "estimation/aero_test_case.h"
#include "estimation/validation_metrics.h"
#include "io/artifact.h"
#include "io/maneuver_artifact.h"
#include "io/schema_check.h"
#include "model/atmosphere.h"
#include "stages/estimate.h"
#include "support/test_support.h"

namespace aeroid {
namespace {

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// Four maneuvers written as artifacts (types and Mach in their metadata), a
// model estimated from the first two, and the paths.
struct Fixture {
  std::string dir, model;
  std::vector<std::string> maneuvers;
};

const Fixture& SharedFixture() {
  static const Fixture f = [] {
    Fixture f;
    // Its own folder beside the tests' (ScratchDir is per test and emptied
    // on every call), shared by the tests of this file.
    f.dir = (std::filesystem::path(testing::ScratchDir()).parent_path() /
             ("validate-fixture-" + std::to_string(::getpid())))
                .string();
    std::filesystem::remove_all(f.dir);
    std::filesystem::create_directories(f.dir);
    const std::string structure = f.dir + "/structure.toml";
    std::ofstream(structure) << testing_aero::kStructureToml;
    // Four three-axis-doublet maneuvers (30 s, each at its own flight
    // condition), so that the held-out ones excite what the training ones
    // identify. (With the first 8 s of the four test-archive types, the
    // identified model was worse than the a priori one in q on the held-out
    // bank-to-bank roll, calm or not: 0.0121 against 0.0120 rad/s rms.)
    std::vector<Maneuver> archive =
        testing_aero::SyntheticArchive(testing_aero::TruthModel(), 4, 0.0, [](toml::table* c) {
          testing::SetConfig(c, "archive", "types", toml::array{"three_axis_doublets"});
        });
    for (size_t k = 0; k < archive.size(); ++k) {
      Maneuver& m = archive[k];
      m.info.maneuver_type = k % 2 == 0 ? "doublet" : "3211";
      const double v = m.at("airspeed").mean();
      const double h = m.at("altitude").mean();
      m.info.mach = v / StandardAtmosphere(h).speed_of_sound;
      m.info.altitude = h;
      const std::string path = f.dir + "/" + m.info.id + ".h5";
      WriteManeuverArtifact(path, m, Provenance{"test", {}, {}});
      f.maneuvers.push_back(path);
    }
    EstimateOptions e;
    e.structure = structure;
    e.maneuvers = {f.maneuvers[0], f.maneuvers[1]};
    e.output = f.model = f.dir + "/model.h5";
    e.taus_s = {0.05, 0.5};
    e.max_iterations = 8;
    e.num_threads = 2;
    RunEstimate(e, testing_aero::Baseline());
    return f;
  }();
  return f;
}

ValidateOptions BaseOptions(const Fixture& f, const std::string& out) {
  ValidateOptions o;
  o.model = f.model;
  o.maneuvers = f.maneuvers;
  o.output = out + "/validation.h5";
  o.num_threads = 2;
  return o;
}

TEST(Validate, HoldsOutTheManeuversTheEstimateDidNotUseAndBeatsTheAprioriModelOnThem) {
  const Fixture& f = SharedFixture();
  const std::string out = testing::ScratchDir();
  const ValidateSummary s = RunValidate(BaseOptions(f, out), testing_aero::Baseline());
  EXPECT_EQ(s.termination, ValidateTermination::kCompleted);
  ASSERT_EQ(s.maneuvers.size(), 4u);
  EXPECT_FALSE(s.maneuvers[0].held_out);
  EXPECT_FALSE(s.maneuvers[1].held_out);
  EXPECT_TRUE(s.maneuvers[2].held_out);
  EXPECT_TRUE(s.maneuvers[3].held_out);
  EXPECT_EQ(s.held_out, 2);
  EXPECT_EQ(s.training, 2);
  ASSERT_EQ(s.models.size(), 2u);
  EXPECT_EQ(s.models[0], "a priori");
  EXPECT_EQ(s.models[1], "identified");
  // The increment is the truth's, so the identified model removes most of
  // the a priori model's error in pitch on the maneuvers it never saw.
  const auto q = std::find(s.channels.begin(), s.channels.end(), "q") - s.channels.begin();
  ASSERT_LT(q, static_cast<long>(s.channels.size()));
  for (int k : {2, 3}) {
    const ManeuverValidation& m = s.maneuvers[k];
    ASSERT_FALSE(m.runs[1].diverged);
    EXPECT_LT(m.runs[1].channels[q].rms, 0.5 * m.runs[0].channels[q].rms) << m.id;
    EXPECT_GT(m.runs[1].channels[q].r_squared, m.runs[0].channels[q].r_squared) << m.id;
  }
  // Totals: all, both types and the bins, for each set.
  int held_out_groups = 0;
  for (const GroupTotals& g : s.groups) held_out_groups += g.held_out ? 1 : 0;
  EXPECT_GE(held_out_groups, 3);
  EXPECT_NE(s.BriefReport().find("held-out maneuvers (2)"), std::string::npos) << s.BriefReport();
  EXPECT_TRUE(
      CheckArtifactAgainstSchema(s.artifact, testing::SourcePath("schemas/validation.schema.toml"))
          .empty())
      << [&] {
           std::string all;
           for (const auto& p : CheckArtifactAgainstSchema(
                    s.artifact, testing::SourcePath("schemas/validation.schema.toml")))
             all += p + "\n";
           return all;
         }();
}

// The artifact's per-maneuver metrics are those of its own time histories,
// recomputed here from the stored series.
TEST(Validate, StoresMetricsThatMatchItsStoredTimeHistories) {
  const Fixture& f = SharedFixture();
  const std::string out = testing::ScratchDir();
  const ValidateSummary s = RunValidate(BaseOptions(f, out), testing_aero::Baseline());
  ArtifactReader r(s.artifact, "aeroid.validation", 1);
  const auto channels = r.ReadStrings("/channels/names");
  const auto units = r.ReadStrings("/channels/units");
  for (size_t c = 0; c < channels.size(); ++c) {
    if (channels[c] == "psi" || channels[c] == "phi") continue;  // compared wrapped
    const Eigen::VectorXd rms = r.ReadVector("/metrics/model_1/" + channels[c] + "/rms", units[c]);
    const Eigen::VectorXd y = r.ReadVector("/histories/0003/measured/" + channels[c], units[c]);
    const Eigen::VectorXd yhat = r.ReadVector("/histories/0003/model_1/" + channels[c], units[c]);
    const ChannelMetrics m =
        ComputeChannelMetrics(std::span<const double>(y.data(), y.size()),
                              std::span<const double>(yhat.data(), yhat.size()), 20);
    EXPECT_NEAR(m.rms, rms[3], 1e-12 * (1.0 + rms[3])) << channels[c];
  }
}

// The same options (num_threads 0 = every worker TBB allows) run on one and
// on two threads, by TBB's global limit, and written to the same path: the
// same bytes.
TEST(Validate, WritesTheSameBytesWhateverTheThreadCount) {
  const Fixture& f = SharedFixture();
  const std::string out = testing::ScratchDir();
  std::vector<std::string> bytes;
  std::vector<ValidateSummary> runs;
  for (int threads : {1, 2}) {
    tbb::global_control limit(tbb::global_control::max_allowed_parallelism, threads);
    ValidateOptions o = BaseOptions(f, out);
    o.num_threads = 0;
    runs.push_back(RunValidate(o, testing_aero::Baseline()));
    bytes.push_back(ReadText(o.output));
  }
  ASSERT_FALSE(bytes[0].empty());
  EXPECT_TRUE(bytes[0] == bytes[1]) << "the artifact depends on the thread count";
  for (size_t k = 0; k < runs[0].maneuvers.size(); ++k)
    for (size_t c = 0; c < runs[0].channels.size(); ++c)
      EXPECT_EQ(runs[0].maneuvers[k].runs[1].channels[c].rms,
                runs[1].maneuvers[k].runs[1].channels[c].rms);
}

TEST(Validate, LetsABadManeuverFailAloneAndNamesIt) {
  const Fixture& f = SharedFixture();
  const std::string out = testing::ScratchDir();
  ValidateOptions o = BaseOptions(f, out);
  // Not an HDF5 file.
  const std::string broken = out + "/broken.h5";
  std::ofstream(broken) << "not hdf5";
  // A readable maneuver the filter cannot start: no airspeed and no alpha.
  Maneuver m = ReadManeuverArtifact(f.maneuvers[2]);
  m.info.id = "no_air_data";
  m.channels.erase("airspeed");
  m.channels.erase("alpha");
  const std::string no_air_data = out + "/no_air_data.h5";
  WriteManeuverArtifact(no_air_data, m, Provenance{"test", {}, {}});
  o.maneuvers.insert(o.maneuvers.begin() + 1, broken);
  o.maneuvers.push_back(no_air_data);
  const ValidateSummary s = RunValidate(o, testing_aero::Baseline());
  EXPECT_EQ(s.termination, ValidateTermination::kSomeFailed);
  EXPECT_EQ(s.maneuvers.size(), 4u);
  EXPECT_EQ(s.outcome.items, 6);
  ASSERT_EQ(s.outcome.failures.size(), 2u);
  EXPECT_EQ(s.outcome.failures[0].item, broken);
  EXPECT_EQ(s.outcome.failures[1].item, "no_air_data");
  EXPECT_NE(s.BriefReport().find("no_air_data"), std::string::npos);
  // Nothing usable at all is an InputError, not an empty artifact.
  o.maneuvers = {broken};
  EXPECT_THROW(RunValidate(o, testing_aero::Baseline()), InputError);
}

TEST(Validate, RejectsBadOptionsWithAMessage) {
  ValidateOptions o;
  std::string error;
  EXPECT_TRUE(o.IsValid(&error)) << error;  // the defaults
  o.whiteness_lags = 0;
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("whiteness_lags"), std::string::npos);
  o.whiteness_lags = 20;
  o.mach_bins = {0.5, 0.3};
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("increasing"), std::string::npos);
  o.mach_bins = {0.0, 1.0};
  o.outputs = {"alpha", "nz"};
  EXPECT_FALSE(o.IsValid(&error));
  EXPECT_NE(error.find("nz"), std::string::npos);
  o.outputs = {};
  EXPECT_TRUE(o.IsValid(&error)) << error;
}

// ---- the report in headless Chromium -----------------------------------------

std::string FindChromium() {
  for (const char* p : {"/usr/bin/chromium", "/usr/bin/chromium-browser"})
    if (std::filesystem::exists(p)) return p;
  return "";
}

TEST(ValidateReport, OpensOfflineInHeadlessChromiumWithEveryPlotDrawnAndNoScriptError) {
  const Fixture& f = SharedFixture();
  const std::string out = testing::ScratchDir();
  ValidateOptions o = BaseOptions(f, out);
  o.report = out + "/report";
  const ValidateSummary s = RunValidate(o, testing_aero::Baseline());
  const std::string html = ReadText(o.report + "/index.html");
  ASSERT_FALSE(html.empty());
  ASSERT_TRUE(std::filesystem::exists(o.report + "/plotly.min.js"));
  // Self-contained: nothing outside the folder is referenced.
  EXPECT_EQ(html.find("http://"), std::string::npos);
  EXPECT_EQ(html.find("https://"), std::string::npos);
  EXPECT_EQ(html.find("//cdn"), std::string::npos);
  const std::regex src("(src|href)=\"([^\"]*)\"");
  for (auto it = std::sregex_iterator(html.begin(), html.end(), src); it != std::sregex_iterator();
       ++it)
    EXPECT_EQ((*it)[2].str(), "plotly.min.js") << "references " << (*it)[2].str();

  const std::string chromium = FindChromium();
  if (chromium.empty())
    GTEST_SKIP() << "chromium not installed (tools/setup-debian.sh installs it)";
  // The network off: every host resolves nowhere and the proxy is a closed
  // port, so a page that needed anything from outside would miss it.
  const std::string dom = out + "/dom.html", log = out + "/chromium.log";
  const std::string cmd = "timeout 120 " + chromium +
                          " --headless --disable-gpu --no-sandbox --no-first-run"
                          " --user-data-dir=" +
                          out + "/profile" +
                          " --proxy-server=127.0.0.1:9 --host-resolver-rules='MAP * ~NOTFOUND'"
                          " --enable-logging=stderr --v=0 --virtual-time-budget=20000"
                          " --dump-dom 'file://" +
                          o.report + "/index.html#all' > " + dom + " 2> " + log;
  ASSERT_EQ(std::system(cmd.c_str()), 0) << ReadText(log);
  const std::string page = ReadText(dom);
  std::smatch status;
  const std::regex status_re("id=\"report-status\"([^>]*)>");
  ASSERT_TRUE(std::regex_search(page, status, status_re)) << page.substr(0, 2000);
  const std::string attrs = status[1].str();
  auto attr = [&](const std::string& name) {
    std::smatch m;
    const std::regex re("data-" + name + "=\"([^\"]*)\"");
    return std::regex_search(attrs, m, re) ? m[1].str() : std::string("?");
  };
  EXPECT_EQ(attr("done"), "1") << ReadText(log);
  EXPECT_EQ(attr("errors"), "0") << ReadText(log);
  EXPECT_EQ(attr("empty"), "0");
  // Expected figures: one time history per maneuver, one per coefficient
  // curve the data hold (coefficients with increment terms and their
  // derivatives), two of the tau schedule.
  size_t curves = 0;
  for (size_t at = html.find("\"coefficient\":"); at != std::string::npos;
       at = html.find("\"coefficient\":", at + 1))
    ++curves;
  EXPECT_GE(curves, 6u);  // CL, CD, CY, Cl_stab, Cm, Cn_stab at least
  const int expected = static_cast<int>(s.maneuvers.size() + curves) + 2;
  EXPECT_EQ(attr("plots"), std::to_string(expected));
  // Plotly drew them: one plot container per figure, each with line paths.
  size_t containers = 0;
  for (size_t at = page.find("class=\"plot-container"); at != std::string::npos;
       at = page.find("class=\"plot-container", at + 1))
    ++containers;
  EXPECT_EQ(containers, static_cast<size_t>(expected));
  EXPECT_NE(page.find("class=\"js-line\""), std::string::npos);
  EXPECT_EQ(ReadText(log).find("Uncaught"), std::string::npos) << ReadText(log);
}

}  // namespace
}  // namespace aeroid
