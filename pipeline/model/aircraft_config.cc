// The aircraft config reader (model/aircraft_config.h, schemas/aircraft.md).
#include "model/aircraft_config.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>

#include <Eigen/LU>

#include "core/channels.h"
#include "core/error.h"
#include "io/options_toml.h"
#include "model/daveml_coefficient_model.h"

namespace aeroid {
namespace {

namespace fs = std::filesystem;

// The null baseline: six zero coefficients, no inputs.
class NullCoefficientModel final : public CoefficientModel {
 public:
  int num_inputs() const override { return 0; }
  int num_outputs() const override { return 6; }
  int InputIndex(const std::string&) const override { return -1; }
  int OutputIndex(const std::string& name) const override {
    static const char* kNames[6] = {"CX", "CY", "CZ", "Cl", "Cm", "Cn"};
    for (int i = 0; i < 6; ++i)
      if (name == kNames[i]) return i;
    return -1;
  }
  std::vector<std::string> input_names() const override { return {}; }
  std::string source() const override { return "null baseline"; }
  void Evaluate(const double*, double* out) const override { std::fill(out, out + 6, 0.0); }
  void EvaluateWithJacobian(const double*, double* out, double*) const override {
    std::fill(out, out + 6, 0.0);
  }
  bool IsIdenticallyZero() const override { return true; }
};

struct Reader {
  std::string path;
  fs::path dir;

  std::string Where(const toml::node& n) const { return TomlWhere(path, n); }

  const toml::table& Table(const toml::table& t, const char* key, const std::string& ctx) const {
    const toml::table* sub = t[key].as_table();
    if (!sub) throw InputError(path + " " + ctx, std::string("missing table [") + key + "]");
    return *sub;
  }
  double Number(const toml::table& t, const char* key, const std::string& ctx) const {
    const toml::node* n = t.get(key);
    if (!n) throw InputError(path + " " + ctx, std::string("missing key '") + key + "'");
    const auto v = n->value<double>();
    if (!v || !std::isfinite(*v))
      throw InputError(Where(*n), std::string("'") + key + "' must be a finite number");
    return *v;
  }
  double PositiveNumber(const toml::table& t, const char* key, const std::string& ctx) const {
    const double v = Number(t, key, ctx);
    if (!(v > 0.0)) throw InputError(Where(*t.get(key)), std::string("'") + key + "' must be > 0");
    return v;
  }
  Eigen::Vector3d Vector3(const toml::table& t, const char* key, Eigen::Vector3d dflt) const {
    const toml::node* n = t.get(key);
    if (!n) return dflt;
    const toml::array* a = n->as_array();
    if (!a || a->size() != 3)
      throw InputError(Where(*n), std::string("'") + key + "' must be an array of 3 numbers");
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) {
      const auto x = (*a)[i].value<double>();
      if (!x) throw InputError(Where(*n), std::string("'") + key + "' must hold numbers");
      v[i] = *x;
    }
    return v;
  }
  std::string String(const toml::table& t, const char* key, const std::string& ctx) const {
    const toml::node* n = t.get(key);
    if (!n || !n->is_string())
      throw InputError(path + " " + ctx, std::string("missing string '") + key + "'");
    return *n->value<std::string>();
  }
  std::vector<std::string> Strings(const toml::table& t, const char* key, size_t count,
                                   const std::string& ctx) const {
    const toml::node* n = t.get(key);
    const toml::array* a = n ? n->as_array() : nullptr;
    if (!a || a->size() != count)
      throw InputError(n ? Where(*n) : path + " " + ctx,
                       std::string("'") + key + "' must list " + std::to_string(count) + " names");
    std::vector<std::string> out;
    for (const auto& e : *a) {
      if (!e.is_string())
        throw InputError(Where(*n), std::string("'") + key + "' holds a non-string");
      out.push_back(*e.value<std::string>());
    }
    return out;
  }
  std::shared_ptr<const CoefficientModel> DaveMl(const toml::table& t,
                                                 const std::string& ctx) const {
    fs::path p = String(t, "daveml", ctx);
    if (p.is_relative()) p = dir / p;
    if (!fs::exists(p))
      throw InputError(Where(*t.get("daveml")), "DAVE-ML file " + p.string() + " not found",
                       "Give a path relative to the config file's folder or an absolute one");
    return std::make_shared<DaveMlCoefficientModel>(LoadDaveMl(p.string()));
  }
  // [x.inputs]: model input = "source" | { source = "...", scale = s, offset = o } |
  // { constant = c } | c (a number: a constant).
  std::vector<InputBinding> Bindings(const toml::table& t, const std::string& ctx) const {
    std::vector<InputBinding> out;
    const toml::table* b = t["inputs"].as_table();
    if (!b) return out;
    for (const auto& [key, node] : *b) {
      InputBinding ib;
      ib.model_input = std::string(key.str());
      if (node.is_string()) {
        ib.source = *node.value<std::string>();
      } else if (const auto c = node.value<double>()) {
        ib.offset = *c;
      } else if (const toml::table* e = node.as_table()) {
        if (e->contains("constant")) {
          ib.offset = Number(*e, "constant", ctx + " " + ib.model_input);
        } else {
          ib.source = String(*e, "source", ctx + " " + ib.model_input);
          if (e->contains("scale")) ib.scale = Number(*e, "scale", ctx);
          if (e->contains("offset")) ib.offset = Number(*e, "offset", ctx);
        }
      } else {
        throw InputError(Where(node), "binding of '" + ib.model_input +
                                          "' must be a name, a "
                                          "number or a table { source, scale, offset }");
      }
      out.push_back(ib);
    }
    return out;
  }
  CoefficientAxes Axes(const toml::table& t) const {
    const std::string a = t["axes"].value_or(std::string("body"));
    if (a == "body") return CoefficientAxes::kBody;
    if (a == "stability") return CoefficientAxes::kStability;
    throw InputError(Where(*t.get("axes")), "axes = '" + a + "' is unknown",
                     "Use \"body\" (CX CY CZ Cl Cm Cn) or \"stability\" (CD CY CL Cl_s Cm Cn_s)");
  }
};

void ReadInputs(const Reader& r, const toml::table& config, Aircraft* ac) {
  const toml::table* inputs = config["inputs"].as_table();
  if (!inputs) return;
  for (const auto& [key, node] : *inputs) {
    const std::string name(key.str());
    if (!FindChannel(name))
      throw InputError(r.Where(node), "input '" + name + "' is not a canonical channel",
                       "Use a name of schemas/channels.md");
    const toml::table* e = node.as_table();
    if (!e) throw InputError(r.Where(node), "input '" + name + "' must be a table");
    const int i = ac->AddInput(name, 0.0);
    if (e->contains("default")) ac->default_inputs[i] = r.Number(*e, "default", name);
    if (e->contains("min")) ac->input_min[i] = r.Number(*e, "min", name);
    if (e->contains("max")) ac->input_max[i] = r.Number(*e, "max", name);
    if (!(ac->input_min[i] <= ac->input_max[i]))
      throw InputError(r.Where(node), "input '" + name + "' has min > max");
  }
}

void ReadMass(const Reader& r, const toml::table& config, Aircraft* ac, bool* cg_from_model) {
  const toml::table& m = r.Table(config, "mass", "");
  *cg_from_model = false;
  if (m.contains("daveml")) {
    Aircraft scratch;  // mass models see only constants
    auto model = r.DaveMl(m, "[mass]");
    const std::vector<std::string> names = {"totalMass",
                                            "bodyMomentOfInertia_Roll",
                                            "bodyMomentOfInertia_Pitch",
                                            "bodyMomentOfInertia_Yaw",
                                            "bodyProductOfInertia_ZX",
                                            "bodyProductOfInertia_XY",
                                            "bodyProductOfInertia_YZ"};
    std::vector<InputBinding> bindings = r.Bindings(m, "[mass.inputs]");
    for (const InputBinding& b : bindings)
      if (!b.source.empty())
        throw InputError(r.path + " [mass.inputs]", "'" + b.model_input + "' must be a constant");
    const BoundModel bm = BindModel(model, bindings, names, r.path + " [mass]", &scratch);
    std::vector<double> in(model->num_inputs()), out(model->num_outputs());
    for (int i = 0; i < model->num_inputs(); ++i) in[i] = bm.sources[i].offset;
    model->Evaluate(in.data(), out.data());
    auto o = [&](int k) { return out[bm.outputs[k]]; };
    ac->mass = MassProperties::FromComponents(o(0), o(1), o(2), o(3), o(4), o(5), o(6));
    const int cx = model->OutputIndex("bodyPositionOfCmWrtMrc_X");
    const int cy = model->OutputIndex("bodyPositionOfCmWrtMrc_Y");
    const int cz = model->OutputIndex("bodyPositionOfCmWrtMrc_Z");
    if (cx >= 0 && cy >= 0 && cz >= 0) {
      ac->geometry.aero_reference_rel_cg_m = -Eigen::Vector3d(out[cx], out[cy], out[cz]);
      *cg_from_model = true;
    }
  } else {
    ac->mass = MassProperties::FromComponents(
        r.PositiveNumber(m, "mass_kg", "[mass]"), r.PositiveNumber(m, "ixx_kg_m2", "[mass]"),
        r.PositiveNumber(m, "iyy_kg_m2", "[mass]"), r.PositiveNumber(m, "izz_kg_m2", "[mass]"),
        m["ixz_kg_m2"].value_or(0.0), m["ixy_kg_m2"].value_or(0.0), m["iyz_kg_m2"].value_or(0.0));
  }
  if (!(ac->mass.mass_kg > 0.0) || ac->mass.inertia_body.determinant() <= 0.0 ||
      !ac->mass.inertia_body.allFinite())
    throw InputError(r.path + " [mass]", "mass must be > 0 and the inertia tensor positive",
                     "Check the moments and products of inertia");
}

void ReadEngine(const Reader& r, const toml::table& config, Aircraft* ac) {
  const toml::table* e = config["engine"].as_table();
  if (!e) return;
  const std::string kind = (*e)["kind"].value_or(std::string("daveml"));
  ac->engine_scale = (*e)["scale"].value_or(1.0);
  if (!(ac->engine_scale > 0.0 && ac->engine_scale <= 1.0))
    throw InputError(r.path + " [engine]", "scale (K_e) must be in (0, 1]");
  if (kind == "none") return;
  if (kind == "daveml") {
    ac->engine.kind = EngineModel::Kind::kModel;
    ac->engine.model = BindModel(r.DaveMl(*e, "[engine]"), r.Bindings(*e, "[engine.inputs]"),
                                 r.Strings(*e, "outputs", 6, "[engine]"), r.path + " [engine]", ac);
    ac->engine.model_reference_rel_cg_m =
        r.Vector3(*e, "reference_rel_cg_m", Eigen::Vector3d::Zero());
  } else if (kind == "measured_thrust") {
    ac->engine.kind = EngineModel::Kind::kMeasuredThrust;
    ac->engine.thrust_input = ac->AddInput("thrust", 0.0);
    ac->engine.thrust_axis_body = r.Vector3(*e, "thrust_axis_body", Eigen::Vector3d::UnitX());
    if (std::abs(ac->engine.thrust_axis_body.norm() - 1.0) > 1e-6)
      throw InputError(r.path + " [engine]", "thrust_axis_body must be a unit vector");
    ac->engine.thrust_point_rel_cg_m =
        r.Vector3(*e, "thrust_point_rel_cg_m", Eigen::Vector3d::Zero());
  } else {
    throw InputError(r.path + " [engine]", "kind = '" + kind + "' is unknown",
                     "Use \"daveml\", \"measured_thrust\" or \"none\"");
  }
}

}  // namespace

Aircraft AircraftFromToml(const toml::table& config, const std::string& path) {
  Reader r{path, fs::path(path).parent_path()};
  Aircraft ac;
  ac.source = path;
  ac.name = config["name"].value_or(fs::path(path).stem().string());
  const toml::table& g = r.Table(config, "geometry", "");
  ac.geometry.wing_area_m2 = r.PositiveNumber(g, "wing_area_m2", "[geometry]");
  ac.geometry.span_m = r.PositiveNumber(g, "span_m", "[geometry]");
  ac.geometry.chord_m = r.PositiveNumber(g, "chord_m", "[geometry]");
  ReadInputs(r, config, &ac);
  bool cg_from_model = false;
  ReadMass(r, config, &ac, &cg_from_model);
  if (g.contains("aero_reference_rel_cg_m")) {
    if (cg_from_model)
      throw InputError(r.Where(*g.get("aero_reference_rel_cg_m")),
                       "the mass model already places the CG relative to the moment reference",
                       "Remove aero_reference_rel_cg_m or the mass model's CG outputs");
    ac.geometry.aero_reference_rel_cg_m =
        r.Vector3(g, "aero_reference_rel_cg_m", Eigen::Vector3d::Zero());
  }
  const toml::table& b = r.Table(config, "baseline", "");
  const std::string kind = b["kind"].value_or(std::string("daveml"));
  if (kind == "none") {
    // A null baseline: the increment (a linear-derivative model, say) is
    // the whole aerodynamic model.
    for (const char* key : {"daveml", "outputs", "inputs"})
      if (b.contains(key))
        throw InputError(r.Where(*b.get(key)), std::string("'") + key + "' with kind = \"none\"",
                         "A null baseline has no model: remove the key or use kind = \"daveml\"");
    ac.baseline_axes = CoefficientAxes::kBody;
    ac.baseline = BindModel(std::make_shared<NullCoefficientModel>(), {},
                            {"CX", "CY", "CZ", "Cl", "Cm", "Cn"}, path + " [baseline]", &ac);
  } else if (kind == "daveml") {
    ac.baseline_axes = r.Axes(b);
    ac.baseline = BindModel(r.DaveMl(b, "[baseline]"), r.Bindings(b, "[baseline.inputs]"),
                            r.Strings(b, "outputs", 6, "[baseline]"), path + " [baseline]", &ac);
  } else {
    throw InputError(r.Where(*b.get("kind")), "kind = '" + kind + "' is unknown",
                     "Use \"daveml\" (a DAVE-ML model) or \"none\" (a null baseline)");
  }
  ReadEngine(r, config, &ac);
  if (const toml::node* n = config.get("atmosphere")) {
    const toml::table* a = n->as_table();
    if (!a) throw InputError(r.Where(*n), "[atmosphere] must be a table");
    for (const auto& [key, node] : *a)
      if (key.str() != "density_kg_m3")
        throw InputError(r.Where(node),
                         "unknown key '" + std::string(key.str()) + "' in [atmosphere]",
                         "Known: density_kg_m3 (a fixed air density); for a measured density "
                         "list a \"density\" input in [inputs]");
    if (a->contains("density_kg_m3")) {
      if (ac.density_input >= 0)
        throw InputError(r.Where(*a->get("density_kg_m3")),
                         "density_kg_m3 given and a measured \"density\" input too",
                         "Keep one: the fixed density or the density channel");
      ac.fixed_density_kg_m3 = r.PositiveNumber(*a, "density_kg_m3", "[atmosphere]");
    }
  }
  if (config.contains("gravity_mps2"))
    ac.gravity_mps2 = r.PositiveNumber(config, "gravity_mps2", "");
  return ac;
}

Aircraft LoadAircraftConfig(const std::string& path) {
  return AircraftFromToml(ParseTomlFile(path), path);
}

}  // namespace aeroid
