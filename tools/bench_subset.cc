// Benchmark of exact best-subset regression (leaps and bounds) on the paper's
// F-14 CL equation: 85 candidate knot values,
//   CL = CL(a,M) 5x5 + CL_sweep(a,dSweep) 5x5 + CL_df(M)*df 5 + CL_ds(M)*ds 5
//        + CL_qbar(a,M)*qbar 5x5,
// with natural cubic spline knot-basis functions (model/natural_cubic_spline.h)
// evaluated on maneuver-like trajectories (doublets, wind-up turns, large-
// amplitude pitch, sweep offsets, maneuver flaps) over Mach 0.3-0.9 and
// 5,000-30,000 ft, plus a known sparse increment and noise. Prints time and
// nodes for every size, the size-selection table, and, when Rscript and the
// leaps package are there, R's regsubsets(method = "exhaustive") on the same
// matrix: its time and whether every size has the same subset.
//   bench_subset --maneuvers 30 --seconds 60 --time-budget 600 --r-timeout 1800
//   bench_subset --columns 30 --time-budget 0 --r-timeout 600   # R finishes at this size
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <random>
#include <sstream>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "estimation/subset_regression.h"
#include "estimation/subset_selection.h"
#include "model/atmosphere.h"
#include "model/natural_cubic_spline.h"

namespace {

using aeroid::Extrapolation;
using aeroid::NaturalCubicSpline;
constexpr double kDeg = M_PI / 180.0;

struct Sample {
  double alpha, mach, dsweep, df, ds, qbar;  // rad, -, rad, rad, rad, Pa
};

// One maneuver at 20 samples/s; type cycles through doublet/sweep, wind-up
// turn and large-amplitude pitch.
std::vector<Sample> Maneuver(int index, double seconds, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double mach0 = 0.32 + 0.58 * u(rng), alt_m = (5000.0 + 25000.0 * u(rng)) * 0.3048;
  const double alpha_trim = (2.0 + 8.0 * (0.9 - mach0) / 0.6 + 2.0 * u(rng)) * kDeg;
  const double sweep_offset = index % 3 == 1 ? (36.0 * u(rng) - 18.0) * kDeg : 0.0;
  const auto air = aeroid::StandardAtmosphere(alt_m);
  const int type = index % 3;
  const double peak = (15.0 + 25.0 * u(rng)) * kDeg, amp = (3.0 + 7.0 * u(rng)) * kDeg;
  const int n = static_cast<int>(seconds * 20.0);
  std::vector<Sample> out(n);
  for (int i = 0; i < n; ++i) {
    const double t = i / 20.0, s = t / seconds;
    Sample& x = out[i];
    if (type == 0) {  // doublets then a frequency sweep
      const double f = 0.1 + 1.4 * s;
      x.alpha = alpha_trim + amp * 0.5 * std::sin(2 * M_PI * f * t);
      x.mach = mach0;
    } else if (type == 1) {  // wind-up turn: alpha ramps up, Mach bleeds off
      x.alpha = alpha_trim + (peak - alpha_trim) * s + 0.5 * kDeg * std::sin(3.0 * t);
      x.mach = std::max(0.3, mach0 - 0.25 * s);
    } else {  // large-amplitude pitch
      x.alpha = alpha_trim + amp * std::sin(2 * M_PI * 0.15 * t) * (0.5 + s);
      x.mach = std::max(0.3, mach0 - 0.05 * std::sin(2 * M_PI * 0.05 * t));
    }
    x.alpha = std::clamp(x.alpha, -4.0 * kDeg, 40.0 * kDeg);
    x.dsweep = sweep_offset + 2.0 * kDeg * std::sin(2 * M_PI * 0.02 * t + index);
    x.df = x.mach < 0.6 ? std::clamp((x.alpha / kDeg - 8.0) * 0.8, 0.0, 10.0) * kDeg : 0.0;
    x.ds = -0.5 * x.alpha + 2.0 * kDeg *
                                (std::fmod(t, 6.0) < 1   ? 1
                                 : std::fmod(t, 6.0) < 2 ? -1
                                                         : 0);
    const double v = x.mach * air.speed_of_sound;
    x.qbar = 0.5 * air.density * v * v;
  }
  return out;
}

// The 85 knot-basis columns of one sample.
void CandidateRow(const Sample& x, const NaturalCubicSpline& sa, const NaturalCubicSpline& sm,
                  const NaturalCubicSpline& sw, double* row) {
  double wa[5], wm[5], ww[5], d[5];
  sa.Weights(x.alpha, Extrapolation::kClamp, wa, d);
  sm.Weights(x.mach, Extrapolation::kClamp, wm, d);
  sw.Weights(x.dsweep, Extrapolation::kClamp, ww, d);
  int c = 0;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) row[c++] = wa[i] * wm[j];  // CL(a,M)
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) row[c++] = wa[i] * ww[j];  // CL_sweep(a,dSweep)
  for (int j = 0; j < 5; ++j) row[c++] = wm[j] * x.df;     // CL_df(M)*df
  for (int j = 0; j < 5; ++j) row[c++] = wm[j] * x.ds;     // CL_ds(M)*ds
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) row[c++] = wa[i] * wm[j] * x.qbar;  // CL_qbar(a,M)*qbar
}

std::vector<std::string> CandidateNames() {
  std::vector<std::string> n;
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) n.push_back(fmt::format("CL(a{},M{})", i, j));
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) n.push_back(fmt::format("CL_sweep(a{},dS{})", i, j));
  for (int j = 0; j < 5; ++j) n.push_back(fmt::format("CL_df(M{})", j));
  for (int j = 0; j < 5; ++j) n.push_back(fmt::format("CL_ds(M{})", j));
  for (int i = 0; i < 5; ++i)
    for (int j = 0; j < 5; ++j) n.push_back(fmt::format("CL_qbar(a{},M{})", i, j));
  return n;
}

// The sparse truth: 12 nonzero knot values (SI: per rad, per Pa).
Eigen::VectorXd Truth() {
  Eigen::VectorXd b = Eigen::VectorXd::Zero(85);
  b[1 * 5 + 2] = 0.02, b[2 * 5 + 3] = -0.03, b[3 * 5 + 1] = 0.05, b[2 * 5 + 1] = 0.03;
  b[25 + 2 * 5 + 3] = 0.02, b[25 + 3 * 5 + 0] = -0.025;
  b[50 + 1] = 0.3, b[55 + 1] = 0.5, b[55 + 3] = 0.4;
  b[60 + 1 * 5 + 2] = -1e-6, b[60 + 2 * 5 + 3] = -1.5e-6, b[60 + 3 * 5 + 1] = 1e-6;
  return b;
}

}  // namespace

namespace {

// Runs tools/leaps_compare.R on X, y written to `dir`; returns false (with a
// message) when Rscript or leaps is missing or R ran out of time.
bool RunLeaps(const std::string& script, const std::string& dir, const Eigen::MatrixXd& x,
              const Eigen::VectorXd& y, int nvmax, int timeout_s, double* seconds,
              std::vector<std::vector<int>>* subsets, std::vector<double>* rss) {
  if (std::system("command -v Rscript > /dev/null 2>&1") != 0) {
    std::cout << "R comparison skipped: Rscript not found (apt-get install r-cran-leaps)\n";
    return false;
  }
  {
    std::ofstream f(dir + "/xy.bin", std::ios::binary);
    f.write(reinterpret_cast<const char*>(x.data()), sizeof(double) * x.size());
    f.write(reinterpret_cast<const char*>(y.data()), sizeof(double) * y.size());
    std::ofstream(dir + "/dims.txt") << x.rows() << " " << x.cols() << " " << nvmax << "\n";
  }
  const std::string cmd =
      fmt::format("timeout {} Rscript {} {} > {}/r.log 2>&1", timeout_s, script, dir, dir);
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    std::cout << fmt::format(
        "R comparison failed or timed out after {} s (exit {}); see {}/r.log\n", timeout_s, rc,
        dir);
    return false;
  }
  std::ifstream in(dir + "/leaps_out.txt");
  in >> *seconds;
  std::string line;
  std::getline(in, line);
  while (std::getline(in, line)) {
    std::istringstream s(line);
    int k;
    double r;
    s >> k >> r;
    std::vector<int> cols(k);
    for (int& c : cols) s >> c, --c;
    std::sort(cols.begin(), cols.end());
    subsets->push_back(cols);
    rss->push_back(r);
  }
  return true;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Leaps-and-bounds benchmark on the F-14 CL equation (85 candidates)"};
  int maneuvers = 30, max_size = -1, r_timeout = 1800, threads = 2, columns = 85;
  double seconds = 60.0, budget = 600.0, noise = 0.004;
  unsigned seed = 14;
  bool skip_r = false;
  std::string script = AEROID_SOURCE_DIR "/tools/leaps_compare.R";
  app.add_option("--maneuvers", maneuvers, "maneuvers (20 samples/s each)");
  app.add_option("--seconds", seconds, "duration of each maneuver, s");
  app.add_option("--noise", noise, "rms noise on CL");
  app.add_option("--max-size", max_size, "largest subset size, -1 = all");
  app.add_option("--columns", columns, "candidate columns used, 1..85 (spread over the 85)")
      ->check(CLI::Range(1, 85));
  app.add_option("--time-budget", budget, "time budget of the search, s (0 = none)");
  app.add_option("--r-timeout", r_timeout, "time limit of the R run, s");
  app.add_option("--threads", threads, "threads of the subset search and of cross-validation");
  app.add_option("--seed", seed, "random seed");
  app.add_option("--leaps-script", script, "path of tools/leaps_compare.R");
  app.add_flag("--skip-r", skip_r, "do not run R's leaps");
  CLI11_PARSE(app, argc, argv);

  // The knots of workflows/structures/f14_table5.toml.
  const NaturalCubicSpline sa({-4 * kDeg, 5 * kDeg, 14 * kDeg, 25 * kDeg, 40 * kDeg});
  const NaturalCubicSpline sm({0.3, 0.5, 0.7, 0.85, 0.95});
  const NaturalCubicSpline sw({-20 * kDeg, -10 * kDeg, 0.0, 10 * kDeg, 20 * kDeg});
  std::mt19937 rng(seed);
  std::normal_distribution<double> gauss(0.0, noise);
  const Eigen::VectorXd truth = Truth();
  std::vector<aeroid::QrAccumulator> parts;
  std::vector<Eigen::MatrixXd> xs;
  std::vector<Eigen::VectorXd> ys;
  Eigen::Index rows = 0;
  for (int g = 0; g < maneuvers; ++g) {
    const auto samples = Maneuver(g, seconds, rng);
    Eigen::Matrix<double, Eigen::Dynamic, 85, Eigen::RowMajor> x(samples.size(), 85);
    for (size_t i = 0; i < samples.size(); ++i) CandidateRow(samples[i], sa, sm, sw, &x(i, 0));
    Eigen::VectorXd y = x * truth;
    for (Eigen::Index i = 0; i < y.size(); ++i) y[i] += gauss(rng);
    parts.emplace_back(85);
    parts.back().AddRows(x, y);
    xs.emplace_back(x);
    ys.push_back(y);
    rows += x.rows();
  }
  const aeroid::QrAccumulator total = aeroid::MergeAll(parts);
  // --columns N < 85: N columns spread evenly over the 85 (every term keeps
  // some), for head-to-head runs at sizes R's leaps can finish.
  std::vector<int> candidates;
  for (int i = 0; i < columns; ++i) candidates.push_back(i * 85 / columns);

  aeroid::SubsetSearchOptions options;
  options.max_size = max_size;
  options.time_budget_s = budget;
  options.search_threads = threads;
  const std::clock_t cpu0 = std::clock();
  const auto search = aeroid::FindBestSubsets(total, candidates, {}, options);
  const double search_cpu_s = double(std::clock() - cpu0) / CLOCKS_PER_SEC;
  std::cout << fmt::format(
      "F-14 CL: {} maneuvers, N = {} rows, {} of the 85 candidates, truth has {} terms\n",
      maneuvers, rows, candidates.size(), (truth.array() != 0).count());
  std::cout << search.BriefReport() << "\n";
  std::cout << fmt::format("search: {:.3f} s wall, {:.3f} s CPU on {} thread(s)\n", search.seconds,
                           search_cpu_s, threads);
  std::cout << "windows (sizes: thread, nodes, wall s, done/stopped):";
  for (const auto& w : search.windows)
    std::cout << fmt::format(" [{}-{}: t{} {} {:.2f} {}]", w.min_size, w.max_size, w.thread,
                             w.nodes_expanded, w.seconds, w.completed ? "done" : "stopped");
  std::cout << "\n";
  if (!search.completed) {  // how far each unproven size is from a proof
    std::cout << "unproven sizes (best RSS - lower bound on unexplored subsets):";
    for (const auto& s : search.sizes)
      if (!s.proven_optimal && !s.best.empty())
        std::cout << fmt::format(" {}:{:.2e}", s.size, s.best[0].rss - s.rss_lower_bound);
    std::cout << "\n";
  }
  if (!search.excluded_dependent.empty()) {
    std::cout << "dependent columns left out (alpha-only functions spanned by both CL(a,M) and "
                 "CL_sweep(a,dSweep); knots the data do not excite):";
    for (int c : search.excluded_dependent) std::cout << " " << CandidateNames()[c];
    std::cout << "\n";
  }

  aeroid::EquationSelection sel;
  sel.name = "CL";
  sel.column_names = CandidateNames();
  sel.search = search;
  aeroid::SizeSelectionOptions size_options;
  size_options.num_threads = threads;
  const auto t0 = std::chrono::steady_clock::now();
  sel.choice = aeroid::ChooseSubsetSize(search, parts, size_options);
  const double criteria_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::cout << sel.Table();
  std::cout << fmt::format("criteria incl. leave-one-maneuver-out CV: {:.3f} s\n", criteria_s);
  std::string truth_terms = "true terms:";
  for (int j = 0; j < 85; ++j)
    if (truth[j] != 0) truth_terms += " " + CandidateNames()[j];
  std::cout << truth_terms << "\n";

  if (skip_r) return 0;
  // R on the same independent columns.
  const auto& kept = search.candidates;
  Eigen::MatrixXd xk(rows, kept.size());
  Eigen::VectorXd yk(rows);
  for (Eigen::Index g = 0, r0 = 0; g < maneuvers; r0 += xs[g].rows(), ++g) {
    for (size_t j = 0; j < kept.size(); ++j)
      xk.col(j).segment(r0, xs[g].rows()) = xs[g].col(kept[j]);
    yk.segment(r0, ys[g].size()) = ys[g];
  }
  char tmpl[] = "/tmp/bench_subset_XXXXXX";
  const std::string dir = mkdtemp(tmpl);
  const int nvmax = static_cast<int>(search.sizes.size()) - 1;
  double r_seconds = 0.0;
  std::vector<std::vector<int>> r_sets;
  std::vector<double> r_rss;
  if (!RunLeaps(script, dir, xk, yk, nvmax, r_timeout, &r_seconds, &r_sets, &r_rss)) return 0;
  int same = 0, compared = 0;
  double worst_rel = 0.0;
  for (size_t i = 0; i < r_sets.size(); ++i) {
    const int k = static_cast<int>(r_sets[i].size());
    if (k > nvmax || search.sizes[k].best.empty()) continue;
    std::vector<int> mine;
    for (int c : search.sizes[k].best[0].columns)
      mine.push_back(static_cast<int>(std::find(kept.begin(), kept.end(), c) - kept.begin()));
    std::sort(mine.begin(), mine.end());
    ++compared;
    const double rel = (search.sizes[k].best[0].rss - r_rss[i]) / r_rss[i];
    worst_rel = std::max(worst_rel, std::abs(rel));
    if (mine == r_sets[i]) {
      ++same;
    } else {
      std::cout << fmt::format("size {}: subsets differ, RSS aeroid {:.10g} vs leaps {:.10g}\n", k,
                               search.sizes[k].best[0].rss, r_rss[i]);
    }
  }
  std::cout << fmt::format(
      "R leaps regsubsets(exhaustive, nvmax = {}): {:.3f} s; aeroid {:.3f} s ({:.1f}x); same "
      "subset at {} of {} sizes, largest relative RSS difference {:.2e}\n",
      nvmax, r_seconds, search.seconds, r_seconds / std::max(search.seconds, 1e-9), same, compared,
      worst_rel);
  std::filesystem::remove_all(dir);
  return 0;
}
