// Gains files (JSON, nlohmann_json): controller_to_json / controller_from_json and
// apply_gains_file. The shape is the `controller` object of `uchosma-verify --json`.
#include "uchosma/problem/gains_json.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "problem/detail.hpp"
#include "uchosma/controllers/uchosma.hpp"
#include "uchosma/problem/problem_file.hpp"
#include "uchosma/theory/alpha.hpp"
#include "uchosma/theory/fixed_time.hpp"

namespace uchosma {

namespace {

using nlohmann::json;
using problem_detail::format_number;
using problem_detail::suggestion;

bool close_rel(double a, double b, double tol) {
  return std::abs(a - b) <= tol * std::max(std::abs(a), std::abs(b));
}

std::string json_type(const json& j) { return j.type_name(); }

/// A gains-file error before it gets its path prefix.
struct JsonError {
  std::string key;
  std::string reason;
};

bool has_key(const ControllerKindInfo& info, const std::string& key) {
  return std::any_of(info.parameters.begin(), info.parameters.end(),
                     [&](const ControllerParameterInfo& p) { return p.key == key; });
}

/// Reads one controller object; returns false and fills `err` on failure.
bool read_controller(const json& j, int n, ControllerSpec* out, JsonError* err) {
  auto fail = [&](std::string key, std::string reason) {
    *err = {std::move(key), std::move(reason)};
    return false;
  };
  if (!j.is_object()) return fail("", "expected a controller object, got " + json_type(j));
  if (!j.contains("kind")) return fail("kind", "missing required key (the controller law)");
  if (!j["kind"].is_string()) return fail("kind", "expected a string, got " + json_type(j["kind"]));
  ControllerSpec spec;
  spec.kind = j["kind"].get<std::string>();
  const ControllerKindInfo* info = find_controller_kind(spec.kind);
  if (!info) {
    std::vector<std::string> kinds;
    for (const auto& k : controller_registry()) kinds.push_back(k.kind);
    return fail("kind", "unknown controller kind '" + spec.kind + "'" +
                            suggestion(spec.kind, kinds, "kinds"));
  }
  std::vector<std::string> known{"kind", "variant", "n", "phi2"};
  for (const auto& p : info->parameters) known.push_back(p.key);
  for (const auto& [key, value] : j.items()) {
    if (std::find(known.begin(), known.end(), key) == known.end()) {
      return fail(key, "unknown key" + suggestion(key, known));
    }
  }
  if (j.contains("n")) {
    const json& jn = j["n"];
    if (!jn.is_number_integer()) return fail("n", "expected an integer, got " + json_type(jn));
    if (jn.get<long long>() != n) {
      return fail("n", "the gains are for order " + std::to_string(jn.get<long long>()) +
                           " but the loop has order " + std::to_string(n));
    }
  }
  for (const char* key : {"variant", "phi2"}) {
    if (!j.contains(key)) continue;
    if (!j[key].is_string()) return fail(key, "expected a string, got " + json_type(j[key]));
    (std::string(key) == "variant" ? spec.variant : spec.phi2) = j[key].get<std::string>();
  }
  for (const auto& [key, value] : j.items()) {
    if (key == "kind" || key == "variant" || key == "n" || key == "phi2") continue;
    std::vector<double> v;
    if (value.is_number()) {
      v.push_back(value.get<double>());
    } else if (value.is_array()) {
      for (std::size_t i = 0; i < value.size(); ++i) {
        if (!value[i].is_number()) {
          return fail(key, "entry " + std::to_string(i + 1) + ": expected a number, got " +
                               json_type(value[i]));
        }
        v.push_back(value[i].get<double>());
      }
      if (v.empty()) return fail(key, "must not be an empty array");
    } else {
      return fail(key, "expected a number or an array of numbers, got " + json_type(value));
    }
    for (std::size_t i = 0; i < v.size(); ++i) {
      if (!std::isfinite(v[i])) {
        return fail(key, "entry " + std::to_string(i + 1) + ": not finite");
      }
    }
    spec.params[key] = std::move(v);
  }

  // alpha (and beta, variant fixed_time): the list α_1..α_n as written by controller_to_json,
  // or the scalar α = α_n; a list that is not the recursion of eq. (13) is read as alphas.
  for (const auto& [one, all] : {std::pair<std::string, std::string>{"alpha", "alphas"}, {"beta", "betas"}}) {
    auto it = spec.params.find(one);
    if (it == spec.params.end() || it->second.size() <= 1 || !has_key(*info, all)) continue;
    const std::vector<double> list = it->second;
    if (static_cast<int>(list.size()) != n) {
      return fail(one, "expected " + std::to_string(n) + " exponents [" + one + "_1.." + one + "_n] or one "
                       "number " + one + ", got " + std::to_string(list.size()));
    }
    if (spec.params.count(all)) return fail(all, "give either " + one + " or " + all + ", not both");
    bool recursion = false;
    try {
      const std::vector<double> rec = one == "alpha" ? alpha_recursion(n, list.back()) : beta_recursion(n, list.back());
      recursion = true;
      for (int i = 0; i < n; ++i) recursion = recursion && close_rel(rec[i], list[i], 1e-9);
    } catch (const std::invalid_argument& e) {
      if (one == "alpha") return fail("alpha", std::string("alpha_n: ") + e.what());
      recursion = false;  // β_n outside (1, β_max): explicit betas, whose checks say why
    }
    spec.params.erase(it);
    if (recursion) {
      spec.params[one] = {list.back()};
    } else {
      spec.params[all] = list;
    }
  }

  // chi and eta together: redundant, so they must agree (χ_i = η_i k_i); η is kept.
  if (spec.params.count("chi") && spec.params.count("eta")) {
    const auto& chi = spec.params["chi"];
    const auto& eta = spec.params["eta"];
    auto kit = spec.params.find("k");
    if (kit == spec.params.end()) return fail("chi", "chi and eta given but no k to relate them");
    const auto& k = kit->second;
    if (chi.size() != eta.size() || chi.size() != k.size()) {
      return fail("chi", "chi, eta and k must have the same length (" + std::to_string(chi.size()) +
                             ", " + std::to_string(eta.size()) + ", " + std::to_string(k.size()) +
                             ")");
    }
    for (std::size_t i = 0; i < chi.size(); ++i) {
      if (!close_rel(chi[i], eta[i] * k[i], 1e-9)) {
        return fail("chi", "entry " + std::to_string(i + 1) + ": chi = " + format_number(chi[i]) +
                               " disagrees with eta * k = " + format_number(eta[i] * k[i]) +
                               " (give one of them, or both consistent within 1e-9)");
      }
    }
    spec.params.erase("chi");
  }

  try {
    const auto c = make_controller(spec, n);
    if (!c) return fail("kind", "the controller registry returned no controller");
  } catch (const ControllerSpecError& e) {
    std::string reason = e.what();
    if (!e.key().empty() && reason.rfind(e.key() + ": ", 0) == 0) {
      reason = reason.substr(e.key().size() + 2);
    }
    return fail(e.key(), reason);
  } catch (const std::exception& e) {
    return fail("", e.what());
  }
  *out = std::move(spec);
  return true;
}

std::string join_key(const std::string& prefix, const std::string& key) {
  if (prefix.empty()) return key;
  if (key.empty()) return prefix;
  return prefix + "." + key;
}

}  // namespace

json controller_to_json(const ControllerSpec& spec, int n) {
  json j;
  j["kind"] = spec.kind;
  if (spec.kind == "uchosma") {
    const UchosmaGains g = uchosma_gains_from_spec(spec, n);
    j["variant"] = std::string(to_string(g.nominal.variant));
    j["n"] = n;
    j["alpha"] = g.nominal.alpha;
    j["k"] = g.nominal.k;
    j["chi"] = g.chi();
    j["eta"] = g.nominal.eta;
    j["lambda"] = {g.sta.lambda1, g.sta.lambda2};
    j["mu"] = {g.sta.mu1, g.sta.mu2};
    if (g.nominal.fixed_time()) {  // the high-degree part, and no Δ0 (docs/theory.md §13)
      j["k_inf"] = g.nominal.k_inf;
      j["beta"] = g.nominal.beta;
    } else {
      j["delta0"] = g.delta0;
    }
    if (g.integral_start != 0.0) j["integral_start"] = g.integral_start;
    if (g.sta.phi2 != Phi2Form::corrected) j["phi2"] = std::string(to_string(g.sta.phi2));
    return j;
  }
  // Validate like the uchosma branch does, so both throw for an unusable spec.
  (void)make_controller(spec, n);
  if (!spec.variant.empty()) j["variant"] = spec.variant;
  j["n"] = n;
  if (!spec.phi2.empty()) j["phi2"] = spec.phi2;
  for (const auto& [key, values] : spec.params) {
    if (values.size() == 1) {
      j[key] = values[0];
    } else {
      j[key] = values;
    }
  }
  return j;
}

ControllerSpec controller_from_json(const json& j, int n, std::string* error) {
  ControllerSpec spec;
  JsonError err;
  if (read_controller(j, n, &spec, &err)) {
    if (error) error->clear();
    return spec;
  }
  if (error) *error = err.key.empty() ? err.reason : err.key + ": " + err.reason;
  ControllerSpec empty;
  empty.kind.clear();
  return empty;
}

void apply_gains_file(Problem& problem, const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ProblemError(file, 0, 0, "", "cannot open the gains file");
  std::ostringstream buf;
  buf << in.rdbuf();
  const std::string text = buf.str();

  json root;
  try {
    root = json::parse(text);
  } catch (const json::parse_error& e) {
    // e.byte is the 1-based offset of the character where parsing stopped.
    int line = 1, column = 1;
    const std::size_t end = std::min<std::size_t>(e.byte > 0 ? e.byte - 1 : 0, text.size());
    for (std::size_t i = 0; i < end; ++i) {
      if (text[i] == '\n') {
        ++line;
        column = 1;
      } else {
        ++column;
      }
    }
    throw ProblemError(file, line, column, "", std::string("JSON syntax error: ") + e.what());
  } catch (const json::exception& e) {
    // e.g. out_of_range 406 for a number that overflows a double ("1e999"): still bad input.
    throw ProblemError(file, 0, 0, "", std::string("JSON error: ") + e.what());
  }
  apply_gains(problem, root, file);
}

void apply_gains(Problem& problem, const nlohmann::json& root, const std::filesystem::path& file) {
  if (!problem.plant) {
    throw ProblemError(file, 0, 0, "", "the problem has no plant to apply the gains to");
  }
  const auto loops = problem.plant->loops();
  const std::size_t nl = loops.size();

  // Where the controller objects are, and the key prefix that names them in messages.
  std::vector<std::pair<const json*, std::string>> objects;
  bool one_for_all = false;
  if (!root.is_object()) {
    throw ProblemError(file, 0, 0, "", "expected a JSON object, got " + json_type(root));
  }
  auto take_list = [&](const json& list, const std::string& name, const char* member) {
    if (!list.is_array()) {
      throw ProblemError(file, 0, 0, name, "expected an array, got " + json_type(list));
    }
    if (list.size() != nl) {
      throw ProblemError(file, 0, 0, name,
                         "expected " + std::to_string(nl) + " controllers (one per loop of plant '" +
                             problem.plant_spec.kind + "'), got " + std::to_string(list.size()));
    }
    for (std::size_t i = 0; i < list.size(); ++i) {
      const std::string path = name + "[" + std::to_string(i) + "]";
      if (member) {
        if (!list[i].is_object() || !list[i].contains(member)) {
          throw ProblemError(file, 0, 0, path, std::string("missing '") + member + "' object");
        }
        objects.emplace_back(&list[i][member], path + "." + member);
      } else {
        objects.emplace_back(&list[i], path);
      }
    }
  };
  if (root.contains("controllers")) {
    take_list(root["controllers"], "controllers", nullptr);
  } else if (root.contains("loops") && root["loops"].is_array() && !root.contains("kind")) {
    take_list(root["loops"], "loops", "controller");  // a whole `uchosma-verify --json` output
  } else if (root.contains("controller")) {
    objects.emplace_back(&root["controller"], "controller");
    one_for_all = true;
  } else if (root.contains("kind")) {
    objects.emplace_back(&root, "");
    one_for_all = true;
  } else {
    std::vector<std::string> keys;
    for (const auto& [key, value] : root.items()) keys.push_back(key);
    std::string hint;
    for (const auto& key : keys) {
      const std::string s = suggestion(key, {"controller", "controllers", "kind"});
      if (s.rfind("; did you mean", 0) == 0) {
        hint = " ('" + key + "'" + s.substr(1) + ")";
        break;
      }
    }
    throw ProblemError(file, 0, 0, "",
                       "expected a controller object with \"kind\", {\"controller\": {...}} or "
                       "{\"controllers\": [...]}" + hint);
  }

  std::vector<ControllerSpec> specs;
  for (std::size_t l = 0; l < nl; ++l) {
    const auto& [obj, path] = objects[one_for_all ? 0 : l];
    ControllerSpec spec;
    JsonError err;
    if (!read_controller(*obj, loops[l].order, &spec, &err)) {
      std::string reason = err.reason;
      if (nl > 1) reason += " (loop '" + loops[l].name + "', order " + std::to_string(loops[l].order) + ")";
      throw ProblemError(file, 0, 0, join_key(path, err.key), reason);
    }
    specs.push_back(std::move(spec));
  }

  // The initial conditions of the scenario were checked against the controllers' augmented
  // dimension ((z1, z2) for the first-order super-twisting laws); the new ones must keep it.
  if (!problem.scenario.ic_box.empty() || !problem.scenario.ics.empty()) {
    for (std::size_t l = 0; l < nl && l < problem.controllers.size(); ++l) {
      const int before = make_controller(problem.controllers[l], loops[l].order)->augmented_dim();
      const int after = make_controller(specs[l], loops[l].order)->augmented_dim();
      if (before != after) {
        throw ProblemError(file, 0, 0, join_key(objects[one_for_all ? 0 : l].second, "kind"),
                           "controller '" + specs[l].kind +
                               "' changes the dimension of the problem's initial conditions");
      }
    }
  }
  problem.controllers = std::move(specs);
}

}  // namespace uchosma
