// The exported DAVE-ML read back by aeroid's own DAVE-ML reader: its
// staticShots pass (what `aeroid model check` runs) and it gives the model
// artifact's coefficients to 1e-12 at 10,000 points of the flown envelope;
// the total model (the F-16 baseline plus the increment) likewise against
// the aircraft's own bound models.
#include <cmath>
#include <filesystem>
#include <iostream>
#include <random>

#include <gtest/gtest.h>

#include "archive/archive_test_model.h"
#include "archive/daveml_total.h"
#include "archive/model_archive.h"
#include "archive/model_export.h"
#include "archive/model_version.h"
#include "archive/registration.h"
#include "core/error.h"
#include "core/sha256.h"
#include "estimation/increment_binding.h"
#include "estimation/model_artifact.h"
#include "model/aircraft_config.h"
#include "model/daveml_checkcases.h"
#include "model/daveml_coefficient_model.h"
#include "model/daveml_model.h"
#include "model/model_structure.h"
#include "support/test_support.h"

namespace aeroid {
namespace {

struct Archived {
  std::string dir;
  ModelVersion version;
  IncrementModel model;
};

Archived ArchiveRichModel(const std::string& aircraft_config = "") {
  const std::string dir = testing::ScratchDir();
  Archived a{dir + "/archive", {}, testing::RichModel(5)};
  std::vector<InputRecord> inputs;
  if (!aircraft_config.empty())
    inputs.push_back({aircraft_config, Sha256OfFile(aircraft_config), "aircraft"});
  const std::string path =
      testing::WriteTestArtifact(dir + "/model.h5", a.model, inputs, aircraft_config);
  RegistrationOptions r;
  r.archive = a.dir;
  const std::string id = RegisterModel(path, r).id;
  a.version = ModelArchive::Open(a.dir, false).Get(id.substr(0, 8));
  return a;
}

TEST(DaveMlExport, IncrementPassesItsOwnStaticShotsAndMatchesTheArtifactAt10000Points) {
  const Archived a = ArchiveRichModel();
  ExportOptions o;
  o.output = std::filesystem::path(a.dir).parent_path() / "f16.dml";
  const ExportSummary s = ExportModelVersion(ModelArchive::Open(a.dir, false), a.version, o);
  EXPECT_EQ(s.termination, "increment_only");  // no aircraft config recorded
  const std::string file = std::filesystem::path(a.dir).parent_path() / "f16_increment.dml";
  const DaveMlModel dml = LoadDaveMl(file);
  const StaticShotReport report = CheckStaticShots(dml);
  EXPECT_TRUE(report.ok()) << report.FullReport();
  EXPECT_EQ(report.cases_passed, 8);

  // The reference: the model artifact itself, read back from the archive.
  const ModelArtifact artifact =
      ReadModelArtifact(ModelArchive::Open(a.dir, false).ModelPath(a.version.id));
  const IncrementModel model = LoadModelStructureString(artifact.structure_toml, "artifact");
  const std::vector<double> values(
      artifact.parameter_values.data(),
      artifact.parameter_values.data() + artifact.parameter_values.size());
  const std::vector<IncrementVariable> vars = IncrementInputVariables(model);
  ASSERT_EQ(dml.num_inputs(), static_cast<int>(vars.size()));
  const char* outputs[6] = {
      "aeroBodyForceCoefficientIncrement_X",      "aeroBodyForceCoefficientIncrement_Y",
      "aeroBodyForceCoefficientIncrement_Z",      "aeroBodyMomentCoefficientIncrement_Roll",
      "aeroBodyMomentCoefficientIncrement_Pitch", "aeroBodyMomentCoefficientIncrement_Yaw"};
  std::mt19937_64 rng(2026);
  double worst = 0.0, largest = 0.0;
  for (int k = 0; k < 10000; ++k) {
    const std::vector<double> x = EnvelopePoint(a.version, vars, &rng);
    std::vector<double> in(dml.num_inputs()), out(dml.num_outputs());
    for (size_t i = 0; i < vars.size(); ++i) {
      const int j = dml.InputIndex(VariableInfo(vars[i]).name);
      ASSERT_GE(j, 0);
      in[j] = x[i];
    }
    dml.Evaluate(in.data(), out.data());
    const std::array<double, 6> want = EvaluateIncrementBody(model, values, vars, x);
    for (int r = 0; r < 6; ++r) {
      worst = std::max(worst, std::abs(out[dml.OutputIndex(outputs[r])] - want[r]));
      largest = std::max(largest, std::abs(want[r]));
    }
  }
  std::cout << "worst |difference| " << worst << " over coefficients up to " << largest << "\n";
  EXPECT_LE(worst, 1e-12);
  EXPECT_GT(largest, 1e-2);  // the coefficients are not all zero
}

// Exports the total of the rich increment on `config`, checks its staticShots and
// compares it with the aircraft's own bound models at 10,000 points.
void CheckTotalModel(const std::string& config) {
  const Archived a = ArchiveRichModel(config);
  const ModelArchive archive = ModelArchive::Open(a.dir, false);
  ExportOptions o;
  o.output = std::filesystem::path(a.dir).parent_path() / "total.dml";
  const ExportSummary s = ExportModelVersion(archive, a.version, o);
  ASSERT_EQ(s.termination, "completed") << s.message;
  const DaveMlModel total = LoadDaveMl(o.output);
  const StaticShotReport report = CheckStaticShots(total);
  EXPECT_TRUE(report.ok()) << report.FullReport();

  // Independent reference: the aircraft as the stages fly it, its baseline
  // bound model plus the increment bound by WithIncrement.
  const Aircraft f16 = LoadAircraftConfig(config);  // or another aircraft
  const Aircraft with = WithIncrement(f16, a.model, a.model.parameter_values());
  const CoefficientModel& base = *f16.baseline.model;
  const CoefficientModel& inc = *with.increment.model;
  const std::vector<std::string> inc_names = inc.input_names();
  const DaveMlModel& base_dml = static_cast<const DaveMlCoefficientModel&>(base).daveml();
  std::vector<std::string> names;  // the baseline's output names, now the total's
  for (int r = 0; r < 6; ++r) names.push_back(base_dml.output(f16.baseline.outputs[r]).name);
  const bool stability = f16.baseline_axes == CoefficientAxes::kStability;
  std::mt19937_64 rng(99);
  double worst = 0.0, largest = 0.0;
  for (int k = 0; k < 10000; ++k) {
    // Flight variables and controls (SI) in the envelope.
    std::map<std::string, double> v;
    std::vector<IncrementVariable> vars = IncrementInputVariables(a.model);
    const std::vector<double> x = EnvelopePoint(a.version, vars, &rng);
    for (size_t i = 0; i < vars.size(); ++i) v[std::string(VariableInfo(vars[i]).name)] = x[i];
    std::vector<double> bin(base.num_inputs()), bout(base.num_outputs());
    std::vector<double> tin(total.num_inputs(), 0.0), tout(total.num_outputs());
    for (int j = 0; j < base.num_inputs(); ++j) {
      const InputSource& src = f16.baseline.sources[j];
      const std::string var =
          src.kind == InputSource::Kind::kFlightVariable
              ? std::string(FlightVariableName(static_cast<FlightVariable>(src.index)))
          : src.kind == InputSource::Kind::kAircraftInput ? f16.inputs[src.index]
                                                          : "";
      const double value = var.empty() ? 0.0 : (v.count(var) ? v[var] : 0.01 * (j + 1));
      if (!var.empty()) v[var] = value;
      bin[j] =
          src.kind == InputSource::Kind::kConstant ? src.offset : src.scale * value + src.offset;
      const int t = total.InputIndex(base_dml.input(j).var_id);
      ASSERT_GE(t, 0);
      tin[t] = bin[j];
    }
    for (size_t i = 0; i < vars.size(); ++i) {
      const int t = total.InputIndex("aeroid_" + std::string(VariableInfo(vars[i]).name));
      if (t >= 0) tin[t] = x[i];
    }
    std::vector<double> iin(inc.num_inputs()), iout(6);
    for (int i = 0; i < inc.num_inputs(); ++i) iin[i] = v.at(inc_names[i]);
    base.Evaluate(bin.data(), bout.data());
    inc.Evaluate(iin.data(), iout.data());
    total.Evaluate(tin.data(), tout.data());
    // The increment is in body axes (CX CY CZ Cl Cm Cn); a stability-axis
    // baseline (CD CY CL Cl_s Cm Cn_s) gets it rotated by alpha.
    const double ca = std::cos(v.at("alpha")), sa = std::sin(v.at("alpha"));
    if (stability)
      iout = {-iout[0] * ca - iout[2] * sa, iout[1], iout[0] * sa - iout[2] * ca,
              iout[3] * ca + iout[5] * sa,  iout[4], -iout[3] * sa + iout[5] * ca};
    for (int r = 0; r < 6; ++r) {
      const double want = bout[f16.baseline.outputs[r]] + iout[r];
      worst = std::max(worst, std::abs(tout[total.OutputIndex(names[r])] - want));
      largest = std::max(largest, std::abs(iout[r]));  // the increment's share
    }
  }
  std::cout << "worst |difference| " << worst << " over coefficients up to " << largest << "\n";
  EXPECT_LE(worst, 1e-12);
  EXPECT_GT(largest, 1e-2);  // the coefficients are not all zero
}

TEST(DaveMlExport, TotalModelIsTheF16BaselinePlusTheIncrementAt10000Points) {
  AEROID_REQUIRE_SHARED_FILE(aero, "data/daveml/F16_aero.dml");
  CheckTotalModel(testing::SourcePath("workflows/aircraft/f16.toml"));
}

TEST(DaveMlExport, TotalModelOfAStabilityAxisBaselineGetsTheIncrementInItsAxes) {
  CheckTotalModel(testing::SourcePath("workflows/aircraft/twinjet.toml"));  // CD CY CL ...
}

TEST(DaveMlExport, RefusesAnAircraftConfigOtherThanTheOneEstimatedWith) {
  AEROID_REQUIRE_SHARED_FILE(aero, "data/daveml/F16_aero.dml");
  const Archived a = ArchiveRichModel(testing::SourcePath("workflows/aircraft/f16.toml"));
  ExportOptions o;
  o.output = std::filesystem::path(a.dir).parent_path() / "other.dml";
  o.aircraft = testing::SourcePath("workflows/aircraft/twinjet.toml");
  EXPECT_THROW(ExportModelVersion(ModelArchive::Open(a.dir, false), a.version, o), InputError);
}

}  // namespace
}  // namespace aeroid

namespace aeroid {
namespace {

std::string Read(const std::string& path) { return testing::ReadFileOrEmpty(path); }

TEST(ModelExport, WritesTheSameBytesEachTimeAndRefusesBadOptions) {
  const std::string dir = testing::ScratchDir();
  const std::string artifact =
      testing::WriteTestArtifact(dir + "/model.h5", testing::RichModel(8), {});
  RegistrationOptions r;
  const std::string id = RegisterModel(artifact, r).id;
  const ModelArchive archive = ModelArchive::Open(DefaultArchiveFor(artifact), false);
  ExportOptions o;
  o.output = dir + "/a.dml";
  ExportModelVersion(archive, archive.Get(id), o);
  const std::string first = Read(dir + "/a_increment.dml");
  ExportModelVersion(archive, archive.Get(id), o);
  EXPECT_EQ(Read(dir + "/a_increment.dml"), first);
  EXPECT_NE(first.find(id), std::string::npos);  // provenance in the header
  o.format = "fortran";
  EXPECT_THROW(ExportModelVersion(archive, archive.Get(id), o), InputError);
  o.format = "c";
  o.check_points = 0;
  EXPECT_THROW(ExportModelVersion(archive, archive.Get(id), o), InputError);
}

TEST(ModelExport, RefusesAModelWithANonFiniteValue) {
  const std::string dir = testing::ScratchDir();
  IncrementModel m = testing::RichModel(9);
  std::vector<double> values = m.parameter_values();
  values[2] = std::numeric_limits<double>::quiet_NaN();
  m.SetParameterValues(values);
  const std::string artifact = testing::WriteTestArtifact(dir + "/model.h5", m, {});
  EXPECT_THROW(LoadIncrement(artifact), InputError);
}

}  // namespace
}  // namespace aeroid
