// uchosma._uchosma: the C++ side of the Python module (docs/python.md). Each function is a thin
// user of the library's own entry points: load_problem / parse_problem for problems,
// apply_gains for gains, simulate, verifier::check_conditions, uchosma::verify and uchosma::tune
// (with the tuner's folder functions, uchosma/tune_folder.hpp). Results cross as the JSON text
// the programs write (uchosma/__init__.py turns it into dicts), so the fields are the files'.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <toml++/toml.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "uchosma/problem/comparison.hpp"
#include "uchosma/problem/gains_json.hpp"
#include "uchosma/problem/problem_file.hpp"
#include "uchosma/report/atomic_file.hpp"
#include "uchosma/sim/simulate.hpp"
#include "uchosma/tune.hpp"
#include "uchosma/tune_folder.hpp"
#include "uchosma/verify.hpp"
#include "uchosma_tuner/search_space.hpp"
#include "uchosma_verify/conditions_check.hpp"
#include "uchosma_verify/report_writer.hpp"

namespace py = pybind11;

namespace {

using namespace uchosma;

// ---- a problem from plain Python values --------------------------------------------------------
// The dict becomes a TOML table node by node (numbers, strings, booleans, lists, dicts: the
// value types of a problem file, nothing evaluated), which the problem-file reader then reads
// exactly as it reads a file. Its messages name "<dict>" and the key; positions in the table's
// text would mean nothing to the caller and are dropped.

const char* const kDictOrigin = "<dict>";

[[noreturn]] void bad_value(const std::string& key, const std::string& reason) {
  throw ProblemError(kDictOrigin, 0, 0, key, reason);
}

std::string type_name(py::handle v) { return py::str(py::type::of(v).attr("__name__")).cast<std::string>(); }

template <class Sink>
void add_value(Sink&& sink, py::handle v, const std::string& key);

toml::table to_table(const py::dict& d, const std::string& prefix) {
  toml::table t;
  for (const auto& [k, v] : d) {
    if (!py::isinstance<py::str>(k)) bad_value(prefix, "a key must be a string, got " + type_name(k));
    const std::string name = k.cast<std::string>();
    const std::string key = prefix.empty() ? name : prefix + "." + name;
    add_value([&](auto&& node) { t.insert(name, std::forward<decltype(node)>(node)); }, v, key);
  }
  return t;
}

toml::array to_array(const py::handle& seq, const std::string& key) {
  toml::array a;
  std::size_t i = 0;
  for (py::handle item : seq) {
    add_value([&](auto&& node) { a.push_back(std::forward<decltype(node)>(node)); }, item,
              key + "[" + std::to_string(i) + "]");
    ++i;
  }
  return a;
}

template <class Sink>
void add_value(Sink&& sink, py::handle v, const std::string& key) {
  if (py::isinstance<py::bool_>(v)) {
    sink(v.cast<bool>());
  } else if (py::isinstance<py::int_>(v)) {
    const py::int_ i = py::reinterpret_borrow<py::int_>(v);
    int overflow = 0;
    const long long x = PyLong_AsLongLongAndOverflow(i.ptr(), &overflow);
    if (overflow != 0) bad_value(key, "integer out of the 64-bit range");
    sink(static_cast<std::int64_t>(x));
  } else if (py::isinstance<py::float_>(v)) {
    sink(v.cast<double>());
  } else if (py::isinstance<py::str>(v)) {
    sink(v.cast<std::string>());
  } else if (py::isinstance<py::dict>(v)) {
    sink(to_table(py::reinterpret_borrow<py::dict>(v), key));
  } else if (py::isinstance<py::list>(v) || py::isinstance<py::tuple>(v)) {
    sink(to_array(v, key));
  } else if (py::hasattr(v, "tolist")) {  // numpy arrays and scalars: their Python values
    add_value(std::forward<Sink>(sink), v.attr("tolist")(), key);
  } else {
    bad_value(key, "expected a number, string, boolean, list or dict, got " + type_name(v));
  }
}

Problem problem_from_dict(const py::dict& d) {
  std::ostringstream text;
  text << to_table(d, "");
  try {
    Problem p = parse_problem(text.str(), kDictOrigin);
    p.file.clear();  // built in code: no file (problem.hpp)
    return p;
  } catch (const ProblemError& e) {
    throw ProblemError(kDictOrigin, 0, 0, e.key(), e.reason());
  }
}

Problem with_gains(const Problem& problem, const std::string& json_text, const std::string& origin) {
  Problem p = problem;
  nlohmann::json root;
  try {
    root = nlohmann::json::parse(json_text);
  } catch (const nlohmann::json::exception& e) {
    throw ProblemError(origin, 0, 0, "", std::string("JSON error: ") + e.what());
  }
  apply_gains(p, root, origin);
  return p;
}

Problem with_gains_file(const Problem& problem, const std::string& path) {
  Problem p = problem;
  apply_gains_file(p, path);
  return p;
}

// ---- callbacks -------------------------------------------------------------------------------
// A Python callable (or none) behind the library's callback interfaces. Every call takes the
// GIL, runs pending signal handlers (PyErr_CheckSignals: Ctrl-C raises KeyboardInterrupt there,
// on the main thread) and then the callable; a raised exception or a true return value stops the
// run through the library's stop mechanism, as SIGINT stops the programs. The exception is kept
// and handled by the caller once the run has returned (finish()).

class PythonStop {
 public:
  explicit PythonStop(py::object fn) : fn_(std::move(fn)) {}

  template <class MakeArg>
  CallbackReturn call(MakeArg&& make_arg) {
    py::gil_scoped_acquire gil;
    if (error_) return CallbackReturn::stop;
    try {
      if (PyErr_CheckSignals() != 0) throw py::error_already_set();
      if (!fn_.is_none() && py::bool_(fn_(make_arg()))) return CallbackReturn::stop;
    } catch (py::error_already_set& e) {
      error_ = std::make_unique<py::error_already_set>(std::move(e));
      return CallbackReturn::stop;
    }
    return CallbackReturn::continue_run;
  }

  /// With the GIL held, after the run: a KeyboardInterrupt ends the call with the run's
  /// (interrupted) result, any other exception is raised again.
  void finish() {
    if (!error_) return;
    std::unique_ptr<py::error_already_set> e = std::move(error_);
    if (e->matches(PyExc_KeyboardInterrupt)) return;
    throw std::move(*e);
  }

 private:
  py::object fn_;
  std::unique_ptr<py::error_already_set> error_;
};

py::dict progress_dict(const TuneProgress& p) {
  py::dict d;
  d["evaluations"] = p.evaluations;
  d["budget"] = p.budget;
  d["round"] = p.round;
  d["best"] = p.best;
  d["best_feasible"] = p.best_feasible;
  d["elapsed_seconds"] = p.elapsed_seconds;
  d["stage"] = p.stage;
  return d;
}

py::dict progress_dict(const VerifyProgress& p) {
  py::dict d;
  d["stage"] = p.stage;
  d["fraction"] = p.fraction;
  d["elapsed_seconds"] = p.elapsed_seconds;
  return d;
}

/// TuneCallback or VerifyCallback over a PythonStop: the progress as a dict.
template <class Callback, class Progress>
class PyCallback : public Callback {
 public:
  explicit PyCallback(PythonStop* stop) : stop_(stop) {}
  CallbackReturn operator()(const Progress& p) override {
    return stop_->call([&] { return progress_dict(p); });
  }

 private:
  PythonStop* stop_;
};
using PyTuneCallback = PyCallback<TuneCallback, TuneProgress>;
using PyVerifyCallback = PyCallback<VerifyCallback, VerifyProgress>;

// ---- simulate ----------------------------------------------------------------------------------

/// Rows of equal length as an (N, width) float64 array; width is that of the rows, or `width`
/// when there are none.
py::array_t<double> matrix(const std::vector<std::vector<double>>& rows, std::size_t width) {
  if (!rows.empty()) width = rows.front().size();
  py::array_t<double> a({rows.size(), width});
  auto m = a.mutable_unchecked<2>();
  for (std::size_t i = 0; i < rows.size(); ++i) {
    if (rows[i].size() != width) throw std::logic_error("uchosma.simulate: a trajectory row has another width");
    for (std::size_t j = 0; j < width; ++j) m(i, j) = rows[i][j];
  }
  return a;
}

py::object optional_number(const std::optional<double>& v) { return v ? py::object(py::float_(*v)) : py::none(); }

py::dict simulate_one(const Problem& problem, const std::vector<double>& ic, std::optional<double> horizon,
                      double output_rate, bool vector_lanes) {
  const ClosedLoop loop = make_closed_loop(problem);
  SimOptions so = sim_options_from_problem(problem);
  if (horizon) so.horizon = *horizon;
  so.output_rate = output_rate;
  so.record_trajectory = true;
  so.vector_lanes = vector_lanes;
  std::string why;
  if (!so.IsValid(&why)) throw std::invalid_argument("uchosma.simulate: " + why);
  SimResult r;
  {
    py::gil_scoped_release release;
    r = simulate(loop, ic, so);
  }
  const Trajectory& tr = *r.trajectory;
  const std::size_t loops = problem.plant->loops().size();
  py::dict d;
  d["status"] = std::string(to_string(r.status));
  d["engine"] = std::string(to_string(r.engine));
  d["settling_time"] = optional_number(r.settling_time);
  d["entered_at"] = optional_number(r.entered_at);
  d["t_end"] = r.t_end;
  d["steps"] = r.steps;
  d["peak_u"] = r.peak_u;
  d["total_variation"] = r.total_variation;
  d["integral_u2"] = r.integral_u2;
  d["itae"] = r.itae;
  d["sup_sigma_after_settling"] = r.sup_sigma_after_settling;
  d["disturbance_error_after_settling"] = r.disturbance_error_after_settling;
  d["message"] = r.message;
  py::array_t<double> t(tr.t.size());
  std::copy(tr.t.begin(), tr.t.end(), t.mutable_data());
  d["t"] = t;
  std::size_t chain_dim = 0;  // the chain coordinates' width: Σ loop orders (a state-space plant's r < dim x)
  for (const auto& l : problem.plant->loops()) chain_dim += static_cast<std::size_t>(l.order);
  d["e"] = matrix(tr.e, chain_dim);
  d["x"] = matrix(tr.x, static_cast<std::size_t>(problem.plant->state_dim()));
  d["u"] = matrix(tr.u, static_cast<std::size_t>(problem.plant->input_dim()));
  d["sigma"] = matrix(tr.sigma, loops);
  d["disturbance"] = matrix(tr.disturbance, loops);
  d["disturbance_estimate"] = matrix(tr.disturbance_estimate, loops);
  return d;
}

// ---- check_conditions, verify, tune ------------------------------------------------------------

std::string check_conditions_json(const Problem& problem) {
  py::gil_scoped_release release;  // it simulates the reference trajectory (the observed Δ)
  return verifier::to_json(verifier::check_conditions(problem)).dump();
}

/// Takes the keys of `options` that take() names, cast to the option's type; done(): any other
/// key is a TypeError naming it.
class Kwargs {
 public:
  Kwargs(const py::dict& options, const char* function) : options_(options), function_(function) {}
  template <class T>
  void take(const char* key, T* out) {
    if (options_.contains(key)) {
      try {
        *out = options_[key].cast<T>();
      } catch (const py::cast_error&) {
        throw py::type_error(std::string(function_) + "(): " + key + ": a " + type_name(options_[key]) +
                             " is not of the option's type (docs/python.md)");
      }
      taken_.push_back(key);
    }
  }
  void done() const {
    for (const auto& [k, v] : options_) {
      const std::string key = py::str(k).cast<std::string>();
      if (std::find(taken_.begin(), taken_.end(), key) == taken_.end())
        throw py::type_error(std::string(function_) + "() got an unexpected keyword argument '" + key + "'");
    }
  }

 private:
  const py::dict& options_;
  const char* function_;
  std::vector<std::string> taken_;
};

std::string verify_json(const Problem& problem, const py::dict& options, py::object callback, const std::string& out_dir) {
  VerifyOptions vo;
  Kwargs kw(options, "verify");
  kw.take("conditions_only", &vo.conditions_only);
  kw.take("threads", &vo.threads);
  kw.take("seed", &vo.seed);
  kw.take("lemma1", &vo.lemma1);
  kw.take("lemma1_evaluations", &vo.lemma1_options.search_evaluations);
  kw.take("adversarial", &vo.adversarial);
  kw.take("adversarial_starts", &vo.adversarial_starts);
  kw.take("adversarial_evaluations", &vo.adversarial_evaluations);
  kw.take("uniformity", &vo.uniformity);
  kw.take("uniformity_max_exponent", &vo.uniformity_max_exponent);
  std::optional<std::vector<std::string>> compare;
  kw.take("compare", &compare);
  kw.done();
  if (compare) {
    if (vo.conditions_only) throw std::invalid_argument("compare: needs the full verification, not conditions_only");
    vo.comparison = resolve_comparison(problem, *compare);
  }
  PythonStop stop(std::move(callback));
  PyVerifyCallback cb(&stop);
  vo.callbacks.push_back(&cb);
  VerifySummary summary;
  {
    py::gil_scoped_release release;
    uchosma::verify(vo, problem, &summary);
  }
  stop.finish();
  const std::string json = vo.conditions_only ? verifier::to_json(summary.details.conditions).dump(2) + "\n"
                                              : verifier::to_json(summary.details).dump(2) + "\n";
  if (!out_dir.empty()) {
    py::gil_scoped_release release;
    if (vo.conditions_only)
      write_file_atomically(std::filesystem::path(out_dir) / "conditions.json", json);
    else
      verifier::write_report(problem, summary.details, out_dir);
  }
  return json;
}

std::string tune_json(const Problem& problem, const py::dict& options, py::object callback, const std::string& out_dir,
                      const std::string& verification) {
  TuneOptions to;
  Kwargs kw(options, "tune");
  kw.take("optimizer", &to.optimizer);
  kw.take("budget", &to.budget);
  kw.take("seed", &to.seed);
  kw.take("threads", &to.threads);
  kw.take("loops", &to.loops);
  kw.take("tune_step", &to.tune_step);
  kw.take("max_rounds", &to.max_rounds);
  kw.take("exchange_tolerance", &to.exchange_tolerance);
  kw.take("add_per_round", &to.add_per_round);
  kw.take("stop_runs_once_settled", &to.stop_runs_once_settled);
  kw.take("global_stages", &to.global_stages);
  kw.take("local_starts", &to.local_starts);
  kw.take("checkpoint_every", &to.checkpoint_every);
  kw.take("checkpoint_seconds", &to.checkpoint_seconds);
  std::optional<std::string> resume;
  kw.take("resume", &resume);
  kw.done();
  if (resume) to.resume = nlohmann::json::parse(*resume);
  if (!verification.empty() && verification != "full" && verification != "conditions")
    throw std::invalid_argument("verify: '" + verification + "' is not 'full', 'conditions' or None");
  std::string why;
  if (!to.IsValid(&why)) throw std::invalid_argument(why);
  const std::filesystem::path out(out_dir);
  if (!out.empty())
    to.on_checkpoint = [&](const nlohmann::json& c) { write_file_atomically(out / "checkpoint.json", c.dump() + "\n"); };
  PythonStop stop(callback);
  PyTuneCallback cb(&stop);
  to.callbacks.push_back(&cb);
  TuneSummary ts;
  nlohmann::json summary;
  {
    py::gil_scoped_release release;
    uchosma::tune(to, problem, &ts);
    if (!out.empty()) write_tune_files(out, problem, ts);
    summary = to_json(problem, to, ts);
  }
  stop.finish();
  nlohmann::json report;  // null unless the tuned gains are verified
  // As uchosma-tune: an interrupted or infeasible tune is not verified.
  if (!verification.empty() && ts.termination != Termination::interrupted && ts.feasible) {
    const TunedVerification how = verification == "full" ? TunedVerification::full : TunedVerification::conditions;
    PythonStop verify_stop(callback);
    PyVerifyCallback vcb(&verify_stop);
    TunedCheck check;
    {
      py::gil_scoped_release release;
      check = verify_tuned(problem, to, ts, how, out, {&vcb}, &summary);
    }
    verify_stop.finish();
    report = how == TunedVerification::full ? verifier::to_json(check.summary.details)
                                            : verifier::to_json(check.summary.details.conditions);
  }
  if (!out.empty()) write_file_atomically(out / "summary.json", summary.dump(2) + "\n");
  nlohmann::json result = summary;
  result["gains"] = ts.gains.empty() ? nlohmann::json() : tuner::gains_json(problem, ts.gains);
  result["report"] = report;
  return result.dump();
}

}  // namespace

PYBIND11_MODULE(_uchosma, m) {
  m.doc() = "uchosma's C++ library (docs/python.md); use the package uchosma, not this module";
  // ProblemError carries where and what as attributes (file, line, column, key, reason), so a
  // caller can point at the offending key without parsing the message (docs/python.md).
  static py::exception<ProblemError> problem_error(m, "ProblemError", PyExc_ValueError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ProblemError& e) {
      // call the type (py::exception::operator() would set the error, not make an instance)
      py::object err = py::reinterpret_borrow<py::object>(problem_error.ptr())(e.what());
      err.attr("file") = e.file().string();
      err.attr("line") = e.line();
      err.attr("column") = e.column();
      err.attr("key") = e.key();
      err.attr("reason") = e.reason();
      PyErr_SetObject(problem_error.ptr(), err.ptr());
    }
  });
  py::register_exception<tuner::InfeasibleError>(m, "InfeasibleError", PyExc_RuntimeError);

  py::class_<Problem>(m, "Problem", "A problem (problems/README.md): plant, controllers, scenario, settings.")
      .def_readonly("name", &Problem::name)
      .def_property_readonly("file", [](const Problem& p) { return p.file.string(); },
                             "the problem file, '' for a problem from a dict")
      .def_property_readonly(
          "loops",
          [](const Problem& p) {
            py::list l;
            for (const LoopInfo& info : p.plant->loops()) l.append(py::make_tuple(info.name, info.order));
            return l;
          },
          "(name, order) of every loop of the plant")
      .def_property_readonly("state_dim", [](const Problem& p) { return p.plant->state_dim(); },
                             "dimension of the physical state")
      .def_property_readonly("initial_conditions",
                             [](const Problem& p) { return p.scenario.initial_conditions(); },
                             "the scenario's grid points and explicit ics (chain coordinates)")
      .def_property_readonly("horizon", [](const Problem& p) { return p.scenario.horizon; })
      .def_property_readonly("step", [](const Problem& p) { return p.simulation.step; })
      .def_property_readonly("eps", [](const Problem& p) { return p.scenario.eps; })
      .def("__repr__", [](const Problem& p) { return "<uchosma.Problem '" + p.name + "'>"; });

  m.def("load_problem", [](const std::string& path) { return load_problem(path); }, py::arg("path"));
  m.def("problem_from_dict", &problem_from_dict, py::arg("problem"));
  m.def("with_gains", &with_gains, py::arg("problem"), py::arg("json_text"), py::arg("origin"));
  m.def("with_gains_file", &with_gains_file, py::arg("problem"), py::arg("path"));
  m.def("gains_json", [](const Problem& p) { return tuner::gains_json(p, p.controllers).dump(); }, py::arg("problem"));
  m.def("simulate", &simulate_one, py::arg("problem"), py::arg("ic"), py::arg("horizon"), py::arg("output_rate"),
        py::arg("vector_lanes"));
  m.def("check_conditions", &check_conditions_json, py::arg("problem"));
  m.def("verify", &verify_json, py::arg("problem"), py::arg("options"), py::arg("callback"), py::arg("out_dir"));
  m.def("tune", &tune_json, py::arg("problem"), py::arg("options"), py::arg("callback"), py::arg("out_dir"),
        py::arg("verify"));
}
