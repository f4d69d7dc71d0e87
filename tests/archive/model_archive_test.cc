// The model archive: concurrent registrations from two processes all land;
// ids are content hashes and copies immutable; lookup by prefix and tag;
// parents; bad archives refused; the diff of two versions.
#include "archive/model_archive.h"

#include <sqlite3.h>
#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>
#include <thread>

#include <gtest/gtest.h>

#include "archive/archive_test_model.h"
#include "archive/model_export.h"
#include "archive/model_version.h"
#include "archive/registration.h"
#include "core/error.h"
#include "core/sha256.h"
#include "io/artifact.h"
#include "io/maneuver_artifact.h"
#include "model/model_structure.h"
#include "support/test_support.h"

namespace aeroid {
namespace {

ModelVersion FakeVersion(const std::string& bytes, const std::string& aircraft) {
  ModelVersion v;
  v.id = Sha256Hex(bytes);
  v.aircraft = aircraft;
  v.created_utc = "2026-12-16T00:00:00Z";
  v.inputs = {{"maneuver", "m1.h5", Sha256Hex("m1")}, {"structure", "s.toml", Sha256Hex("s")}};
  v.envelope = {{"alpha", -0.1, 0.3, "maneuvers"}};
  return v;
}

std::string Bytes(int writer, int k) {
  return "model artifact of writer " + std::to_string(writer) + " number " + std::to_string(k);
}

std::string FileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(ModelArchive, TwoProcessesRegisteringAtOnceLoseNothing) {
  const std::string dir = testing::ScratchDir() + "/archive";
  ModelArchive::Open(dir, true);
  constexpr int kEach = 40;
  std::vector<pid_t> children;
  for (int w = 0; w < 2; ++w) {
    const pid_t pid = fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
      int failures = 0;
      try {
        ModelArchive a = ModelArchive::Open(dir, true);
        for (int k = 0; k < kEach; ++k) {
          const std::string b = Bytes(w, k);
          failures += !a.Register(FakeVersion(b, "writer " + std::to_string(w)), b);
          // Both also register one shared model: exactly one of them adds it.
          if (k == kEach / 2) a.Register(FakeVersion("shared", "both"), "shared");
        }
      } catch (...) {
        _exit(2);
      }
      _exit(failures == 0 ? 0 : 1);
    }
    children.push_back(pid);
  }
  for (pid_t pid : children) {
    int status = 0;
    ASSERT_EQ(waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFEXITED(status));
    EXPECT_EQ(WEXITSTATUS(status), 0);
  }
  const ModelArchive a = ModelArchive::Open(dir, false);
  const std::vector<ModelVersion> all = a.List();
  EXPECT_EQ(all.size(), 2u * kEach + 1);
  EXPECT_EQ(a.List({"writer 0", ""}).size(), static_cast<size_t>(kEach));
  for (int w = 0; w < 2; ++w)
    for (int k = 0; k < kEach; ++k) {
      const std::string b = Bytes(w, k);
      const auto v = a.Find(Sha256Hex(b));
      ASSERT_TRUE(v.has_value()) << w << " " << k;
      EXPECT_EQ(v->inputs.size(), 2u);
      EXPECT_EQ(v->envelope.size(), 1u);
      EXPECT_EQ(FileBytes(a.ModelPath(v->id)), b);
    }
}

TEST(ModelArchive, ThreadsWithTheirOwnConnectionsRegisterAtOnce) {
  const std::string dir = testing::ScratchDir() + "/archive";
  std::vector<std::thread> threads;
  std::atomic<int> added{0};
  for (int w = 0; w < 4; ++w)
    threads.emplace_back([&, w] {
      ModelArchive a = ModelArchive::Open(dir, true);
      for (int k = 0; k < 10; ++k) added += a.Register(FakeVersion(Bytes(w, k), "t"), Bytes(w, k));
    });
  for (auto& t : threads) t.join();
  EXPECT_EQ(added.load(), 40);
  EXPECT_EQ(ModelArchive::Open(dir, false).List().size(), 40u);
}

TEST(ModelArchive, FindsVersionsByPrefixAndTagAndRefusesAmbiguity) {
  const std::string dir = testing::ScratchDir() + "/archive";
  ModelArchive a = ModelArchive::Open(dir, true);
  std::vector<std::string> ids;
  for (int k = 0; k < 40; ++k) {
    const std::string b = Bytes(0, k);
    ASSERT_TRUE(a.Register(FakeVersion(b, "x"), b));
    EXPECT_FALSE(a.Register(FakeVersion(b, "x"), b));  // same bytes: same version
    ids.push_back(Sha256Hex(b));
  }
  EXPECT_EQ(a.Get(ids[3].substr(0, 12)).id, ids[3]);
  EXPECT_EQ(a.Get(ids[3]).id, ids[3]);
  a.Tag(ids[5], "flight-release-1");
  EXPECT_EQ(a.Get("flight-release-1").id, ids[5]);
  EXPECT_EQ(a.List({"", "flight-release-1"}).size(), 1u);
  EXPECT_EQ(a.Get(ids[5]).tags, std::vector<std::string>{"flight-release-1"});
  // 40 ids share a first hex digit with others: one digit is too few.
  EXPECT_THROW(a.Get(ids[0].substr(0, 1)), InputError);
  EXPECT_THROW(a.Get("0000000000000"), InputError);
  EXPECT_THROW(a.Tag(ids[1], "has blank"), InputError);
  EXPECT_THROW(a.Tag(ids[1], "beef"), InputError);  // reads as an id
}

TEST(ModelArchive, RefusesAFolderWithoutIndexAndAnSqliteFileThatIsNoArchive) {
  const std::string dir = testing::ScratchDir();
  EXPECT_THROW(ModelArchive::Open(dir + "/none", false), InputError);
  std::filesystem::create_directories(dir + "/other");
  { ModelArchive a = ModelArchive::Open(dir + "/other", true); }
  // Rewrite the schema name as another tool's database would have it.
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open((dir + "/other/index.sqlite").c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "UPDATE meta SET value = 'something.else' WHERE key = 'schema'",
                         nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(db);
  EXPECT_THROW(ModelArchive::Open(dir + "/other", false), InputError);
  std::filesystem::create_directories(dir + "/garbage");
  std::ofstream(dir + "/garbage/index.sqlite") << "not a database at all, just text";
  EXPECT_THROW(ModelArchive::Open(dir + "/garbage", false), InputError);
}

TEST(Registration, KeepsAnImmutableCopyAndFindsTheParentByItsStructure) {
  const std::string dir = testing::ScratchDir();
  const IncrementModel first = testing::RichModel(1);
  const std::string out = dir + "/model.h5";
  testing::WriteTestArtifact(out, first, {});
  RegistrationOptions r;  // the default archive beside the output
  const RegistrationSummary s1 = RegisterModel(out, r);
  EXPECT_EQ(s1.archive, dir + "/aeroid-archive");
  EXPECT_EQ(s1.id, Sha256OfFile(out));
  EXPECT_TRUE(s1.parent.empty());
  EXPECT_EQ(RegisterModel(out, r).termination, "already_archived");
  // Continue from the first version: export its structure, estimate from it.
  ModelArchive a = ModelArchive::Open(s1.archive, false);
  ExportOptions o;
  o.format = "structure";
  o.output = dir + "/start.toml";
  ExportModelVersion(a, a.Get(s1.id), o);
  const IncrementModel second = testing::RichModel(2);
  testing::WriteTestArtifact(out, second, {{o.output, Sha256OfFile(o.output), "structure"}});
  const RegistrationSummary s2 = RegisterModel(out, r);
  EXPECT_NE(s2.id, s1.id);
  EXPECT_EQ(s2.parent, s1.id);
  // The output was overwritten; the first version's copy was not.
  EXPECT_EQ(Sha256OfFile(a.ModelPath(s1.id)), s1.id);
  EXPECT_EQ(a.Get(s2.id).parent, s1.id);
  RegistrationOptions off;
  off.enabled = false;
  EXPECT_EQ(RegisterModel(out, off).termination, "disabled");
}

TEST(Registration, TakesTheEnvelopeFromTheManeuversChannelsAndSkipsAMissingOne) {
  const std::string dir = testing::ScratchDir();
  const IncrementModel model = testing::RichModel(1);
  std::vector<InputRecord> inputs;
  // Two maneuvers with alpha over [-0.05, 0.2] and [0.1, 0.3] (and a NaN,
  // which the envelope ignores), then one that is gone.
  const double lo[2] = {-0.05, 0.1}, hi[2] = {0.2, 0.3};
  for (int k = 0; k < 2; ++k) {
    Maneuver m;
    m.info.id = "m" + std::to_string(k);
    m.info.sample_rate = 10.0;
    m.time = Eigen::VectorXd::LinSpaced(11, 0.0, 1.0);
    m.channels["alpha"] = Eigen::VectorXd::LinSpaced(11, lo[k], hi[k]);
    m.channels["alpha"][3] = std::numeric_limits<double>::quiet_NaN();
    m.channels["airspeed"] = Eigen::VectorXd::Constant(11, 100.0 + k);
    const std::string path = dir + "/" + m.info.id + ".h5";
    WriteManeuverArtifact(path, m, Provenance{"test", {}, {}});
    inputs.push_back({path, Sha256OfFile(path), "maneuver"});
  }
  inputs.push_back({dir + "/gone.h5", Sha256Hex("gone"), "maneuver"});
  const std::string out = dir + "/model.h5";
  testing::WriteTestArtifact(out, model, inputs);
  const ModelVersion v = MakeModelVersion(out, nullptr);
  bool saw_alpha = false;
  for (const EnvelopeRange& r : v.envelope) {
    if (r.variable != "alpha") continue;
    saw_alpha = true;
    EXPECT_EQ(r.source, "maneuvers");
    EXPECT_EQ(r.min, -0.05);
    EXPECT_EQ(r.max, 0.3);
  }
  EXPECT_TRUE(saw_alpha) << "RichModel has alpha terms";
  // A channel no maneuver records comes from the knots or the defaults.
  for (const EnvelopeRange& r : v.envelope)
    if (r.variable != "alpha" && r.variable != "airspeed") EXPECT_NE(r.source, "maneuvers");
}

TEST(Registration, MakesTheSameVersionFromWhatWasWrittenAsFromTheFile) {
  // A stage registers what it has just written without reading it back:
  // every field of the version is the one the file gives (but the time).
  const std::string dir = testing::ScratchDir();
  const IncrementModel model = testing::RichModel(3);
  Maneuver m;
  m.info.id = "m0";
  m.info.sample_rate = 10.0;
  m.time = Eigen::VectorXd::LinSpaced(11, 0.0, 1.0);
  m.channels["alpha"] = Eigen::VectorXd::LinSpaced(11, -0.02, 0.15);
  const std::string maneuver = dir + "/m0.h5";
  WriteManeuverArtifact(maneuver, m, Provenance{"test", {}, {}});
  const int n = model.parameter_count();
  ModelArtifact a;
  a.aircraft_name = "test aircraft";
  a.aircraft_source = "aircraft.toml";
  a.structure_toml = WriteModelStructureToml(model);
  a.parameter_names = model.parameter_names();
  a.parameter_values = Eigen::Map<const Eigen::VectorXd>(model.parameter_values().data(), n);
  a.parameter_free.assign(n, 1);
  a.estimate_names = {a.parameter_names.front(), a.parameter_names.back()};
  a.estimate_values = Eigen::Vector2d(0.1, -0.2);
  a.crlb_white = Eigen::Vector2d(0.01, 0.02);
  a.crlb_colored = 2.0 * a.crlb_white;
  a.covariance_white = a.crlb_white.array().square().matrix().asDiagonal();
  a.covariance_colored = a.crlb_colored.array().square().matrix().asDiagonal();
  a.correlation = Eigen::MatrixXd::Identity(2, 2);
  a.rank = 2;
  a.local_values.resize(0, 0);
  a.summary = "a summary\nof two lines";
  Provenance p{"estimate",
               {{maneuver, Sha256OfFile(maneuver), "maneuver"},
                {dir + "/structure.toml", Sha256Hex("structure"), "structure"}},
               {}};
  p.options.push_back({"taus_s", "", "[0.05, inf]", "s", ""});
  p.options.push_back({"weights", "", "ml", "", ""});
  const std::string out = dir + "/model.h5";
  WriteModelArtifact(out, a, p);
  const ModelVersion from_file = MakeModelVersion(out, nullptr);
  const ModelVersion written = MakeModelVersion(out, a, p, Sha256OfFile(out), nullptr);
  EXPECT_EQ(written.id, from_file.id);
  EXPECT_EQ(written.aircraft, from_file.aircraft);
  EXPECT_EQ(written.structure_name, from_file.structure_name);
  EXPECT_EQ(written.source_path, from_file.source_path);
  EXPECT_EQ(written.tool_version, from_file.tool_version);
  EXPECT_EQ(written.stage, from_file.stage);
  EXPECT_EQ(written.options_sha256, from_file.options_sha256);
  EXPECT_EQ(written.structure_sha256, from_file.structure_sha256);
  EXPECT_EQ(written.parameters, from_file.parameters);
  EXPECT_EQ(written.estimates, from_file.estimates);
  EXPECT_EQ(written.summary, from_file.summary);
  ASSERT_EQ(written.inputs.size(), from_file.inputs.size());
  for (size_t k = 0; k < written.inputs.size(); ++k) {
    EXPECT_EQ(written.inputs[k].role, from_file.inputs[k].role);
    EXPECT_EQ(written.inputs[k].path, from_file.inputs[k].path);
    EXPECT_EQ(written.inputs[k].sha256, from_file.inputs[k].sha256);
  }
  ASSERT_EQ(written.envelope.size(), from_file.envelope.size());
  for (size_t k = 0; k < written.envelope.size(); ++k) {
    EXPECT_EQ(written.envelope[k].variable, from_file.envelope[k].variable);
    EXPECT_EQ(written.envelope[k].min, from_file.envelope[k].min);
    EXPECT_EQ(written.envelope[k].max, from_file.envelope[k].max);
    EXPECT_EQ(written.envelope[k].source, from_file.envelope[k].source);
  }
  // And registered so, the archive holds the file's bytes under that id.
  RegistrationOptions r;
  const WrittenModel w{a, p};
  const RegistrationSummary s = RegisterModel(out, r, &w);
  EXPECT_EQ(s.id, from_file.id);
  EXPECT_EQ(FileBytes(ModelArchive::Open(s.archive, false).ModelPath(s.id)), FileBytes(out));
}

TEST(Registration, GivesTheOptionsTagsOnceAndRefusesATagThatReadsAsAnId) {
  const std::string dir = testing::ScratchDir();
  const std::string out = testing::WriteTestArtifact(dir + "/model.h5", testing::RichModel(1), {});
  RegistrationOptions r;
  r.tags = {"nightly", "flight-release-1"};
  std::string error;
  ASSERT_TRUE(r.IsValid(&error)) << error;
  const RegistrationSummary s = RegisterModel(out, r);
  EXPECT_NE(s.BriefReport().find("tagged nightly flight-release-1"), std::string::npos)
      << s.BriefReport();
  EXPECT_EQ(RegisterModel(out, r).termination, "already_archived");  // tags kept, not doubled
  ModelArchive a = ModelArchive::Open(s.archive, false);
  std::vector<std::string> tags = a.Get(s.id).tags;
  std::sort(tags.begin(), tags.end());
  EXPECT_EQ(tags, (std::vector<std::string>{"flight-release-1", "nightly"}));
  EXPECT_EQ(a.Get("flight-release-1").id, s.id);
  for (const std::string bad : {"", "two words", "3fa9c1"}) {
    r.tags = {bad};
    EXPECT_FALSE(r.IsValid(&error)) << bad;
    EXPECT_NE(error.find("tags: tag '" + bad + "'"), std::string::npos) << error;
  }
}

TEST(VersionDiff, GivesEachChangeOverTheCombinedBoundOfBothVersions) {
  const std::string dir = testing::ScratchDir();
  const IncrementModel m = testing::RichModel(1);
  IncrementModel n = m;
  std::vector<double> values = m.parameter_values();
  values[0] += 0.5;  // bounds 0.2 |v| + 2e-4 (coloured = twice the white)
  n.SetParameterValues(values);
  const std::string pa = testing::WriteTestArtifact(dir + "/a.h5", m, {});
  const std::string pb = testing::WriteTestArtifact(dir + "/b.h5", n, {});
  const VersionDiff d = DiffVersions({}, pa, {}, pb);
  ASSERT_EQ(d.parameters.size(), static_cast<size_t>(m.parameter_count()));
  const double ba = 0.2 * std::abs(m.parameter_values()[0]) + 2e-4;
  const double bb = 0.2 * std::abs(values[0]) + 2e-4;
  EXPECT_NEAR(d.parameters[0].change, 0.5, 1e-15);
  EXPECT_NEAR(d.parameters[0].combined_bound, std::sqrt(ba * ba + bb * bb), 1e-15);
  EXPECT_NEAR(d.parameters[0].ratio, 0.5 / std::sqrt(ba * ba + bb * bb), 1e-12);
  EXPECT_EQ(d.parameters[1].change, 0.0);
  EXPECT_EQ(d.compared, m.parameter_count());
  EXPECT_EQ(d.within_one, m.parameter_count() - (d.parameters[0].ratio > 1.0 ? 1 : 0));
}

}  // namespace
}  // namespace aeroid

namespace aeroid {
namespace {

TEST(ValidationMetrics, AttachesTheIdentifiedModelsPooledFiguresToItsVersion) {
  const std::string dir = testing::ScratchDir();
  const std::string model =
      testing::WriteTestArtifact(dir + "/model.h5", testing::RichModel(4), {});
  RegistrationOptions r;
  const std::string id = RegisterModel(model, r).id;
  // The layout aeroid-validate writes (schemas/validation.md), reduced to
  // what the archive reads: groups "all" held out and training, one channel.
  const std::string validation = dir + "/validation.h5";
  {
    ArtifactWriter w(validation, "aeroid.validation", 1,
                     Provenance{"validate", {{model, Sha256OfFile(model), "model"}}, {}});
    w.WriteStrings("/channels/names", {"alpha"});
    w.WriteStrings("/channels/units", {"rad"});
    w.WriteStrings("/groups/kind", {"all", "all", "type"});
    w.WriteIntVector("/groups/held_out", {1, 0, 1}, "1");
    w.WriteVector("/groups/model_1/alpha/rms", Eigen::Vector3d(0.002, 0.001, 0.5), "rad");
    w.WriteVector("/groups/model_1/alpha/theil", Eigen::Vector3d(0.05, 0.04, 0.9), "1");
    w.Commit();
  }
  const ValidationMetrics m = ReadValidationMetrics(validation);
  EXPECT_EQ(m.model_sha256, id);
  ModelArchive a = ModelArchive::Open(DefaultArchiveFor(model), false);
  a.SetMetrics(id, m.metrics, m.validation_sha256);
  const ModelVersion v = a.Get(id);
  ASSERT_EQ(v.metrics.size(), 4u);  // the "type" group is not pooled over all
  EXPECT_EQ(v.metrics[0].name, "held_out.alpha.rms");
  EXPECT_EQ(v.metrics[0].value, 0.002);
  EXPECT_EQ(v.metrics[3].name, "training.alpha.theil");
  EXPECT_EQ(v.metrics[3].value, 0.04);
  EXPECT_EQ(v.metrics_source, Sha256OfFile(validation));
  // A validation of a model that names none is refused.
  const std::string orphan = dir + "/orphan.h5";
  {
    ArtifactWriter w(orphan, "aeroid.validation", 1, Provenance{"validate", {}, {}});
    w.Commit();
  }
  EXPECT_THROW(ReadValidationMetrics(orphan), InputError);
}

}  // namespace
}  // namespace aeroid

namespace aeroid {
namespace {

TEST(Registration, AStageWhoseArchiveCannotBeMadeSaysSoAndReportsFailure) {
  const std::string dir = testing::ScratchDir();
  const std::string model =
      testing::WriteTestArtifact(dir + "/model.h5", testing::RichModel(6), {});
  std::ofstream(dir + "/a_file") << "x";
  RegistrationOptions r;
  r.archive = dir + "/a_file/archive";  // below a file: cannot be a folder
  std::ostringstream out, err;
  EXPECT_FALSE(RegisterStageOutput(model, r, out, err));
  EXPECT_NE(err.str().find("the model was written but not archived"), std::string::npos);
  EXPECT_NE(err.str().find("a_file/archive"), std::string::npos);
  r.archive.clear();
  EXPECT_TRUE(RegisterStageOutput(model, r, out, err));
  EXPECT_NE(out.str().find("registered"), std::string::npos);
}

}  // namespace
}  // namespace aeroid

namespace aeroid {
namespace {

TEST(ModelArchive, ListsWhileAnotherProcessHoldsTheWriteLock) {
  const std::string dir = testing::ScratchDir() + "/archive";
  {
    ModelArchive a = ModelArchive::Open(dir, true);
    a.Register(FakeVersion("one", "x"), "one");
  }
  sqlite3* writer = nullptr;
  ASSERT_EQ(sqlite3_open((dir + "/index.sqlite").c_str(), &writer), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(writer, "BEGIN IMMEDIATE", nullptr, nullptr, nullptr), SQLITE_OK);
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(ModelArchive::Open(dir, false).List().size(), 1u);  // reading takes no write lock
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
  sqlite3_exec(writer, "ROLLBACK", nullptr, nullptr, nullptr);
  sqlite3_close(writer);
}

}  // namespace
}  // namespace aeroid
