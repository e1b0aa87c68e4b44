// Problem files (TOML, toml++): the schema is documented in problems/README.md. Each section is
// read by one function of ProblemReader; every key is checked for name, type, finiteness, range
// and length, and the plant and controllers are validated by their registries, whose errors are
// mapped back to the key's line:column.
#include "uchosma/problem/problem_file.hpp"

#include <toml++/toml.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>
#include <variant>

#include "problem/detail.hpp"
#include "problem/toml_table.hpp"
#include "uchosma/problem/comparison.hpp"
#include "uchosma/controllers/super_twisting_law.hpp"
#include "uchosma/expr/expression.hpp"

namespace uchosma {

namespace {

std::string format_message(const std::filesystem::path& file, int line, int column,
                           const std::string& key, const std::string& reason) {
  std::string m = file.string();
  if (line > 0) {
    m += ":" + std::to_string(line);
    if (column > 0) m += ":" + std::to_string(column);
  }
  if (!m.empty()) m += ": ";  // a problem built in code has no file
  if (!key.empty()) m += key + ": ";
  m += reason;
  return m;
}

}  // namespace

ProblemError::ProblemError(std::filesystem::path file, int line, int column, std::string key,
                           std::string reason)
    : std::runtime_error(format_message(file, line, column, key, reason)),
      file_(std::move(file)),
      line_(line),
      column_(column),
      key_(std::move(key)),
      reason_(std::move(reason)) {}

namespace {

using problem_detail::format_number;
using problem_detail::Pos;
using problem_detail::pos_of;
using problem_detail::suggestion;
using problem_detail::TomlTable;

/// Largest number of initial conditions a scenario may expand to.
constexpr double kMaxInitialConditions = 1e7;

/// The registry's message without its "key: " prefix (the key is reported separately).
std::string strip_prefix(const std::string& what, const std::string& prefix) {
  if (!prefix.empty() && what.rfind(prefix + ": ", 0) == 0) return what.substr(prefix.size() + 2);
  return what;
}

std::vector<std::string> controller_kind_names() {
  std::vector<std::string> out;
  for (const auto& k : controller_registry()) out.push_back(k.kind);
  return out;
}
std::vector<std::string> plant_kind_names() {
  std::vector<std::string> out;
  for (const auto& k : plant_registry()) out.push_back(k.kind);
  return out;
}
std::vector<std::string> parameter_keys(const ControllerKindInfo& info) {
  std::vector<std::string> out;
  for (const auto& p : info.parameters) out.push_back(p.key);
  return out;
}

/// Where a controller key of one loop's effective spec was written.
struct KeyOrigin {
  std::string path;  ///< dotted key ("controller.k" or "controller.yaw.k")
  Pos pos;
  const TomlTable* table = nullptr;  ///< the table it was read from
  std::string key;                   ///< the key within that table
};

class ProblemReader {
 public:
  ProblemReader(std::filesystem::path file, const toml::table& root)
      : file_(std::move(file)), root_(file_, root, "") {}

  Problem read() {
    root_.check_keys({"name", "plant", "disturbance", "reference", "controller", "compare",
                      "scenario", "simulation", "tuning"});
    p_.file = file_;
    p_.name = root_.required_string("name");
    read_plant();
    read_controllers();
    read_compare();
    read_scenario();
    read_simulation();
    read_tuning();
    if (p_.disturbance.Delta_estimate) {  // what the estimate needs (ScenarioRate, verifier.hpp)
      if (!p_.plant->has_lumped_rate())
        disturbance_t_->fail("Delta", "\"estimate\" needs the rate of the lumped disturbance, and " +
                                          p_.plant->lumped_rate_unavailable() + "; give a number");
    }
    if (!p_.disturbance.Delta_box.empty()) read_delta_box();
    // The checks every producer of a Problem passes (problem.hpp); the reader's own, above, have
    // already said where in the file a value is wrong.
    complete_problem(p_);
    return std::move(p_);
  }

 private:
  // Delta_box against the plant (one row per physical state) and its input bound; Delta =
  // "bound" takes the interval bound (plants/lumped_rate.hpp) as Delta.
  void read_delta_box() {
    const TomlTable& d = *disturbance_t_;
    DisturbanceSettings& ds = p_.disturbance;
    const int n = p_.plant->state_dim();
    if (static_cast<int>(ds.Delta_box.size()) != n)
      d.fail("Delta_box", "expected " + std::to_string(n) + " rows [lo, hi], one per physical state (" +
                              join(p_.plant->state_names()) + "), got " + std::to_string(ds.Delta_box.size()));
    if (!delta_u_max_given_) {
      if (!(p_.tuning.u_max > 0.0))
        d.fail("Delta_box", "needs the input bound: give Delta_u_max, or tuning.u_max");
      ds.Delta_u_max = p_.tuning.u_max;
    }
    if (!ds.Delta_bound) return;
    RateBox box;
    box.x = ds.Delta_box;
    box.t_hi = p_.scenario.horizon;
    box.u_max = ds.Delta_u_max;
    std::string why;
    const std::optional<RateBoxBound> b = lumped_rate_box_bound(p_.plant->lumped_rate_slot(), box, &why);
    if (!b) d.fail("Delta", "\"bound\": no interval bound of |dF/dt| over Delta_box: " + why + "; give a number");
    ds.Delta = b->bound;
  }

  static std::string join(const std::vector<std::string>& names) {
    std::string out;
    for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
    return out;
  }

  [[noreturn]] void fail_missing_table(const std::string& name, const std::string& why) const {
    throw ProblemError(file_, 0, 0, name, "missing required table [" + name + "]: " + why);
  }

  // ---- [plant], [disturbance], [reference] ---------------------------------------------------
  void read_plant() {
    plant_t_ = root_.subtable("plant");
    if (!plant_t_) fail_missing_table("plant", "it needs at least `kind`");
    const TomlTable& t = *plant_t_;
    PlantSpec& spec = p_.plant_spec;
    spec.kind = t.required_string("kind");
    const PlantKindInfo* info = find_plant_kind(spec.kind);
    if (!info) {
      t.fail("kind", "unknown plant kind '" + spec.kind + "'" +
                         suggestion(spec.kind, plant_kind_names(), "kinds"));
    }
    std::vector<std::string> known{"kind"};
    for (const auto& prm : info->parameters) known.push_back(prm.key);
    t.check_keys(known);
    for (auto&& [k, v] : t.table()) {
      const std::string key(k.str());
      if (key == "kind") continue;
      if (v.is_string()) {
        spec.params[key] = *v.value<std::string>();
      } else if (v.is_number()) {
        spec.params[key] = *t.number(key);
      } else if (v.is_array() && !v.as_array()->empty() && v.as_array()->front().is_string()) {
        spec.params[key] = *t.strings(key);
      } else if (v.is_array()) {
        spec.params[key] = *t.numbers(key, false);
      } else {
        t.fail(key, "expected a number, a string or an array of numbers or strings, got " +
                        problem_detail::type_name(v));
      }
    }
    for (const auto& prm : info->parameters) {
      if (prm.required && !t.has(prm.key)) t.fail_missing(prm.key, prm.meaning);
    }

    disturbance_t_ = root_.subtable("disturbance");
    if (disturbance_t_) {
      const TomlTable& d = *disturbance_t_;
      d.check_keys({"d", "Delta", "Delta_margin", "Delta_box", "Delta_u_max"});
      if (auto s = d.string("d")) {
        if (s->empty()) d.fail("d", "must not be empty (write \"0\" for no disturbance)");
        p_.disturbance.d = *s;
      }
      const toml::node* Dn = d.node("Delta");
      if (Dn && Dn->is_string()) {
        const std::string s = *d.string("Delta");
        if (s != "estimate" && s != "bound")
          d.fail("Delta", "must be a number >= 0, \"estimate\" (the scenario's observed rate times Delta_margin) "
                          "or \"bound\" (the interval bound over Delta_box), got \"" + s + "\"");
        (s == "estimate" ? p_.disturbance.Delta_estimate : p_.disturbance.Delta_bound) = true;
        delta_given_ = true;
      } else if (auto D = d.number("Delta")) {
        if (*D < 0) d.fail("Delta", "must be >= 0, got " + format_number(*D));
        p_.disturbance.Delta = *D;
        delta_given_ = true;
      }
      if (auto m = d.number("Delta_margin")) {
        if (!p_.disturbance.Delta_estimate)
          d.fail("Delta_margin", "is only used with Delta = \"estimate\"");
        if (!(*m > 1.0))
          d.fail("Delta_margin", "must be > 1 (the factor over the observed rate), got " + format_number(*m));
        p_.disturbance.Delta_margin = *m;
      }
      if (auto box = d.number_rows("Delta_box")) {
        for (std::size_t i = 0; i < box->size(); ++i) {
          const auto& row = (*box)[i];
          if (row.size() != 2)
            d.fail_at(d.element_pos("Delta_box", i), d.key_path("Delta_box"),
                      "entry " + std::to_string(i + 1) + ": expected [lo, hi], got " + std::to_string(row.size()) +
                          " numbers");
          if (row[0] > row[1])
            d.fail_at(d.element_pos("Delta_box", i), d.key_path("Delta_box"),
                      "entry " + std::to_string(i + 1) + ": lo > hi (" + format_number(row[0]) + " > " +
                          format_number(row[1]) + ")");
          p_.disturbance.Delta_box.emplace_back(row[0], row[1]);
        }
        if (box->empty()) d.fail("Delta_box", "must not be empty (one [lo, hi] row per state)");
      }
      if (auto u = d.number("Delta_u_max")) {
        if (p_.disturbance.Delta_box.empty()) d.fail("Delta_u_max", "is only used with Delta_box");
        if (!(*u >= 0.0)) d.fail("Delta_u_max", "must be >= 0, got " + format_number(*u));
        p_.disturbance.Delta_u_max = *u;
        delta_u_max_given_ = true;
      }
      if (p_.disturbance.Delta_bound && p_.disturbance.Delta_box.empty())
        d.fail("Delta", "\"bound\" needs Delta_box (the box of states the bound is taken over)");
    }
    spec.disturbance = p_.disturbance.d;

    reference_t_ = root_.subtable("reference");
    if (reference_t_) {
      const TomlTable& r = *reference_t_;
      r.check_keys({"r"});
      auto list = r.strings("r");
      if (!list) r.fail_missing("r", "the reference and its derivatives [r, r', ..., r^(n)]");
      if (list->empty()) r.fail("r", "must not be empty");
      for (std::size_t i = 0; i < list->size(); ++i) {
        if ((*list)[i].empty()) {
          r.fail_at(r.element_pos("r", i), "reference.r", "entry " + std::to_string(i + 1) + " is empty");
        }
      }
      spec.reference = *list;
    }

    try {
      p_.plant = make_plant(spec);
    } catch (const PlantSpecError& e) {
      fail_plant_key(e.section(), e.key(), strip_prefix(e.what(), e.section() + "." + e.key()), e.index());
    } catch (const ExpressionError& e) {
      t.fail("kind", std::string("expression error: ") + e.what());
    } catch (const std::exception& e) {
      t.fail("kind", std::string("cannot build plant '") + spec.kind + "': " + e.what());
    }
    if (!p_.plant) t.fail("kind", "the plant registry returned no plant");
    loops_ = p_.plant->loops();
    check_constant_expressions();

    // r, r', ..., r^(n): n + 1 expressions for a single loop of order n.
    if (!spec.reference.empty() && loops_.size() == 1) {
      const std::size_t want = static_cast<std::size_t>(loops_[0].order) + 1;
      if (spec.reference.size() != want) {
        reference_t_->fail("r", "expected " + std::to_string(want) +
                                    " expressions [r, r', ..., r^(" +
                                    std::to_string(loops_[0].order) + ")] for a loop of order " +
                                    std::to_string(loops_[0].order) + ", got " +
                                    std::to_string(spec.reference.size()));
      }
    }
  }

  /// An expression that uses no variable is a number fixed by the file: when it is not finite
  /// (e.g. "1/0", "0/0", "log(-1)") every run would diverge at t = 0, so it is bad input, and so
  /// is a constant input gain g = 0 of a chain (u = g^-1 (...) does not exist). Non-finite values
  /// that appear only during a run (g = "t > 1 ? 0 : 1", f = "1/x1") are the `diverged` outcome
  /// of that run (README.md, Reliability).
  void check_constant_expressions() const {
    auto check = [&](const TomlTable& table, const std::string& key, const std::string& text) {
      std::optional<Expression> e;
      try {
        e.emplace(text, p_.plant->state_dim());
      } catch (const std::exception&) {
        return;  // not an expression of this plant (e.g. a name such as "chain")
      }
      if (e->depends_on_state() || e->depends_on_time()) return;
      const double v = e->at_time(0.0);
      if (!std::isfinite(v))
        table.fail(key, "'" + text + "' is a constant that is not finite (" + format_number(v) + ")");
      if (key == "g" && p_.plant_spec.kind == "chain" && v == 0.0)
        table.fail(key, "'" + text + "' is the constant 0: the input has no effect (u = g^-1 (...))");
    };
    for (const auto& [key, value] : p_.plant_spec.params)
      if (const auto* text = std::get_if<std::string>(&value)) check(*plant_t_, key, *text);
    if (disturbance_t_ && disturbance_t_->has("d")) check(*disturbance_t_, "d", p_.disturbance.d);
  }

  /// A plant-registry error at its key, or at the entry `index` of that key's list.
  [[noreturn]] void fail_plant_key(const std::string& section, const std::string& key, const std::string& reason,
                                   const std::optional<std::size_t>& index) const {
    const std::optional<TomlTable>* table = section == "disturbance" ? &disturbance_t_
                                            : section == "reference" ? &reference_t_
                                                                     : &plant_t_;
    const std::string path = key.empty() ? section : section + "." + key;
    Pos p;
    if (*table) p = index ? (*table)->element_pos(key, *index) : (*table)->pos(key);
    throw ProblemError(file_, p.line, p.column, path, reason);
  }

  // ---- [controller] (and per-loop [controller.LOOP]) ----------------------------------------
  /// One loop's controller as read from a controller table: the spec and the law built from it.
  struct ReadController {
    ControllerSpec spec;
    std::unique_ptr<Controller> built;
  };

  void read_controllers() {
    controller_t_ = root_.subtable("controller");
    if (!controller_t_) fail_missing_table("controller", "it needs at least `kind`");
    std::vector<ReadController> read = read_controller_table(*controller_t_, std::nullopt);
    if (p_.plant->physical_initial_conditions()) ic_dim_ = p_.plant->state_dim();
    for (std::size_t l = 0; l < read.size(); ++l) {
      const LoopInfo& loop = loops_[l];
      ReadController& rc = read[l];
      if (rc.built->super_twisting() && !delta_given_) {
        const std::string why =
            "controller '" + rc.spec.kind +
            "' has a super-twisting part, and Theorem 1 / Lemma 1 need the declared bound "
            "Delta on |d/dt(f + g d)| (write Delta = 0 for an undisturbed plant)";
        if (disturbance_t_) disturbance_t_->fail_missing("Delta", why);
        throw ProblemError(file_, 0, 0, "disturbance.Delta", "missing required key: " + why);
      }
      // Initial conditions: every loop's chain coordinates, or the physical state once (below).
      ic_dim_ += (p_.plant->physical_initial_conditions() ? 0 : loop.order) + rc.built->augmented_dim();
      augmented_ += rc.built->augmented_dim();
      for (const auto& key : parameter_keys(*find_controller_kind(rc.spec.kind))) tunable_set_.insert(key);
      p_.controllers.push_back(std::move(rc.spec));
      controllers_.push_back(std::move(rc.built));
    }
    p_.file_controllers = p_.controllers;
  }

  /// Reads a controller table — [controller] or [compare.LABEL] — with its per-loop sub-tables
  /// into one spec per plant loop, checking every key and building every law (registry errors
  /// are mapped to the key's line:column). `default_kind` is the kind when neither the table nor
  /// a per-loop table names one ([compare.LABEL]: the LABEL); without it `kind` is required.
  std::vector<ReadController> read_controller_table(const TomlTable& base,
                                                    const std::optional<std::string>& default_kind) {
    std::vector<ReadController> out;
    std::vector<std::string> loop_names;
    for (const auto& l : loops_) loop_names.push_back(l.name);
    // Per-loop tables must name a loop of the plant.
    for (auto&& [k, v] : base.table()) {
      if (!v.is_table()) continue;
      const std::string key(k.str());
      if (std::find(loop_names.begin(), loop_names.end(), key) == loop_names.end()) {
        base.fail_at(pos_of(k.source()), base.key_path(key),
                     "a sub-table of [" + base.path() + "] must name a loop of plant '" +
                         p_.plant_spec.kind + "'" + suggestion(key, loop_names, "loops"));
      }
    }

    std::optional<std::string> base_kind = base.string("kind");
    const bool kind_written = base_kind.has_value();
    bool any_loop_kind = false;
    for (const auto& name : loop_names) {
      if (auto over = base.subtable(name); over && over->has("kind")) any_loop_kind = true;
    }
    // The default kind (a [compare.LABEL]'s LABEL) applies when no table names a kind.
    if (!base_kind && default_kind && !any_loop_kind) {
      if (!find_controller_kind(*default_kind)) {
        base.fail_at(base.pos(), base.path(),
                     "'" + *default_kind + "' is not a controller kind, so the table needs `kind`" +
                         suggestion(*default_kind, controller_kind_names(), "kinds"));
      }
      base_kind = default_kind;
    }
    if (kind_written) {
      check_kind(base, *base_kind);
    } else if (!base_kind) {
      for (const auto& name : loop_names) {
        const auto over = base.subtable(name);
        if (!over || !over->has("kind")) {
          base.fail_missing("kind", over ? "give it in [" + base.path() + "] or in [" + over->path() + "]"
                                         : "the controller law, e.g. \"uchosma\"");
        }
      }
    }
    // The base table's keys are checked against its own kind, or (when only the per-loop tables
    // name kinds) against every kind they use.
    {
      std::vector<std::string> known{"kind", "variant", "phi2"};
      std::set<std::string> kinds;
      if (base_kind) kinds.insert(*base_kind);
      for (const auto& name : loop_names) {
        if (auto over = base.subtable(name); over && over->has("kind") && !base_kind) {
          if (auto k = over->string("kind")) {
            check_kind(*over, *k);
            kinds.insert(*k);
          }
        }
      }
      for (const auto& k : kinds) {
        for (const auto& key : parameter_keys(*find_controller_kind(k))) known.push_back(key);
      }
      known.insert(known.end(), loop_names.begin(), loop_names.end());
      base.check_keys(known);
    }

    for (const auto& loop : loops_) {
      const std::optional<TomlTable> over = base.subtable(loop.name);
      std::string kind;
      bool inherit = true;
      if (over && over->has("kind")) {
        kind = *over->string("kind");
        check_kind(*over, kind);
        inherit = base_kind && *base_kind == kind;
      } else if (base_kind) {
        kind = *base_kind;
      } else {
        base.fail_missing("kind", over ? "give it in [" + base.path() + "] or in [" + over->path() + "]"
                                       : "the controller law, e.g. \"uchosma\"");
      }
      const ControllerKindInfo& info = *find_controller_kind(kind);

      ControllerSpec spec;
      spec.kind = kind;
      std::map<std::string, KeyOrigin> origin;
      origin["kind"] = over && over->has("kind")
                           ? KeyOrigin{over->key_path("kind"), over->pos("kind"), &*over, "kind"}
                           : KeyOrigin{base.key_path("kind"), base.pos("kind"), &base, "kind"};
      if (inherit) read_controller_keys(base, info, loop_names, spec, origin);
      if (over) {
        std::vector<std::string> known{"kind", "variant", "phi2"};
        for (const auto& key : parameter_keys(info)) known.push_back(key);
        over->check_keys(known);
        read_controller_keys(*over, info, {}, spec, origin);
      }

      std::unique_ptr<Controller> built;
      const std::string loop_note =
          loops_.size() > 1 ? " (loop '" + loop.name + "', order " + std::to_string(loop.order) + ")"
                            : "";
      try {
        built = make_controller(spec, loop.order);
      } catch (const ControllerSpecError& e) {
        const std::string reason = strip_prefix(e.what(), e.key()) + loop_note;
        const std::string& key = e.key();
        if (auto it = origin.find(key); it != origin.end()) {
          Pos p = it->second.pos;
          // Point at the offending element of a vector ("entry 2 = ... must be > 0").
          if (e.index() && it->second.table) p = it->second.table->element_pos(it->second.key, *e.index());
          throw ProblemError(file_, p.line, p.column, it->second.path, reason);
        }
        const TomlTable& t = over ? *over : base;
        throw ProblemError(file_, t.pos().line, t.pos().column, base.key_path(key), reason);
      } catch (const std::exception& e) {
        throw ProblemError(file_, base.pos().line, base.pos().column, base.path(),
                           std::string(e.what()) + loop_note);
      }
      if (!built) base.fail("kind", "the controller registry returned no controller" + loop_note);
      out.push_back({std::move(spec), std::move(built)});
    }
    return out;
  }

  // ---- [compare]: [compare.LABEL] tables read like [controller], and `kinds` ----------------
  void read_compare() {
    const std::optional<TomlTable> ct = root_.subtable("compare");
    if (!ct) return;
    const TomlTable& t = *ct;
    CompareSettings& c = p_.compare;
    c.present = true;
    // Tables in file order (toml++ keeps keys sorted, so order them by their source position).
    std::vector<std::pair<Pos, std::string>> labels;
    for (auto&& [k, v] : t.table()) {
      const std::string key(k.str());
      if (v.is_table()) {
        labels.push_back({pos_of(v), key});
      } else if (key != "kinds") {
        t.fail_at(pos_of(k.source()), t.key_path(key),
                  "unknown key; [compare] holds `kinds` and [compare.LABEL] tables (each read like "
                  "[controller])" + suggestion(key, {"kinds"}));
      }
    }
    std::sort(labels.begin(), labels.end(), [](const auto& a, const auto& b) {
      return std::pair(a.first.line, a.first.column) < std::pair(b.first.line, b.first.column);
    });
    std::vector<std::string> label_names;
    for (const auto& [pos, label] : labels) {
      const TomlTable table = *t.subtable(label);
      ComparisonEntry e;
      e.label = label;
      for (auto& rc : read_controller_table(table, label)) {
        const std::size_t l = e.controllers.size();
        if (rc.built->augmented_dim() != controllers_[l]->augmented_dim()) {
          table.fail_at(table.pos(), table.path(),
                        "controller '" + rc.spec.kind + "' takes " +
                            std::to_string(rc.built->augmented_dim()) +
                            " extra initial-condition coordinates but [controller] takes " +
                            std::to_string(controllers_[l]->augmented_dim()) +
                            ": the compared controllers must share the scenario's initial conditions");
        }
        e.controllers.push_back(std::move(rc.spec));
      }
      c.tables.push_back(std::move(e));
      label_names.push_back(label);
    }
    if (auto kinds = t.strings("kinds")) {
      std::set<std::string> seen;
      for (std::size_t i = 0; i < kinds->size(); ++i) {
        const std::string& name = (*kinds)[i];
        const std::string where = "entry " + std::to_string(i + 1) + ": ";
        if (!seen.insert(name).second) {
          t.fail_at(t.element_pos("kinds", i), t.key_path("kinds"), where + "'" + name + "' listed twice");
        }
        std::string why;
        std::optional<ComparisonEntry> e = resolve_comparison_name(p_, name, &why);
        if (!e) t.fail_at(t.element_pos("kinds", i), t.key_path("kinds"), where + why);
        c.entries.push_back(std::move(*e));
      }
    } else {
      c.entries = c.tables;
    }
  }

  void check_kind(const TomlTable& t, const std::string& kind) const {
    if (!find_controller_kind(kind)) {
      t.fail("kind", "unknown controller kind '" + kind + "'" +
                         suggestion(kind, controller_kind_names(), "kinds"));
    }
  }

  /// Reads kind-independent keys (variant, phi2) and the numeric parameters of one table into
  /// `spec`; a later table overrides an earlier one. eta/chi, alpha/alphas and beta/betas are
  /// each one parameter written two ways: setting either replaces both.
  void read_controller_keys(const TomlTable& t, const ControllerKindInfo& info,
                            const std::vector<std::string>& skip, ControllerSpec& spec,
                            std::map<std::string, KeyOrigin>& origin) const {
    if (auto v = t.string("variant")) {
      if (info.variants.empty()) {
        t.fail("variant", "controller kind '" + info.kind + "' has no variants");
      }
      if (std::find(info.variants.begin(), info.variants.end(), *v) == info.variants.end()) {
        t.fail("variant", "unknown variant '" + *v + "' of controller kind '" + info.kind + "'" +
                              suggestion(*v, info.variants, "variants"));
      }
      spec.variant = *v;
      origin["variant"] = {t.key_path("variant"), t.pos("variant"), &t, "variant"};
    }
    if (auto v = t.string("phi2")) {
      Phi2Form form;
      if (!parse_phi2_form(*v, &form)) {
        t.fail("phi2", "expected \"corrected\" or \"as_printed\", got \"" + *v + "\"");
      }
      spec.phi2 = *v;
      origin["phi2"] = {t.key_path("phi2"), t.pos("phi2"), &t, "phi2"};
    }
    for (const auto& [a, b] : {std::pair<std::string, std::string>{"eta", "chi"}, {"alpha", "alphas"},
                               {"beta", "betas"}}) {
      if (t.has(a) && t.has(b)) {
        t.fail(b, "give either " + a + " or " + b + ", not both");
      }
    }
    for (auto&& [k, v] : t.table()) {
      const std::string key(k.str());
      if (key == "kind" || key == "variant" || key == "phi2") continue;
      if (std::find(skip.begin(), skip.end(), key) != skip.end()) continue;
      auto values = t.numbers(key, true);
      for (const auto& [a, b] : {std::pair<std::string, std::string>{"eta", "chi"}, {"chi", "eta"},
                                 {"alpha", "alphas"}, {"alphas", "alpha"},
                                 {"beta", "betas"}, {"betas", "beta"}}) {
        if (key == a) {
          spec.params.erase(b);
          origin.erase(b);
        }
      }
      spec.params[key] = *values;
      origin[key] = {t.key_path(key), t.pos(key), &t, key};
    }
  }

  // ---- [scenario] ----------------------------------------------------------------------------
  std::string ic_description() const {
    std::string d = p_.plant->physical_initial_conditions()
                        ? "the physical state (" + problem_detail::join(p_.plant->state_names()) + ")"
                        : "the chain dimension " + std::to_string(ic_dim_ - augmented_);
    if (augmented_ > 0) {
      d += " plus " + std::to_string(augmented_) +
           " super-twisting coordinate: initial conditions are (z1, z2) of eq. 5";
    }
    return d;
  }

  void read_scenario() {
    ScenarioSettings& s = p_.scenario;
    scenario_t_ = root_.subtable("scenario");
    if (!scenario_t_) return;
    const TomlTable& t = *scenario_t_;
    t.check_keys({"ic_box", "grid", "ics", "horizon", "eps", "divergence_limit", "dwell", "measured_loops"});
    if (auto names = t.strings("measured_loops")) {
      std::string all;
      for (const auto& li : loops_) all += (all.empty() ? "" : ", ") + li.name;
      if (names->empty()) t.fail("measured_loops", "empty list: omit the key to measure every loop (" + all + ")");
      for (const auto& n : *names) {
        bool found = false;
        for (const auto& li : loops_) found = found || li.name == n;
        if (!found) t.fail("measured_loops", "'" + n + "' is not a loop of the plant (loops: " + all + ")");
        if (std::count(names->begin(), names->end(), n) > 1) t.fail("measured_loops", "'" + n + "' is listed twice");
      }
      if (p_.plant->input_dim() != static_cast<int>(loops_.size()))
        t.fail("measured_loops", "the plant has " + std::to_string(p_.plant->input_dim()) + " actuator inputs for " +
                                     std::to_string(loops_.size()) +
                                     " loops; measuring some loops needs one input per loop");
      s.measured_loops = *names;
    }
    if (auto h = t.number("horizon")) {
      if (*h <= 0) t.fail("horizon", "must be > 0, got " + format_number(*h));
      s.horizon = *h;
    }
    if (auto e = t.number("eps")) {
      if (*e <= 0) t.fail("eps", "must be > 0, got " + format_number(*e));
      s.eps = *e;
    }
    if (auto L = t.number("divergence_limit")) {
      if (*L <= 0) t.fail("divergence_limit", "must be > 0, got " + format_number(*L));
      s.divergence_limit = *L;
    }
    if (s.divergence_limit <= s.eps) {
      t.fail("divergence_limit", "must be larger than eps (" + format_number(s.eps) + ")");
    }
    if (auto d = t.number("dwell")) {
      if (*d < 0) t.fail("dwell", "must be >= 0, got " + format_number(*d));
      if (*d >= s.horizon)
        t.fail("dwell", "must be smaller than the horizon (" + format_number(s.horizon) + "), got " + format_number(*d));
      s.dwell = *d;
    }
    const std::size_t dim = static_cast<std::size_t>(ic_dim_);
    if (auto box = t.number_rows("ic_box")) {
      if (box->size() != dim) {
        t.fail("ic_box", "expected " + std::to_string(dim) + " rows [lo, hi] (" + ic_description() +
                             "), got " + std::to_string(box->size()));
      }
      for (std::size_t i = 0; i < box->size(); ++i) {
        const auto& row = (*box)[i];
        if (row.size() != 2) {
          t.fail_at(t.element_pos("ic_box", i), t.key_path("ic_box"),
                    "entry " + std::to_string(i + 1) + ": expected [lo, hi], got " +
                        std::to_string(row.size()) + " numbers");
        }
        if (row[0] > row[1]) {
          t.fail_at(t.element_pos("ic_box", i), t.key_path("ic_box"),
                    "entry " + std::to_string(i + 1) + ": lo > hi (" + format_number(row[0]) +
                        " > " + format_number(row[1]) + ")");
        }
        s.ic_box.emplace_back(row[0], row[1]);
      }
    }
    if (auto grid = t.integers("grid")) {
      if (s.ic_box.empty()) t.fail("grid", "given without scenario.ic_box");
      if (grid->size() != s.ic_box.size()) {
        t.fail("grid", "expected " + std::to_string(s.ic_box.size()) +
                           " entries (one per ic_box row), got " + std::to_string(grid->size()));
      }
      double points = 1;
      for (std::size_t i = 0; i < grid->size(); ++i) {
        const long long g = (*grid)[i];
        if (g < 1) {
          t.fail_at(t.element_pos("grid", i), t.key_path("grid"),
                    "entry " + std::to_string(i + 1) + ": must be >= 1, got " + std::to_string(g));
        }
        if (g > 1 && s.ic_box[i].first == s.ic_box[i].second) {
          // Not silently g identical initial conditions: the user meant 1 point or a wider row.
          t.fail_at(t.element_pos("grid", i), t.key_path("grid"),
                    "entry " + std::to_string(i + 1) + ": " + std::to_string(g) +
                        " points on the empty row ic_box[" + std::to_string(i + 1) + "] (lo = hi = " +
                        format_number(s.ic_box[i].first) + "); use 1");
        }
        points *= static_cast<double>(g);
      }
      if (points > kMaxInitialConditions) {
        t.fail("grid", "the grid has " + format_number(points) + " points, more than the limit of " +
                           format_number(kMaxInitialConditions) +
                           "; use fewer points (the adversarial search covers the box between them)");
      }
      for (long long g : *grid) s.grid.push_back(static_cast<int>(g));
    } else if (!s.ic_box.empty()) {
      t.fail_missing("grid", "points per ic_box coordinate (1 = the midpoint)");
    }
    if (auto ics = t.number_rows("ics")) {
      for (std::size_t i = 0; i < ics->size(); ++i) {
        if ((*ics)[i].size() != dim) {
          t.fail_at(t.element_pos("ics", i), t.key_path("ics"),
                    "entry " + std::to_string(i + 1) + ": expected " + std::to_string(dim) +
                        " coordinates (" + ic_description() + "), got " +
                        std::to_string((*ics)[i].size()));
        }
      }
      s.ics = *ics;
    }
    double total = static_cast<double>(s.ics.size());
    if (!s.grid.empty()) {
      double points = 1;
      for (int g : s.grid) points *= g;
      total += points;
    }
    if (total > kMaxInitialConditions) {
      t.fail("ics", "the scenario has " + format_number(total) +
                        " initial conditions, more than the limit of " +
                        format_number(kMaxInitialConditions));
    }
  }

  // ---- [simulation] --------------------------------------------------------------------------
  void read_simulation() {
    SimulationSettings& s = p_.simulation;
    const std::optional<TomlTable> tt = root_.subtable("simulation");
    if (tt) {
      const TomlTable& t = *tt;
      t.check_keys({"method", "step", "sample_period", "plant_integrator", "encoder_counts", "u_limit",
                    "max_steps"});
      if (auto m = t.string("method")) {
        static const std::vector<std::string> methods{"euler", "implicit", "sampled"};
        if (*m == "euler") {
          s.method = SimulationMethod::euler;
        } else if (*m == "implicit") {
          s.method = SimulationMethod::implicit;
        } else if (*m == "sampled") {
          s.method = SimulationMethod::sampled;
        } else {
          t.fail("method", "unknown method '" + *m + "'" + suggestion(*m, methods, "methods"));
        }
      }
      if (auto h = t.number("step")) {
        if (*h <= 0) t.fail("step", "must be > 0, got " + format_number(*h));
        s.step = *h;
      }
      if (auto T = t.number("sample_period")) {
        if (*T <= 0) t.fail("sample_period", "must be > 0, got " + format_number(*T));
        s.sample_period = *T;
      }
      if (auto g = t.string("plant_integrator")) {
        static const std::vector<std::string> integrators{"rk4", "cvode"};
        if (*g == "rk4") s.plant_integrator = PlantIntegrator::rk4;
        else if (*g == "cvode") s.plant_integrator = PlantIntegrator::cvode;
        else t.fail("plant_integrator", "unknown integrator '" + *g + "'" + suggestion(*g, integrators, "integrators"));
      }
      const int nl = static_cast<int>(loops_.size());
      const int nu = p_.plant->input_dim();
      if (auto c = per_item(t, "encoder_counts", nl, "loop")) s.encoder_counts = *c;
      if (auto u = per_item(t, "u_limit", nu, "actuator input")) s.u_limit = *u;
      if (auto m = t.integer("max_steps")) {
        if (*m <= 0) t.fail("max_steps", "must be > 0, got " + std::to_string(*m));
        s.max_steps = *m;
      }
    }
    const double horizon = p_.scenario.horizon;
    auto fail_sim = [&](const std::string& key, const std::string& reason) {
      if (tt) tt->fail(key, reason);
      throw ProblemError(file_, 0, 0, "simulation." + key, reason);
    };
    if (s.step >= horizon) {
      fail_sim("step", "must be smaller than scenario.horizon (" + format_number(horizon) +
                           "), got " + format_number(s.step));
    }
    if (s.sample_period >= horizon) {
      fail_sim("sample_period", "must be smaller than scenario.horizon (" +
                                    format_number(horizon) + "), got " +
                                    format_number(s.sample_period));
    }
    const double steps = std::ceil(horizon / s.step);
    if (steps > static_cast<double>(s.max_steps)) {
      fail_sim("step", "horizon / step = " + format_number(steps) +
                           " steps exceeds simulation.max_steps = " + std::to_string(s.max_steps));
    }
  }

  /// A number ≥ 0 for every item, or an array of numbers ≥ 0 with one per item.
  std::optional<std::vector<double>> per_item(const TomlTable& t, const std::string& key, int count,
                                              const std::string& item) const {
    auto v = t.numbers(key, true);
    if (!v) return std::nullopt;
    const bool scalar = t.node(key)->is_number();
    for (std::size_t i = 0; i < v->size(); ++i) {
      if ((*v)[i] < 0) {
        t.fail_at(scalar ? t.pos(key) : t.element_pos(key, i), t.key_path(key),
                  (scalar ? std::string() : "entry " + std::to_string(i + 1) + ": ") +
                      "must be >= 0 (0 = none), got " + format_number((*v)[i]));
      }
    }
    if (scalar) return std::vector<double>(static_cast<std::size_t>(count), (*v)[0]);
    if (static_cast<int>(v->size()) != count) {
      t.fail(key, "expected " + std::to_string(count) + " entries (one per " + item +
                      " of plant '" + p_.plant_spec.kind + "'), got " + std::to_string(v->size()));
    }
    return v;
  }

  // ---- [tuning] ------------------------------------------------------------------------------
  void read_tuning() {
    const std::optional<TomlTable> tt = root_.subtable("tuning");
    if (!tt) return;
    const TomlTable& t = *tt;
    TuningSettings& s = p_.tuning;
    s.present = true;
    t.check_keys({"free", "u_max", "hurwitz_margin", "bounds", "max_total_variation"});
    const std::vector<std::string> tunable(tunable_set_.begin(), tunable_set_.end());
    auto is_tunable = [&](const std::string& name) {
      return tunable_set_.count(name) > 0;
    };
    if (auto free = t.strings("free")) {
      std::set<std::string> seen;
      for (std::size_t i = 0; i < free->size(); ++i) {
        const std::string& f = (*free)[i];
        const std::string where = "entry " + std::to_string(i + 1) + ": ";
        if (!is_tunable(f)) {
          t.fail_at(t.element_pos("free", i), t.key_path("free"),
                    where + "'" + f + "' is not a parameter of the controller" +
                        suggestion(f, tunable, "parameters"));
        }
        if (!seen.insert(f).second) {
          t.fail_at(t.element_pos("free", i), t.key_path("free"), where + "'" + f + "' listed twice");
        }
      }
      s.free = *free;
    }
    if (auto u = t.number("u_max")) {
      if (*u < 0) t.fail("u_max", "must be >= 0 (0 = no actuator constraint), got " + format_number(*u));
      s.u_max = *u;
    }
    if (auto m = t.number("hurwitz_margin")) {
      if (*m < 0) t.fail("hurwitz_margin", "must be >= 0, got " + format_number(*m));
      s.hurwitz_margin = *m;
    }
    if (auto v = t.number("max_total_variation")) {
      if (*v <= 0) t.fail("max_total_variation", "must be > 0, got " + format_number(*v));
      s.max_total_variation = *v;
    }
    if (auto b = t.subtable("bounds")) {
      for (auto&& [k, v] : b->table()) {
        const std::string key(k.str());
        if (!is_tunable(key)) {
          b->fail_at(pos_of(k.source()), b->key_path(key),
                     "not a parameter of the controller" + suggestion(key, tunable, "parameters"));
        }
        auto range = b->numbers(key, false);
        if (range->size() != 2) {
          b->fail(key, "expected [lo, hi], got " + std::to_string(range->size()) + " numbers");
        }
        if ((*range)[0] > (*range)[1]) {
          b->fail(key, "lo > hi (" + format_number((*range)[0]) + " > " +
                           format_number((*range)[1]) + ")");
        }
        s.bounds[key] = {(*range)[0], (*range)[1]};
      }
    }
  }

  std::filesystem::path file_;
  TomlTable root_;
  Problem p_;
  std::optional<TomlTable> plant_t_, disturbance_t_, reference_t_, controller_t_, scenario_t_;
  std::vector<LoopInfo> loops_;
  std::vector<std::unique_ptr<Controller>> controllers_;
  std::set<std::string> tunable_set_;
  bool delta_given_ = false;
  bool delta_u_max_given_ = false;
  int ic_dim_ = 0;
  int augmented_ = 0;
};

}  // namespace

Problem parse_problem(const std::string& text, const std::filesystem::path& origin) {
  toml::table root;
  const std::string source = origin.string();
  try {
    root = toml::parse(std::string_view(text), std::string_view(source));
  } catch (const toml::parse_error& e) {
    const Pos p = pos_of(e.source());
    throw ProblemError(origin, p.line, p.column, "",
                       "TOML syntax error: " + std::string(e.description()));
  }
  return ProblemReader(origin, root).read();
}

Problem load_problem(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw ProblemError(file, 0, 0, "", "cannot open the problem file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw ProblemError(file, 0, 0, "", "cannot read the problem file");
  return parse_problem(text.str(), file);
}

}  // namespace uchosma
