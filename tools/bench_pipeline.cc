// End-to-end benchmark (issue 17): simulates an archive of N maneuvers with
// `aeroid simulate` (workflows/simulate/f16_demo.toml: turbulence and
// instrument errors as shipped) and runs it through the five stages (and, with
// the workflow's recalibrate, the second calibration, structure and estimate) with the
// demo workflow's stage tables (workflows/demo.toml) and the general subsonic
// model structure (workflows/structures/subsonic_general.toml with the
// aircraft's own [reference] geometry written in, as the preset asks). The
// kinematic stage calibrates on all maneuvers; structure and estimate use the
// odd-numbered half; validation runs on all (the even half held out).
// Each stage runs in a child process of its own (as the stage executables
// do), so its wall time, CPU time (getrusage of the child) and peak resident
// memory are its own. Prints a table per stage, the total, the peak memory and
// hours of flight data per hour of compute, and grades the calibration and
// the model against the archive's truth (the preset's knots at the truth
// increment's value there, stages/truth_at_knot.h); exit 1 if a stage failed.
//   bench_pipeline --maneuvers 100
//   bench_pipeline --maneuvers 1000 --work /tmp/aeroid-bench-pipeline --keep
//   bench_pipeline --maneuvers 30 --set structure.time_budget_s=60
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <toml++/toml.h>

#include "core/progress.h"
#include "io/options_toml.h"
#include "model/aircraft_config.h"
#include "stages/estimate.h"
#include "stages/ingest.h"
#include "stages/kinematic.h"
#include "stages/simulate.h"
#include "stages/structure.h"
#include "stages/truth_grading.h"
#include "stages/validate.h"

namespace fs = std::filesystem;
using namespace aeroid;

namespace {

struct StageRun {
  std::string name, note;
  double wall_s = 0.0, user_s = 0.0, sys_s = 0.0;
  long max_rss_kib = 0;
  bool ok = false;
};

double Seconds(const timeval& t) { return t.tv_sec + 1e-6 * t.tv_usec; }

// Runs `body` in a child process with stdout and stderr going to `log`; its
// return value (one line) comes back through a pipe as the run's note.
StageRun RunInChild(const std::string& name, const std::string& log,
                    const std::function<std::string()>& body) {
  StageRun r;
  r.name = name;
  int fd[2];
  if (pipe(fd) != 0) throw std::runtime_error("pipe failed");
  std::fflush(stdout);
  std::fflush(stderr);
  const auto t0 = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    close(fd[0]);
    if (std::FILE* f = std::freopen(log.c_str(), "w", stdout)) dup2(fileno(f), 2);
    int code = 0;
    std::string note;
    try {
      note = body();
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s failed: %s\n", name.c_str(), e.what());
      note = std::string("FAILED: ") + e.what();
      code = 1;
    }
    note = note.substr(0, note.find('\n'));
    std::fflush(stdout);
    std::fflush(stderr);
    if (write(fd[1], note.data(), note.size()) < 0) code = 1;
    close(fd[1]);
    _exit(code);
  }
  close(fd[1]);
  char buf[4096];
  ssize_t got;
  while ((got = read(fd[0], buf, sizeof buf)) > 0) r.note.append(buf, static_cast<size_t>(got));
  close(fd[0]);
  int status = 0;
  rusage ru{};
  wait4(pid, &status, 0, &ru);
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  r.user_s = Seconds(ru.ru_utime);
  r.sys_s = Seconds(ru.ru_stime);
  r.max_rss_kib = ru.ru_maxrss;
  r.ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (!WIFEXITED(status)) r.note = fmt::format("killed by signal {}", WTERMSIG(status));
  return r;
}

// "section.key=value" applied to a parsed config (value in TOML syntax).
void ApplySet(toml::table* t, const std::string& set) {
  const auto eq = set.find('='), dot = set.find('.');
  if (eq == std::string::npos || dot == std::string::npos || dot > eq)
    throw InputError("--set " + set, "not section.key=value", "e.g. structure.time_budget_s=60");
  const std::string section = set.substr(0, dot), key = set.substr(dot + 1, eq - dot - 1);
  toml::table v = ParseTomlString("v = " + set.substr(eq + 1), "--set " + set);
  if (!(*t)[section].as_table()) t->insert_or_assign(section, toml::table{});
  (*t)[section].as_table()->insert_or_assign(key, *v.get("v"));
}

// A stage table of the workflow read over `o` (the fields the bench sets:
// maneuvers, artifacts), without the workflow's own key maneuver_ids (the
// bench chooses the maneuvers itself).
template <typename Options>
Options StageOptions(const toml::table& workflow, const std::string& where, const char* stage,
                     Options o) {
  toml::table table = workflow[stage].as_table() ? *workflow[stage].as_table() : toml::table{};
  table.erase("maneuver_ids");
  ReadOptionsToml(table, where + " [" + stage + "]", &o);
  return o;
}

// The preset with the aircraft's [geometry] as its [reference] (SI, as the
// aircraft config gives it): the preset's own values are placeholders.
void WriteStructureWithReference(const std::string& preset, const std::string& aircraft_config,
                                 const std::string& out) {
  toml::table s = ParseTomlFile(preset);
  const toml::table a = ParseTomlFile(aircraft_config);
  const toml::table* g = a["geometry"].as_table();
  if (!g) throw InputError(aircraft_config, "no [geometry]", "Give wing_area_m2, span_m, chord_m");
  toml::table ref;
  for (const auto& [from, to] : {std::pair{"wing_area_m2", "wing_area"}, std::pair{"span_m", "span"},
                                 std::pair{"chord_m", "chord"}}) {
    const auto v = (*g)[from].value<double>();
    if (!v) throw InputError(aircraft_config + " [geometry]", std::string("no ") + from, "Add it");
    ref.insert(to, *v);
  }
  s.insert_or_assign("reference", ref);
  std::ofstream(out) << "# " << preset << " with [reference] from " << aircraft_config
                     << " [geometry] (bench_pipeline)\n"
                     << s << "\n";
}

std::vector<std::string> Artifacts(const fs::path& folder) {
  std::vector<std::string> v;
  for (const auto& e : fs::directory_iterator(folder))
    if (e.path().extension() == ".h5") v.push_back(e.path().string());
  std::sort(v.begin(), v.end());
  return v;
}

// Maneuver number of an artifact "m0017_wind_up_turn.h5" -> 17.
int Number(const std::string& path) { return std::stoi(fs::path(path).filename().string().substr(1, 4)); }

std::string Mib(long kib) { return fmt::format("{:.0f} MiB", kib / 1024.0); }

}  // namespace

int main(int argc, char** argv) {
  const std::string src = AEROID_SOURCE_DIR;
  int maneuvers = 100, threads = 0;
  bool keep = false;
  std::string work = "/tmp/aeroid-bench-pipeline";
  std::string simulate_config = src + "/workflows/simulate/f16_demo.toml";
  std::string workflow_path = src + "/workflows/demo.toml";
  std::string preset = src + "/workflows/structures/subsonic_general.toml";
  std::string aircraft_config = src + "/workflows/aircraft/f16.toml";
  std::string plotly_js;
  std::vector<std::string> sets;
  CLI::App app{"bench_pipeline: the five stages end to end on a simulated archive"};
  app.add_option("--maneuvers", maneuvers, "maneuvers to simulate (the paper: about 1,000)")
      ->check(CLI::Range(2, 100000));
  app.add_option("--work", work, "work folder (emptied first)");
  app.add_flag("--keep", keep, "keep the work folder");
  app.add_option("-j,--threads", threads, "worker threads per stage, 0 = all cores");
  app.add_option("--simulate", simulate_config, "simulate config");
  app.add_option("--workflow", workflow_path, "workflow whose stage tables give the options");
  app.add_option("--structure", preset, "model structure (its [reference] is replaced)");
  app.add_option("--aircraft", aircraft_config, "aircraft config");
  app.add_option("--plotly-js", plotly_js, "plotly.min.js for the report, \"\" = the default");
  app.add_option("--set", sets, "override a stage option: stage.key=value (TOML value)");
  CLI11_PARSE(app, argc, argv);

  std::vector<StageRun> runs;
  try {
    toml::table workflow = ParseTomlFile(workflow_path);
    for (const std::string& s : sets) ApplySet(&workflow, s);
    fs::remove_all(work);
    fs::create_directories(work);
    const fs::path w = fs::absolute(work);
    const std::string structure_path = (w / "structure.toml").string();
    WriteStructureWithReference(preset, aircraft_config, structure_path);
    // recalibrate = true (as the demo workflow sets it): the first pass
    // writes calibration_first.h5 and model_first.h5, then the kinematic
    // stage runs again with the first model's air-data delays held and the
    // estimate again (schemas/workflow.md).
    const bool recalibrate = workflow["recalibrate"].value_or(false);
    const std::string calibration = (w / "calibration.h5").string();
    const std::string structure_artifact = (w / "structure.h5").string();
    const std::string model = (w / "model.h5").string();
    const std::string first_calibration =
        recalibrate ? (w / "calibration_first.h5").string() : calibration;
    const std::string first_model = recalibrate ? (w / "model_first.h5").string() : model;
    const std::string first_structure =
        recalibrate ? (w / "structure_first.h5").string() : structure_artifact;
    // The stage options, checked before any work; the maneuvers are filled in as they exist.
    KinematicOptions kinematic_options;
    kinematic_options.output = first_calibration;
    kinematic_options = StageOptions(workflow, workflow_path, "kinematic", kinematic_options);
    kinematic_options.num_threads = threads;
    StructureOptions structure_options;
    structure_options.structure = structure_path;
    structure_options.calibration = first_calibration;
    structure_options.output = first_structure;
    structure_options = StageOptions(workflow, workflow_path, "structure", structure_options);
    structure_options.num_threads = threads;
    EstimateOptions estimate_options;
    estimate_options.structure = structure_path;
    estimate_options.structure_selection = first_structure;
    estimate_options.calibration = first_calibration;
    estimate_options.output = first_model;
    estimate_options = StageOptions(workflow, workflow_path, "estimate", estimate_options);
    estimate_options.num_threads = threads;
    ValidateOptions validate_options;
    validate_options.calibration = calibration;
    validate_options.model = model;
    validate_options.structure = structure_artifact;
    validate_options.output = (w / "validation.h5").string();
    validate_options.report = (w / "report").string();
    if (!plotly_js.empty()) validate_options.plotly_js = plotly_js;
    validate_options = StageOptions(workflow, workflow_path, "validate", validate_options);
    validate_options.num_threads = threads;
    std::printf("bench_pipeline: %d maneuvers, work folder %s, stage logs there (*.log)\n",
                maneuvers, w.c_str());
    std::fflush(stdout);

    double flight_hours = 0.0;
    auto run = [&](const std::string& name, const std::function<std::string()>& body) {
      runs.push_back(RunInChild(name, (w / (name + ".log")).string(), body));
      const StageRun& r = runs.back();
      std::printf("  %-11s %8.1f s wall %8.1f s CPU %9s peak  %s\n", name.c_str(), r.wall_s,
                  r.user_s + r.sys_s, Mib(r.max_rss_kib).c_str(), r.note.c_str());
      std::fflush(stdout);
      return r.ok;
    };

    bool ok = run("simulate", [&] {
      SimulateOptions o;
      o.config = simulate_config;
      o.output = (w / "archive").string();
      o.maneuvers = maneuvers;
      o.num_threads = threads;
      const SimulateSummary s = RunSimulate(o);
      std::printf("%s\n", s.BriefReport().c_str());
      return fmt::format("{} maneuvers, {} samples, {:.4f} h", s.maneuvers, s.samples,
                         s.flight_hours);
    });
    // The flight hours, from the simulate note "..., 9.0123 h".
    if (ok) {
      const std::string& note = runs.back().note;
      flight_hours = std::stod(note.substr(note.rfind(", ") + 2));
    }
    ok = ok && run("ingest", [&] {
      IngestOptions o;
      o.inputs = {(w / "archive" / "raw").string()};
      o.channel_map = (w / "archive" / "channel_map.toml").string();
      o.manifest = (w / "archive" / "manifest.csv").string();
      o.output = (w / "maneuvers").string();
      o.num_threads = threads;
      const IngestSummary s = RunIngest(o);
      std::printf("%s\n", s.BriefReport().c_str());
      if (!s.outcome.failures.empty()) throw std::runtime_error(s.FailureReport());
      return fmt::format("{} maneuvers, {} samples", s.maneuvers, s.samples);
    });
    std::vector<std::string> all, odd;
    if (ok) {
      all = Artifacts(w / "maneuvers");
      for (const std::string& m : all)
        if (Number(m) % 2 == 1) odd.push_back(m);
    }
    // One stage run each on `o` (the maneuvers filled in here); the second
    // calibration runs the same three with its own paths.
    const auto kinematic = [&](KinematicOptions o) {
      return [&all, o]() mutable {
        o.inputs = all;
        const KinematicSummary s = RunKinematic(o);
        std::printf("%s\n", s.BriefReport().c_str());
        return fmt::format("{} maneuvers, {} LM iterations in the last fit, {} flagged{}",
                           s.maneuvers_used, s.lm.iterations, s.flagged.size(),
                           o.delays_from_model.empty() ? "" : ", delays of the first model held");
      };
    };
    const auto structure = [&](StructureOptions o) {
      return [&odd, &aircraft_config, o]() mutable {
        o.maneuvers = odd;
        const StructureSummary s = RunStructure(o, LoadAircraftConfig(aircraft_config));
        std::printf("%s\n", s.BriefReport().c_str());
        return fmt::format("{} maneuvers, {} candidates, {} selected", s.maneuvers, s.candidates,
                           s.selected.size());
      };
    };
    const auto estimate = [&](EstimateOptions o) {
      return [&odd, &aircraft_config, o]() mutable {
        o.maneuvers = odd;
        const EstimateSummary s = RunEstimate(o, LoadAircraftConfig(aircraft_config));
        std::printf("%s\n", s.BriefReport().c_str());
        return fmt::format("{} maneuvers, {} parameters, {}", odd.size(), s.parameters.size(),
                           s.converged ? "converged" : "NOT converged");
      };
    };
    ok = ok && run("kinematic", kinematic(kinematic_options));
    ok = ok && run("structure", structure(structure_options));
    ok = ok && run("estimate", estimate(estimate_options));
    if (recalibrate) {
      const KinematicOptions k =
          SecondCalibrationOptions(kinematic_options, first_calibration, first_model, calibration);
      const StructureOptions st =
          SecondStructureOptions(structure_options, first_model, calibration, structure_artifact);
      EstimateOptions e = estimate_options;
      e.calibration = calibration;
      e.structure_selection = structure_artifact;
      e.output = model;
      ok = ok && run("recalibrate", kinematic(k));
      ok = ok && run("restructure", structure(st));
      ok = ok && run("reestimate", estimate(e));
    }
    ok = ok && run("validate", [&] {
      ValidateOptions o = validate_options;
      o.maneuvers = all;
      const ValidateSummary s = RunValidate(o, LoadAircraftConfig(aircraft_config));
      std::printf("%s\n", s.BriefReport().c_str());
      return fmt::format("{} maneuvers ({} held out), {} failed", s.maneuvers.size(), s.held_out,
                         s.outcome.failures.size());
    });

    // The table.
    double wall = 0.0, cpu = 0.0, analysis_wall = 0.0;
    long peak = 0;
    std::printf("\n%-11s %10s %10s %10s %12s\n", "stage", "wall s", "CPU s", "CPU/wall",
                "peak RSS");
    for (const StageRun& r : runs) {
      const double c = r.user_s + r.sys_s;
      std::printf("%-11s %10.1f %10.1f %10.2f %12s%s\n", r.name.c_str(), r.wall_s, c,
                  r.wall_s > 0 ? c / r.wall_s : 0.0, Mib(r.max_rss_kib).c_str(),
                  r.ok ? "" : "  FAILED");
      wall += r.wall_s, cpu += c, peak = std::max(peak, r.max_rss_kib);
      if (r.name != "simulate") analysis_wall += r.wall_s;
    }
    std::printf("%-11s %10.1f %10.1f %10.2f %12s\n", "total", wall, cpu, wall > 0 ? cpu / wall : 0.0,
                Mib(peak).c_str());
    std::printf("%.2f h of flight data; %.1f h of data per hour of compute (wall, all five "
                "stages and the simulation), %.1f without the simulation\n",
                flight_hours, flight_hours / (wall / 3600.0),
                flight_hours / (analysis_wall / 3600.0));
    const auto find = [&](const char* n) -> const StageRun* {
      for (const StageRun& r : runs)
        if (r.name == n && r.ok) return &r;
      return nullptr;
    };
    if (const StageRun *e = find(recalibrate ? "reestimate" : "estimate"), *v = find("validate");
        e && v)
      std::printf("validate / estimate: %.3f of the wall time, %.3f of the CPU time (issue 14: "
                  "< 0.1)\n",
                  v->wall_s / e->wall_s, (v->user_s + v->sys_s) / (e->user_s + e->sys_s));
    // The calibration and the model against the archive's truth; the
    // preset's knots against the truth increment's value at each.
    const std::string truth = (w / "archive" / "truth").string();
    if (find(recalibrate ? "recalibrate" : "kinematic"))
      std::printf("\n%s",
                  GradingReport("calibration", GradeCalibrationAgainstTruth(calibration, truth))
                      .c_str());
    if (find(recalibrate ? "reestimate" : "estimate")) {
      std::vector<std::string> no_truth;
      const std::vector<GradedEstimate> g = GradeModelAgainstTruth(model, truth, calibration, &no_truth);
      std::printf("\n%s", GradingReport("model", g, no_truth).c_str());
    }
    if (!ok) std::printf("a stage FAILED: see its log in %s\n", w.c_str());
    if (!keep) fs::remove_all(w);
    return ok ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "bench_pipeline: %s\n", e.what());
    return 1;
  }
}
