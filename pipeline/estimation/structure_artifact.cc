// Writing and reading the structure artifact with the generic HDF5 artifact
// API. Each equation is a group /equations/<name>; its best subsets of every
// size are stored flattened (subset_size, subset_rss, subset_offsets,
// subset_columns), best first within each size.
#include "estimation/structure_artifact.h"

#include <limits>

#include "core/error.h"
#include "io/artifact.h"

namespace aeroid {
namespace {

std::string Group(const std::string& name) { return "/equations/" + name; }

template <typename T, typename F>
Eigen::VectorXd Doubles(const std::vector<T>& rows, F field) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(rows.size()));
  for (size_t i = 0; i < rows.size(); ++i) v[i] = static_cast<double>(field(rows[i]));
  return v;
}

template <typename T, typename F>
std::vector<int> Ints(const std::vector<T>& rows, F field) {
  std::vector<int> v;
  for (const T& r : rows) v.push_back(static_cast<int>(field(r)));
  return v;
}

void WriteEquation(ArtifactWriter& w, const EquationSelection& e) {
  const std::string g = Group(e.name);
  const SubsetSearchResult& s = e.search;
  const SizeChoice& c = e.choice;
  w.CreateGroup(g);
  w.SetAttribute(g, "num_rows", static_cast<double>(s.num_rows));
  w.SetAttribute(g, "rss_full", s.rss_full);
  w.SetAttribute(g, "rss_forced_only", s.rss_forced_only);
  w.SetAttribute(g, "nodes_expanded", static_cast<double>(s.nodes_expanded));
  w.SetAttribute(g, "nodes_pruned", static_cast<double>(s.nodes_pruned));
  w.SetAttribute(g, "completed", s.completed ? 1 : 0);
  w.SetAttribute(g, "chosen_size", c.recommended_size);
  w.SetAttribute(g, "criterion", c.criterion);
  w.SetAttribute(g, "reason", c.reason);
  w.SetAttribute(g, "pse_size", c.pse_size);
  w.SetAttribute(g, "bic_size", c.bic_size);
  w.SetAttribute(g, "cv_size", c.cv_size);
  w.SetAttribute(g, "knee_size", c.knee_size);
  w.SetAttribute(g, "bic_effective_size", c.bic_effective_size);
  w.SetAttribute(g, "colored_t_size", c.colored_t_size);
  w.SetAttribute(g, "colored_t_min", c.colored_t_min);
  w.SetAttribute(g, "disagreement", c.disagreement);
  w.WriteIntVector(g + "/candidates", s.candidates, "1");
  w.WriteIntVector(g + "/forced", s.forced, "1");
  w.WriteIntVector(g + "/excluded_dependent", s.excluded_dependent, "1");
  w.WriteIntVector(g + "/size", Ints(s.sizes, [](const auto& r) { return r.size; }), "1");
  w.WriteIntVector(g + "/proven_optimal",
                   Ints(s.sizes, [](const auto& r) { return r.proven_optimal ? 1 : 0; }), "1");
  w.WriteVector(g + "/rss_lower_bound",
                Doubles(s.sizes, [](const auto& r) { return r.rss_lower_bound; }), "1");
  w.WriteVector(g + "/subsets_evaluated",
                Doubles(s.sizes, [](const auto& r) { return r.subsets_evaluated; }), "1");
  w.WriteIntVector(g + "/num_parameters",
                   Ints(c.rows, [](const auto& r) { return r.num_parameters; }), "1");
  w.WriteVector(g + "/rss", Doubles(c.rows, [](const auto& r) { return r.rss; }), "1");
  w.WriteVector(g + "/pse", Doubles(c.rows, [](const auto& r) { return r.pse; }), "1");
  w.WriteVector(g + "/bic", Doubles(c.rows, [](const auto& r) { return r.bic; }), "1");
  w.WriteVector(g + "/cv", Doubles(c.rows, [](const auto& r) { return r.cv; }), "1");
  w.WriteVector(g + "/cv_standard_error",
                Doubles(c.rows, [](const auto& r) { return r.cv_standard_error; }), "1");
  w.WriteVector(g + "/bic_effective",
                Doubles(c.rows, [](const auto& r) { return r.bic_effective; }), "1");
  w.WriteIntVector(g + "/weakest", Ints(c.rows, [](const auto& r) { return r.weakest; }), "1");
  w.WriteVector(g + "/weakest_t_colored",
                Doubles(c.rows, [](const auto& r) { return r.weakest_t_colored; }), "1");
  w.WriteVector(g + "/weakest_t_white",
                Doubles(c.rows, [](const auto& r) { return r.weakest_t_white; }), "1");
  std::vector<int> sizes, offsets = {0}, columns;
  std::vector<double> rss;
  for (const SubsetSizeResult& r : s.sizes)
    for (const RankedSubset& b : r.best) {
      sizes.push_back(r.size);
      rss.push_back(b.rss);
      columns.insert(columns.end(), b.columns.begin(), b.columns.end());
      offsets.push_back(static_cast<int>(columns.size()));
    }
  w.WriteIntVector(g + "/subset_size", sizes, "1");
  w.WriteVector(g + "/subset_rss", Doubles(rss, [](double v) { return v; }), "1");
  w.WriteIntVector(g + "/subset_offsets", offsets, "1");
  w.WriteIntVector(g + "/subset_columns", columns, "1");
  w.WriteStrings(g + "/chosen_terms", e.RecommendedTerms());
}

[[noreturn]] void Damaged(const std::string& path, const std::string& object,
                          const std::string& what) {
  throw InputError(ArtifactWhere(path, object), what,
                   "The file is damaged; run the structure stage again");
}

EquationSelection ReadEquation(const ArtifactReader& r, const std::string& name,
                               const std::vector<std::string>& column_names) {
  const std::string g = Group(name);
  const int p = static_cast<int>(column_names.size());
  EquationSelection e;
  e.name = name;
  e.column_names = column_names;
  SubsetSearchResult& s = e.search;
  SizeChoice& c = e.choice;
  s.num_rows = static_cast<int64_t>(r.ReadDoubleAttribute(g, "num_rows"));
  s.rss_full = r.ReadDoubleAttribute(g, "rss_full");
  s.rss_forced_only = r.ReadDoubleAttribute(g, "rss_forced_only");
  s.nodes_expanded = static_cast<int64_t>(r.ReadDoubleAttribute(g, "nodes_expanded"));
  s.nodes_pruned = static_cast<int64_t>(r.ReadDoubleAttribute(g, "nodes_pruned"));
  s.completed = r.ReadIntAttribute(g, "completed") != 0;
  c.recommended_size = r.ReadIntAttribute(g, "chosen_size");
  c.criterion = r.ReadStringAttribute(g, "criterion");
  c.reason = r.ReadStringAttribute(g, "reason");
  c.pse_size = r.ReadIntAttribute(g, "pse_size");
  c.bic_size = r.ReadIntAttribute(g, "bic_size");
  c.cv_size = r.ReadIntAttribute(g, "cv_size");
  c.knee_size = r.ReadIntAttribute(g, "knee_size");
  // Artifacts written before the coloured t-ratios have none of these.
  const bool colored = r.HasAttribute(g, "colored_t_size");
  if (colored) {
    c.bic_effective_size = r.ReadIntAttribute(g, "bic_effective_size");
    c.colored_t_size = r.ReadIntAttribute(g, "colored_t_size");
    c.colored_t_min = r.ReadDoubleAttribute(g, "colored_t_min");
    c.disagreement = r.ReadStringAttribute(g, "disagreement");
  }
  s.candidates = r.ReadIntVector(g + "/candidates", "1");
  s.forced = r.ReadIntVector(g + "/forced", "1");
  s.excluded_dependent = r.ReadIntVector(g + "/excluded_dependent", "1");
  const std::vector<int> size = r.ReadIntVector(g + "/size", "1");
  const std::vector<int> proven = r.ReadIntVector(g + "/proven_optimal", "1");
  const Eigen::VectorXd lower = r.ReadVector(g + "/rss_lower_bound", "1");
  const Eigen::VectorXd evaluated = r.ReadVector(g + "/subsets_evaluated", "1");
  const std::vector<int> num_parameters = r.ReadIntVector(g + "/num_parameters", "1");
  const Eigen::VectorXd rss = r.ReadVector(g + "/rss", "1");
  const Eigen::VectorXd pse = r.ReadVector(g + "/pse", "1");
  const Eigen::VectorXd bic = r.ReadVector(g + "/bic", "1");
  const Eigen::VectorXd cv = r.ReadVector(g + "/cv", "1");
  const Eigen::VectorXd cv_se = r.ReadVector(g + "/cv_standard_error", "1");
  const size_t stored = colored ? num_parameters.size() : 0;
  const Eigen::VectorXd bic_e =
      colored ? r.ReadVector(g + "/bic_effective", "1") : Eigen::VectorXd();
  const std::vector<int> weakest =
      colored ? r.ReadIntVector(g + "/weakest", "1") : std::vector<int>();
  const Eigen::VectorXd t_colored =
      colored ? r.ReadVector(g + "/weakest_t_colored", "1") : Eigen::VectorXd();
  const Eigen::VectorXd t_white =
      colored ? r.ReadVector(g + "/weakest_t_white", "1") : Eigen::VectorXd();
  if (size_t(bic_e.size()) != stored || weakest.size() != stored ||
      size_t(t_colored.size()) != stored || size_t(t_white.size()) != stored)
    Damaged(r.path(), g, "coloured t-ratio datasets differ in length from the criteria");
  const size_t n = size.size();
  if (proven.size() != n || size_t(lower.size()) != n || size_t(evaluated.size()) != n)
    Damaged(r.path(), g, "per-size datasets differ in length");
  const size_t rows = num_parameters.size();
  if (rows > n || size_t(rss.size()) != rows || size_t(pse.size()) != rows ||
      size_t(bic.size()) != rows || size_t(cv.size()) != rows || size_t(cv_se.size()) != rows)
    Damaged(r.path(), g, "criteria datasets differ in length");
  for (size_t k = 0; k < n; ++k) {
    SubsetSizeResult z;
    z.size = size[k];
    z.proven_optimal = proven[k] != 0;
    z.rss_lower_bound = lower[k];
    z.subsets_evaluated = static_cast<int64_t>(evaluated[k]);
    s.sizes.push_back(z);
  }
  for (size_t k = 0; k < rows; ++k) {
    SizeCriteriaRow row;
    row.size = size[k];
    row.num_parameters = num_parameters[k];
    row.rss = rss[k], row.pse = pse[k], row.bic = bic[k], row.cv = cv[k];
    row.cv_standard_error = cv_se[k];
    if (colored) {
      row.bic_effective = bic_e[k];
      row.weakest = weakest[k];
      if (row.weakest < -1 || row.weakest >= p)
        Damaged(r.path(), g + "/weakest", "column out of range");
      row.weakest_t_colored = t_colored[k], row.weakest_t_white = t_white[k];
    } else {
      const double nan = std::numeric_limits<double>::quiet_NaN();
      row.bic_effective = row.weakest_t_colored = row.weakest_t_white = nan;
    }
    row.proven_optimal = proven[k] != 0;
    row.subsets_evaluated = s.sizes[k].subsets_evaluated;
    c.rows.push_back(row);
  }
  const std::vector<int> subset_size = r.ReadIntVector(g + "/subset_size", "1");
  const Eigen::VectorXd subset_rss = r.ReadVector(g + "/subset_rss", "1");
  const std::vector<int> offsets = r.ReadIntVector(g + "/subset_offsets", "1");
  const std::vector<int> columns = r.ReadIntVector(g + "/subset_columns", "1");
  if (size_t(subset_rss.size()) != subset_size.size() || offsets.size() != subset_size.size() + 1 ||
      offsets.back() != int(columns.size()))
    Damaged(r.path(), g, "subset datasets differ in length");
  for (size_t i = 0; i < subset_size.size(); ++i) {
    const int k = subset_size[i];
    if (k < 0 || k >= int(n) || offsets[i + 1] - offsets[i] != k)
      Damaged(r.path(), g + "/subset_size", "a subset's size does not match its columns");
    RankedSubset b;
    b.rss = subset_rss[i];
    b.columns.assign(columns.begin() + offsets[i], columns.begin() + offsets[i + 1]);
    for (int col : b.columns)
      if (col < 0 || col >= p) Damaged(r.path(), g + "/subset_columns", "column out of range");
    s.sizes[k].best.push_back(std::move(b));
  }
  return e;
}

}  // namespace

void WriteStructureArtifact(const std::string& path, const StructureArtifact& a,
                            const Provenance& provenance) {
  ArtifactWriter w(path, kStructureSchema, kStructureSchemaVersion, provenance);
  w.CreateGroup("/aircraft");
  w.SetAttribute("/aircraft", "name", a.aircraft_name);
  w.SetAttribute("/aircraft", "source", a.aircraft_source);
  w.WriteString("/structure", a.structure_toml);
  w.CreateGroup("/linearisation");
  w.SetAttribute("/linearisation", "point", a.linearisation_point);
  w.SetAttribute("/linearisation", "tau_s", a.tau_s);
  w.SetAttribute("/linearisation", "cost", a.cost);
  w.SetAttribute("/linearisation", "maneuvers", a.maneuvers);
  w.WriteStrings("/candidates/names", a.column_names);
  w.WriteStrings("/candidates/equations", a.column_equations);
  std::vector<std::string> names;
  for (const EquationSelection& e : a.equations) names.push_back(e.name);
  w.CreateGroup("/equations");
  w.WriteStrings("/equation_order", names);
  for (const EquationSelection& e : a.equations) WriteEquation(w, e);
  w.WriteStrings("/selected", a.selected);
  w.WriteString("/envelope", a.envelope);
  w.WriteStrings("/kept_beyond_envelope", a.kept_beyond_envelope);
  w.WriteString("/report", a.report);
  w.Commit();
}

StructureArtifact ReadStructureArtifact(const std::string& path) {
  ArtifactReader r(path, kStructureSchema, kStructureSchemaVersion);
  StructureArtifact a;
  a.path = path;
  a.aircraft_name = r.ReadStringAttribute("/aircraft", "name");
  a.aircraft_source = r.ReadStringAttribute("/aircraft", "source");
  a.structure_toml = r.ReadString("/structure");
  a.linearisation_point = r.ReadStringAttribute("/linearisation", "point");
  a.tau_s = r.ReadDoubleAttribute("/linearisation", "tau_s");
  a.cost = r.ReadDoubleAttribute("/linearisation", "cost");
  a.maneuvers = r.ReadIntAttribute("/linearisation", "maneuvers");
  a.column_names = r.ReadStrings("/candidates/names");
  a.column_equations = r.ReadStrings("/candidates/equations");
  if (a.column_equations.size() != a.column_names.size())
    Damaged(path, "/candidates", "names and equations differ in length");
  for (const std::string& name : r.ReadStrings("/equation_order")) {
    if (!r.IsGroup(Group(name))) Damaged(path, Group(name), "the equation's group is missing");
    a.equations.push_back(ReadEquation(r, name, a.column_names));
  }
  a.selected = r.ReadStrings("/selected");
  if (r.Has("/kept_beyond_envelope")) {  // absent in artifacts written before it
    a.envelope = r.ReadString("/envelope");
    a.kept_beyond_envelope = r.ReadStrings("/kept_beyond_envelope");
  }
  a.report = r.ReadString("/report");
  return a;
}

}  // namespace aeroid
