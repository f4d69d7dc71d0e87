// RunIngest over each real data folder in ../shared/data/flight with its
// example channel map: every file matched by the map's include patterns is
// ingested, and the artifacts read back with the expected values.
#include <gtest/gtest.h>

#include <filesystem>

#include "core/progress.h"
#include "core/units.h"
#include "io/maneuver_artifact.h"
#include "stages/ingest.h"
#include "support/test_support.h"

namespace aeroid {
namespace {

IngestSummary IngestFolder(const std::string& folder, const std::string& map,
                           const std::string& out) {
  ProgressSink old = SetProgressSink({});
  IngestOptions o;
  o.inputs = {testing::SharedPath("data/flight/" + folder)};
  o.channel_map = testing::SourcePath("workflows/channel_maps/" + map);
  o.output = out;
  o.num_threads = 2;
  IngestSummary s = RunIngest(o);
  SetProgressSink(old);
  return s;
}

TEST(IngestRealData, IngestsTheHfb320Folder) {
  AEROID_REQUIRE_SHARED_FILE(p, "data/flight/hfb320/hfb320_1_10.asc");
  const std::string out = testing::ScratchDir();
  IngestSummary s = IngestFolder("hfb320", "hfb320.toml", out);
  EXPECT_TRUE(s.outcome.ok()) << s.BriefReport();
  EXPECT_EQ(s.maneuvers, 2);
  Maneuver m = ReadManeuverArtifact(out + "/hfb320_1_10.h5");
  EXPECT_NEAR(m.at("airspeed")[0], 106.0321, 1e-9);
  EXPECT_NEAR(m.at("airspeed").mean(), 106.0, 5.0);
  EXPECT_NEAR(m.at("az").mean(), -9.8, 0.3);
  EXPECT_EQ(m.info.maneuver_type, "elevator_3211_pulse");
}

TEST(IngestRealData, IngestsTheSixAttasMatManeuvers) {
  AEROID_REQUIRE_SHARED_FILE(p, "data/flight/attas/fAttasElv1.mat");
  const std::string out = testing::ScratchDir();
  IngestSummary s = IngestFolder("attas", "attas_mat.toml", out);
  EXPECT_TRUE(s.outcome.ok()) << s.BriefReport();
  EXPECT_EQ(s.files, 6);
  EXPECT_EQ(s.samples, 626 * 2 + 751 * 2 + 1502 * 2);
  Maneuver m = ReadManeuverArtifact(out + "/fAttasRud1.h5");
  EXPECT_NEAR(m.info.start_time, 110.16, 1e-9);
  EXPECT_LT(m.at("alpha").cwiseAbs().maxCoeff(), 0.2);  // radians
  EXPECT_NEAR(m.sensors.at("alpha_vane").position_body.x(), 13.08, 1e-12);
}

TEST(IngestRealData, IngestsBothAttasStallFiles) {
  AEROID_REQUIRE_SHARED_FILE(p, "data/flight/attas/fAttas_qst02.asc");
  const std::string out = testing::ScratchDir();
  IngestSummary a = IngestFolder("attas", "attas_qst01.toml", out);
  IngestSummary b = IngestFolder("attas", "attas_qst02.toml", out);
  EXPECT_TRUE(a.outcome.ok() && b.outcome.ok()) << a.BriefReport() << "\n" << b.BriefReport();
  EXPECT_EQ(a.samples + b.samples, 3001 + 2051);
}

TEST(IngestRealData, IngestsTheSidpacFilesWithTheirMaps) {
  AEROID_REQUIRE_SHARED_FILE(p, "data/flight/sidpac/harv_lon_fdata_250h.asc");
  const std::string out = testing::ScratchDir();
  IngestSummary harv = IngestFolder("sidpac", "sidpac_harv_asc.toml", out);
  EXPECT_TRUE(harv.outcome.ok()) << harv.BriefReport();
  EXPECT_EQ(harv.files, 2);  // the *_t.asc time files are not taken as maneuvers
  IngestSummary totter = IngestFolder("sidpac", "sidpac_totter_fdata.toml", out);
  EXPECT_TRUE(totter.outcome.ok()) << totter.BriefReport();
  EXPECT_EQ(totter.files, 2);
  IngestSummary vectors = IngestFolder("sidpac", "sidpac_totter_vectors.toml", out);
  EXPECT_TRUE(vectors.outcome.ok()) << vectors.BriefReport();
  IngestSummary dcmp = IngestFolder("sidpac", "sidpac_harv_mat.toml", out);
  EXPECT_TRUE(dcmp.outcome.ok()) << dcmp.BriefReport();

  Maneuver lon = ReadManeuverArtifact(out + "/harv_lon_fdata_250h.h5");
  bool sentinel = false;
  for (const auto& q : lon.quality) sentinel |= q.check == "sentinel";
  EXPECT_TRUE(sentinel);
  Maneuver t = ReadManeuverArtifact(out + "/totter_lon_data.h5");
  EXPECT_NEAR(t.at("mass")[0], 323.783 * kSlugToKg, 0.01);
}

}  // namespace
}  // namespace aeroid
