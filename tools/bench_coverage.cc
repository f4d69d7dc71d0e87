// Coverage benchmark: do the error bounds hold? Runs N seeds of the README
// demo's archive (workflows/simulate/f16_demo.toml) through the demo's own
// stages and configs (ingest, kinematic, structure, estimate; the defaults a
// user runs) and grades every estimate against the archive's truth: per
// parameter, the share of seeds whose +-2-bound interval holds the truth and
// the mean |error| / bound, for the white-noise bound and, where the model
// artifact has one, the coloured-residual bound; pooled over all.
//   bench_coverage --seeds 20                 # the demo, its light turbulence
//   bench_coverage --seeds 20 --calm          # the same in calm air
//   bench_coverage --seeds 5 --set estimate.prediction=\"heun\"
// In turbulence (the first calibration's air-data delays flagged late) each
// seed is calibrated twice, as workflows/demo.toml does: kinematic, structure,
// estimate, kinematic again with the first model's delays held
// (delays_from_model), structure and estimate again; --single-pass grades
// the first pass.
// Work files go to --work (default /tmp/aeroid-coverage); each seed's
// folder is removed after grading unless --keep.
#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "core/progress.h"
#include "io/options_toml.h"
#include "model/aircraft_config.h"
#include "estimation/calibration.h"
#include "stages/estimate.h"
#include "stages/ingest.h"
#include "stages/kinematic.h"
#include "stages/simulate.h"
#include "stages/structure.h"
#include "stages/truth_grading.h"

namespace fs = std::filesystem;
using namespace aeroid;

namespace {

struct Grade {
  int runs = 0, covered_white = 0, covered_colored = 0, colored_runs = 0;
  double sum_ratio_white = 0.0, sum_ratio_colored = 0.0;
  // Signed error / coloured bound: its mean says bias, its spread whether
  // the bound is too small (1 when the bound is right and unbiased).
  double sum_signed = 0.0, sum_signed_sq = 0.0;
  // Runs the stage itself flagged as biased (its bound does not hold), and
  // how many of them the coloured 2-bound interval covered.
  int flagged = 0, flagged_covered = 0;
  void Add(double error, double white, double colored, bool is_flagged) {
    if (is_flagged) {
      ++flagged;
      flagged_covered += colored > 0.0 && std::abs(error) <= 2.0 * colored;
    }
    ++runs;
    if (std::abs(error) <= 2.0 * white) ++covered_white;
    sum_ratio_white += std::abs(error) / white;
    if (colored > 0.0 && std::isfinite(colored)) {
      ++colored_runs;
      if (std::abs(error) <= 2.0 * colored) ++covered_colored;
      sum_ratio_colored += std::abs(error) / colored;
      sum_signed += error / colored;
      sum_signed_sq += (error / colored) * (error / colored);
    }
  }
};

// "section.key=value" applied to a parsed config (value in TOML syntax).
void ApplySet(toml::table* t, const std::string& set) {
  const auto eq = set.find('='), dot = set.find('.');
  if (eq == std::string::npos || dot == std::string::npos || dot > eq)
    throw InputError("--set " + set, "not section.key=value", "e.g. estimate.prediction=\"rk4\"");
  const std::string section = set.substr(0, dot), key = set.substr(dot + 1, eq - dot - 1);
  toml::table v = ParseTomlString("v = " + set.substr(eq + 1), "--set " + set);
  toml::table* s = (*t)[section].as_table();
  if (!s) {
    t->insert(section, toml::table{});
    s = (*t)[section].as_table();
  }
  s->insert_or_assign(key, *v.get("v"));
}

template <typename Options>
Options ReadSection(const std::string& path, const std::string& section,
                    const std::vector<std::string>& sets, std::string* aircraft) {
  toml::table t = ParseTomlFile(path);
  for (const std::string& s : sets)
    if (s.rfind(section + ".", 0) == 0) ApplySet(&t, s);
  Options o;
  ReadOptionsToml(*t[section].as_table(), path + " [" + section + "]", &o);
  if (aircraft && t.get("aircraft")) *aircraft = *t["aircraft"].value<std::string>();
  return o;
}

void Print(const char* title, const std::map<std::string, Grade>& grades) {
  std::printf("\n%s\n%-26s %5s %14s %14s %12s %12s %11s %11s\n", title, "parameter", "runs",
              "white 2-bound", "colour 2-bound", "|err|/white", "|err|/colour", "mean e/col",
              "rms e/col");
  Grade pooled;
  for (const auto& [name, g] : grades) {
    std::printf("%-26s %5d %13.0f%% %13s %12.2f %12s %11s %11s\n", name.c_str(), g.runs,
                100.0 * g.covered_white / g.runs,
                g.colored_runs ? fmt::format("{:.0f}%", 100.0 * g.covered_colored / g.colored_runs)
                                     .c_str()
                               : "-",
                g.sum_ratio_white / g.runs,
                g.colored_runs ? fmt::format("{:.2f}", g.sum_ratio_colored / g.colored_runs).c_str()
                               : "-",
                g.colored_runs ? fmt::format("{:+.2f}", g.sum_signed / g.colored_runs).c_str() : "-",
                g.colored_runs
                    ? fmt::format("{:.2f}", std::sqrt(g.sum_signed_sq / g.colored_runs)).c_str()
                    : "-");
    pooled.runs += g.runs;
    pooled.covered_white += g.covered_white;
    pooled.covered_colored += g.covered_colored;
    pooled.colored_runs += g.colored_runs;
    pooled.sum_ratio_white += g.sum_ratio_white;
    pooled.sum_ratio_colored += g.sum_ratio_colored;
    pooled.sum_signed_sq += g.sum_signed_sq;
    pooled.flagged += g.flagged;
    pooled.flagged_covered += g.flagged_covered;
  }
  if (pooled.runs == 0) return;
  std::printf("%-26s %5d %13.1f%% %13s %12.2f %12s %11s %11s\n", "POOLED", pooled.runs,
              100.0 * pooled.covered_white / pooled.runs,
              pooled.colored_runs
                  ? fmt::format("{:.1f}%", 100.0 * pooled.covered_colored / pooled.colored_runs)
                        .c_str()
                  : "-",
              pooled.sum_ratio_white / pooled.runs,
              pooled.colored_runs
                  ? fmt::format("{:.2f}", pooled.sum_ratio_colored / pooled.colored_runs).c_str()
                  : "-",
              "", pooled.colored_runs
                      ? fmt::format("{:.2f}", std::sqrt(pooled.sum_signed_sq / pooled.colored_runs))
                            .c_str()
                      : "-");
  if (pooled.flagged > 0) {
    std::string which;
    for (const auto& [name, g] : grades)
      if (g.flagged) which += fmt::format("{}{} {}", which.empty() ? "" : ", ", name, g.flagged);
    const int rest = pooled.colored_runs - pooled.flagged;
    std::printf("flagged by the stage as biased (their bounds do not hold): %d runs (%s), %d of "
                "them covered; pooled without them: %.1f%% of %d\n",
                pooled.flagged, which.c_str(), pooled.flagged_covered,
                rest > 0 ? 100.0 * (pooled.covered_colored - pooled.flagged_covered) / rest : 0.0,
                rest);
  }
}

}  // namespace

int main(int argc, char** argv) {
  int seeds = 20, first_seed = 1, threads = 0;
  bool calm = false, keep = false, single_pass = false;
  std::string work = "/tmp/aeroid-coverage";
  const std::string src = AEROID_SOURCE_DIR;
  std::string simulate_config = src + "/workflows/simulate/f16_demo.toml";
  std::string kinematic_config = src + "/workflows/kinematic/f16_demo.toml";
  std::string structure_config = src + "/workflows/structure/f16_demo.toml";
  std::string estimate_config = src + "/workflows/estimate/f16_demo.toml";
  std::vector<std::string> sets;
  CLI::App app{"coverage of the estimates' error bounds over seeds of the demo archive"};
  app.add_option("--seeds", seeds, "number of seeds");
  app.add_option("--first-seed", first_seed, "first seed");
  app.add_flag("--calm", calm, "turbulence off");
  app.add_option("--work", work, "work folder");
  app.add_flag("--keep", keep, "keep each seed's folder");
  app.add_flag("--single-pass", single_pass,
               "no second calibration with the first model's air-data delays in turbulence");
  app.add_option("-j,--threads", threads, "worker threads, 0 = all cores");
  app.add_option("--set", sets, "override a config value: section.key=value (TOML value)");
  app.add_option("--simulate", simulate_config, "simulate config");
  std::string csv_path;
  app.add_option("--csv", csv_path, "write every graded estimate (seed, stage, name, value, truth, bounds) here");
  CLI11_PARSE(app, argc, argv);
  SetProgressSink({});
  fs::current_path(src);  // the workflow configs name their files from the checkout

  std::map<std::string, Grade> estimate_grades, calibration_grades;
  std::ofstream csv;
  if (!csv_path.empty()) {
    csv.open(csv_path);
    csv << "seed,stage,name,value,truth,bound_white,bound_colored,flagged\n";
  }
  const auto write_csv = [&](int seed, const char* stage, const GradedEstimate& g) {
    if (csv.is_open())
      csv << fmt::format("{},{},{},{:.10g},{:.10g},{:.6g},{:.6g},{}\n", seed, stage, g.name,
                         g.value, g.truth, g.bound_white, g.bound_colored, g.flagged ? 1 : 0);
  };
  for (int seed = first_seed; seed < first_seed + seeds; ++seed) {
    const fs::path dir = fs::path(work) / fmt::format("seed_{:03d}", seed);
    fs::remove_all(dir);
    fs::create_directories(dir);
    try {
      // The demo's simulate config with this seed (and calm air if asked).
      toml::table sim = ParseTomlFile(simulate_config);
      const fs::path sim_dir = fs::absolute(simulate_config).parent_path();
      for (const char* k : {"aircraft", "increment"})
        if (auto p = sim["truth"][k].value<std::string>())
          sim["truth"].as_table()->insert_or_assign(k, (sim_dir / *p).lexically_normal().string());
      if (calm) sim["turbulence"].as_table()->insert_or_assign("enabled", false);
      for (const std::string& s : sets)
        if (s.rfind("simulate.", 0) == 0) ApplySet(&sim, s.substr(9));
      const fs::path sim_path = dir / "simulate.toml";
      std::ofstream(sim_path) << sim;
      SimulateOptions so;
      so.config = sim_path.string();
      so.output = (dir / "archive").string();
      so.seed = seed;
      so.num_threads = threads;
      RunSimulate(so);

      IngestOptions io;
      io.inputs = {(dir / "archive" / "raw").string()};
      io.channel_map = (dir / "archive" / "channel_map.toml").string();
      io.manifest = (dir / "archive" / "manifest.csv").string();
      io.output = (dir / "maneuvers").string();
      io.num_threads = threads;
      RunIngest(io);
      std::vector<std::string> all, first15;
      for (const auto& e : fs::directory_iterator(dir / "maneuvers"))
        if (e.path().extension() == ".h5") all.push_back(e.path().string());
      std::sort(all.begin(), all.end());
      for (size_t i = 0; i < all.size() && i < 15; ++i) first15.push_back(all[i]);

      KinematicOptions ko = ReadSection<KinematicOptions>(kinematic_config, "kinematic", sets, nullptr);
      ko.inputs = all;
      ko.output = (dir / "calibration.h5").string();
      ko.num_threads = threads;
      const KinematicSummary first = RunKinematic(ko);
      // A turbulent calibration has its air-data delays late (flagged): the
      // first pass writes calibration_first.h5 and model_first.h5, and the
      // kinematic stage runs again with the first model's delays held
      // (delays_from_model), then the structure and the estimate again, as
      // workflows/demo.toml does (recalibrate).
      const bool recalibrate =
          !single_pass && !AirDataDelaysTrusted(first.calibration);
      std::string calibration_final = ko.output;
      if (recalibrate) {
        fs::rename(ko.output, dir / "calibration_first.h5");
        ko.output = (dir / "calibration_first.h5").string();
      }

      std::string aircraft_path;
      StructureOptions st =
          ReadSection<StructureOptions>(structure_config, "structure", sets, &aircraft_path);
      const Aircraft aircraft = LoadAircraftConfig(aircraft_path);
      st.maneuvers = first15;
      st.calibration = ko.output;
      st.output = (dir / (recalibrate ? "structure_first.h5" : "structure.h5")).string();
      st.num_threads = threads;
      RunStructure(st, aircraft);

      EstimateOptions eo = ReadSection<EstimateOptions>(estimate_config, "estimate", sets, nullptr);
      eo.maneuvers = first15;
      eo.calibration = ko.output;
      eo.structure_selection = st.output;
      eo.output = (dir / (recalibrate ? "model_first.h5" : "model.h5")).string();
      eo.num_threads = threads;
      EstimateSummary es = RunEstimate(eo, aircraft);
      if (recalibrate) {
        RunKinematic(SecondCalibrationOptions(ko, ko.output, eo.output, calibration_final));
        st = SecondStructureOptions(st, eo.output, calibration_final,
                                    (dir / "structure.h5").string());
        RunStructure(st, aircraft);
        eo.calibration = ko.output = calibration_final;
        eo.structure_selection = st.output;
        eo.output = (dir / "model.h5").string();
        es = RunEstimate(eo, aircraft);
      }

      // Grade.
      const std::string truth_dir = (dir / "archive" / "truth").string();
      int within3 = 0;
      const std::vector<GradedEstimate> graded = GradeModelAgainstTruth(eo.output, truth_dir, eo.calibration);
      for (const GradedEstimate& g : graded) {
        estimate_grades[g.name].Add(g.value - g.truth, g.bound_white, g.bound_colored, g.flagged);
        write_csv(seed, "estimate", g);
        within3 += g.off_by() <= 3.0;
      }
      for (const GradedEstimate& g : GradeCalibrationAgainstTruth(ko.output, truth_dir)) {
        calibration_grades[g.name].Add(g.value - g.truth, g.bound_white, g.bound_colored,
                                       g.flagged);
        write_csv(seed, "kinematic", g);
      }
      const int n_graded = static_cast<int>(graded.size());
      double k_e = NAN;
      for (const GradedEstimate& g : graded)
        if (g.name == "K_e") k_e = g.value;
      std::printf("seed %d: %sestimate %s, %d of %d estimates within 3 bounds, K_e %.4f\n", seed,
                  recalibrate ? "recalibrated with the first model's delays, " : "",
                  es.converged ? "converged" : "NOT converged", within3, n_graded, k_e);
      if (!es.converged) std::printf("  (%s)\n", es.schedule_message.c_str());
      std::fflush(stdout);
      if (csv.is_open()) csv.flush();
    } catch (const std::exception& e) {
      std::printf("seed %d: failed: %s\n", seed, e.what());
    }
    if (!keep) fs::remove_all(dir);
  }
  Print("estimate stage (increment knots and K_e)", estimate_grades);
  Print("kinematic stage (instrument parameters)", calibration_grades);
  return 0;
}
