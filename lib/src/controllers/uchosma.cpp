// UCHOSMA: gains from/to specs and the controller (paper Sec. 3, docs/theory.md §3–§4).
#include "uchosma/controllers/uchosma.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "controllers/spec_reader.hpp"
#include "uchosma/theory/alpha.hpp"
#include "uchosma/theory/fixed_time.hpp"
#include "controllers/kinds.hpp"

namespace uchosma {

std::vector<double> UchosmaGains::chi() const {
  std::vector<double> c(nominal.k.size(), 0.0);
  for (std::size_t i = 0; i < c.size() && i < nominal.eta.size(); ++i) c[i] = nominal.eta[i] * nominal.k[i];
  return c;
}

bool UchosmaGains::IsValid(std::string* why) const {
  if (!nominal.IsValid(why)) return false;
  if (!sta.IsValid(why)) return false;
  if (!(delta0 > 0.0 && delta0 <= 1.0)) {
    if (why) *why = "delta0 = " + detail::format_number(delta0) + " must lie in (0, 1]";
    return false;
  }
  if (!(alpha > 0.0 && alpha < 1.0)) {
    if (why) *why = "alpha = " + detail::format_number(alpha) + " must lie in (0, 1)";
    return false;
  }
  if (!(integral_start >= 0.0 && integral_start <= 1.0)) {
    if (why) *why = "integral_start = " + detail::format_number(integral_start) + " must lie in [0, 1]";
    return false;
  }
  if (nominal.fixed_time() && !(std::isfinite(beta) && beta > 1.0)) {
    if (why) *why = "beta = " + detail::format_number(beta) + " must be finite and > 1";
    return false;
  }
  return true;
}

namespace {

/// The high-degree part of variant fixed_time (docs/theory.md §13): k_inf and beta or betas.
void read_fixed_time_part(detail::SpecReader& r, int n, UchosmaGains& g) {
  const auto un = static_cast<std::size_t>(n);
  if (!r.has("k_inf"))
    throw ControllerSpecError("k_inf", "missing required parameter of variant \"fixed_time\" (k∞_1..k∞_n >= 0, "
                                       "the gains of the high-degree part)");
  g.nominal.k_inf = r.vector_nonnegative("k_inf", un);
  if (r.has("beta") && r.has("betas"))
    throw ControllerSpecError("betas", "give either beta (β_n) or betas (β_1..β_n), not both");
  const double bmax = beta_max(n);
  if (r.has("betas")) {
    auto b = r.vector("betas", un);
    for (std::size_t i = 0; i < un; ++i)
      detail::SpecReader::require("betas", i, b[i] > 1.0, b[i], "must be > 1");
    g.nominal.beta = b;
    g.beta = b.back();
    g.beta_explicit = true;
    return;
  }
  if (!r.has("beta"))
    throw ControllerSpecError("beta", "missing required parameter of variant \"fixed_time\" (β = β_n, or give betas)");
  const double b = r.scalar("beta");
  if (!(b > 1.0 && b < bmax)) {
    std::ostringstream os;
    os << "entry 1 = " << b << " must lie in (1, "
       << (n == 1 ? std::string("inf)") : detail::format_number(bmax) + ") = (1, 1 + 1/(n - 1)) for n = " +
                                              std::to_string(n) + ": beyond it eq. (13) gives no beta_1")
       << " (docs/theory.md §13)";
    throw ControllerSpecError("beta", os.str(), 0);
  }
  g.beta = b;
  g.nominal.beta = beta_recursion(n, b);
}

}  // namespace

UchosmaGains uchosma_gains_from_spec(const ControllerSpec& spec, int n) {
  const bool bhat = spec.kind == "bhat_bernstein";
  if (!bhat && spec.kind != "uchosma")
    throw ControllerSpecError("kind", "expected 'uchosma' or 'bhat_bernstein', got '" + spec.kind + "'");
  detail::SpecReader r(spec, n);
  r.require_order(1, -1);
  const auto un = static_cast<std::size_t>(n);

  UchosmaGains g;
  if (!bhat && !spec.variant.empty() && !parse_uchosma_variant(spec.variant, &g.nominal.variant))
    throw ControllerSpecError("variant", "unknown variant '" + spec.variant +
                                             "' (theorem, printed_4_1, printed_4_2, printed_4_4, fixed_time)");
  // Exponents: alpha (α_n, the rest from eq. 13) or alphas (α_1..α_n given one by one).
  if (r.has("alpha") && r.has("alphas"))
    throw ControllerSpecError("alphas", "give either alpha (α_n) or alphas (α_1..α_n), not both");
  if (r.has("alphas")) {
    auto a = r.vector("alphas", un);
    for (std::size_t i = 0; i < un; ++i)
      detail::SpecReader::require("alphas", i, a[i] > 0.0 && a[i] < 1.0, a[i], "must lie in (0, 1)");
    g.nominal.alpha = a;
    g.alpha = a.back();
    g.alpha_explicit = true;
  } else {
    if (!r.has("alpha")) throw ControllerSpecError("alpha", "missing required parameter (or give alphas)");
    const double a = r.scalar("alpha");
    detail::SpecReader::require("alpha", 0, a > 0.0 && a < 1.0, a, "must lie in (0, 1)");
    g.alpha = a;
    g.nominal.alpha = alpha_recursion(n, a);
  }
  g.nominal.k = r.vector_positive("k", un);

  if (bhat) {  // Bhat–Bernstein: η = 0 and no u_D (λ = 0 marks "no super-twisting part").
    g.nominal.eta.assign(un, 0.0);
    g.sta.lambda1 = g.sta.lambda2 = 0.0;
    g.sta.mu1 = 1.0;
    g.sta.mu2 = 0.0;
    r.finish(false, false);
    g.nominal.finalize();
    return g;
  }

  if (r.has("eta") && r.has("chi"))
    throw ControllerSpecError("chi", "give either eta or chi (η = χ/k), not both");
  if (r.has("chi")) {
    auto c = r.vector_nonnegative("chi", un);
    g.nominal.eta.resize(un);
    for (std::size_t i = 0; i < un; ++i) g.nominal.eta[i] = c[i] / g.nominal.k[i];
  } else {
    if (!r.has("eta")) throw ControllerSpecError("eta", "missing required parameter (or give chi)");
    g.nominal.eta = r.vector_nonnegative("eta", un);
  }
  if (g.nominal.fixed_time()) {
    read_fixed_time_part(r, n, g);
  } else {
    for (const char* key : {"k_inf", "beta", "betas"})
      if (r.has(key))
        throw ControllerSpecError(key, "only variant \"fixed_time\" has the high-degree part "
                                       "(k_inf, beta; docs/theory.md §13), not variant \"" +
                                           std::string(to_string(g.nominal.variant)) + "\"");
  }
  const auto lam = r.vector_positive("lambda", 2);
  g.sta.lambda1 = lam[0];
  g.sta.lambda2 = lam[1];
  const auto mu = r.vector("mu", 2);
  detail::SpecReader::require("mu", 0, mu[0] > 0.0, mu[0], "must be > 0");
  detail::SpecReader::require("mu", 1, mu[1] >= 0.0, mu[1], "must be >= 0");
  g.sta.mu1 = mu[0];
  g.sta.mu2 = mu[1];
  if (g.nominal.fixed_time() && r.has("delta0"))
    throw ControllerSpecError("delta0", "Δ0 is a constant of Theorem 1's conditions (docs/theory.md §5); "
                                        "variant \"fixed_time\" has its own conditions (§13), without it: "
                                        "remove the key");
  g.delta0 = r.scalar_or("delta0", 1.0);
  detail::SpecReader::require("delta0", 0, g.delta0 > 0.0 && g.delta0 <= 1.0, g.delta0,
                              "must lie in (0, 1]");
  g.integral_start = r.scalar_or("integral_start", 0.0);
  detail::SpecReader::require("integral_start", 0, g.integral_start >= 0.0 && g.integral_start <= 1.0,
                              g.integral_start, "must lie in [0, 1]");
  if (!spec.phi2.empty() && !parse_phi2_form(spec.phi2, &g.sta.phi2))
    throw ControllerSpecError("phi2", "unknown form '" + spec.phi2 + "' (corrected, as_printed)");
  r.finish(true, true);
  g.nominal.finalize();
  return g;
}

ControllerSpec spec_from_uchosma_gains(const UchosmaGains& g) {
  ControllerSpec s;
  bool eta_zero = true;
  for (double e : g.nominal.eta) eta_zero = eta_zero && e == 0.0;
  const bool bhat = eta_zero && g.sta.lambda1 == 0.0 && g.sta.lambda2 == 0.0;
  s.kind = bhat ? "bhat_bernstein" : "uchosma";
  if (g.alpha_explicit)
    s.params["alphas"] = g.nominal.alpha;
  else
    s.params["alpha"] = {g.alpha};
  s.params["k"] = g.nominal.k;
  if (bhat) return s;
  s.variant = std::string(to_string(g.nominal.variant));
  s.phi2 = std::string(to_string(g.sta.phi2));
  s.params["eta"] = g.nominal.eta;
  s.params["lambda"] = {g.sta.lambda1, g.sta.lambda2};
  s.params["mu"] = {g.sta.mu1, g.sta.mu2};
  if (g.nominal.fixed_time()) {  // no Δ0 (docs/theory.md §13)
    s.params["k_inf"] = g.nominal.k_inf;
    if (g.beta_explicit)
      s.params["betas"] = g.nominal.beta;
    else
      s.params["beta"] = {g.beta};
  } else {
    s.params["delta0"] = {g.delta0};
  }
  if (g.integral_start != 0.0) s.params["integral_start"] = {g.integral_start};  // 0: eq. 11
  return s;
}

UchosmaController::UchosmaController(UchosmaGains gains) : gains_(std::move(gains)) {
  std::string why;
  if (!gains_.IsValid(&why)) throw std::invalid_argument("UchosmaController: " + why);
  law_ = gains_.law();
  split_.gains = gains_.sta;
  split_.sigma_state = gains_.nominal.n() - 1;
  split_.integral_index = 0;
  split_.v_index = 1;
}

void UchosmaController::initial_internal(const double* e, double* z) const {
  z[0] = gains_.integral_start * e[gains_.nominal.n() - 1];  // I(0) = ι x_n(0)
  z[1] = 0.0;                                                // v(0) = 0
}

double UchosmaController::control(const double* e, const double* z) const {
  double vchain, dz[2], sigma, u0;
  UchosmaLoopModel::evaluate(law_, e, z, &vchain, dz, &sigma, &u0);
  return vchain;
}

void UchosmaController::internal_rate(const double* e, const double* z, double* dz) const {
  double vchain, sigma, u0;
  UchosmaLoopModel::evaluate(law_, e, z, &vchain, dz, &sigma, &u0);
}

void UchosmaController::evaluate(const double* e, const double* z, double* vchain, double* dz,
                                 double* sigma, double* u0) const {
  UchosmaLoopModel::evaluate(law_, e, z, vchain, dz, sigma, u0);
}

void UchosmaController::implicit_step(double h, const double* z, double u0, double sigma, double F,
                                      double* vchain, double* z_next) const {
  UchosmaLoopModel::implicit_step(law_, h, z, u0, sigma, F, vchain, z_next);
}

LaneLaw UchosmaController::lane_law() const {
  LaneLaw l;
  l.kind = LaneLaw::Kind::uchosma;
  l.uchosma = law_;
  return l;
}

std::optional<double> UchosmaController::nominal(const double* e) const {
  return nominal_law(law_.nominal, e);
}

std::string UchosmaController::describe() const {
  const auto& nm = gains_.nominal;
  return "uchosma (" + std::string(to_string(nm.variant)) + ", n = " + std::to_string(nm.n()) +
         "): α = " + detail::format_vector(nm.alpha) + ", k = " + detail::format_vector(nm.k) +
         ", η = " + detail::format_vector(nm.eta) + ", λ = (" + detail::format_number(gains_.sta.lambda1) +
         ", " + detail::format_number(gains_.sta.lambda2) + "), μ = (" +
         detail::format_number(gains_.sta.mu1) + ", " + detail::format_number(gains_.sta.mu2) +
         "), " +
         (nm.fixed_time() ? "k∞ = " + detail::format_vector(nm.k_inf) + ", β = " + detail::format_vector(nm.beta)
                          : "Δ0 = " + detail::format_number(gains_.delta0)) +
         ", φ2 " +
         std::string(to_string(gains_.sta.phi2)) +
         (gains_.integral_start != 0.0 ? ", I(0) = " + detail::format_number(gains_.integral_start) + " x_n(0)" : "");
}

/// The registry's entry for kind "uchosma" (registry.cpp lists every entry).
ControllerKindInfo uchosma_kind() {
  ControllerKindInfo k;
  k.kind = "uchosma";
  k.description =
      "UCHOSMA: u = u0 + u_D, u0 = −Σ k_i ⌈s_i⌋^α_i, s_i = x_i + η_i ⌈x_i⌋^(1/α_i), σ = x_n − ∫u0, "
      "u_D = −λ1 φ1(σ) + v, v' = −λ2 φ2(σ) (the paper, eqs. 9–13; φ2 corrected); variant fixed_time "
      "adds −Σ k∞_i ⌈x_i⌋^β_i to u0 (docs/theory.md §13)";
  k.variants = {"theorem", "printed_4_1", "printed_4_2", "printed_4_4", "fixed_time"};
  k.parameters = {
      {"alpha", "α = α_n ∈ (0,1); α_1..α_{n−1} from eq. (13) (or give alphas)", false},
      {"alphas", "α_1..α_n given explicitly (then the recursion is checked)", false},
      {"k", "k_1..k_n > 0", true},
      {"eta", "η_1..η_n ≥ 0 (or give chi; η = χ/k)", false},
      {"chi", "χ_1..χ_n ≥ 0 (or give eta)", false},
      {"lambda", "[λ1, λ2] > 0, super-twisting gains", true},
      {"mu", "[μ1 > 0, μ2 ≥ 0] of φ1(z) = μ1⌈z⌋^(1/2) + μ2⌈z⌋^(3/2)", true},
      {"delta0", "Δ0 ∈ (0, 1] of Theorem 1 (default 1; enters the conditions, not the law)", false},
      {"integral_start", "ι ∈ [0, 1]: I(0) = ι x_n(0), so σ(0) = (1 − ι) x_n(0) (default 0, eq. 11; 1: no reaching phase)", false},
      {"k_inf", "variant fixed_time only (required there): k∞_1..k∞_n ≥ 0, gains of the high-degree part −Σ k∞_i ⌈x_i⌋^β_i", false},
      {"beta", "variant fixed_time only: β = β_n ∈ (1, 1 + 1/(n − 1)); β_1..β_{n−1} from eq. (13) (or give betas)", false},
      {"betas", "variant fixed_time only: β_1..β_n > 1 given explicitly (then the recursion is checked)", false},
  };
  k.min_order = 1;
  k.max_order = -1;
  k.make = [](const ControllerSpec& s, int n) -> std::unique_ptr<Controller> {
    return std::make_unique<UchosmaController>(uchosma_gains_from_spec(s, n));
  };
  k.example = [](int n) {
    ControllerSpec s;
    if (n < 1) return ControllerSpec{"", "", "", {}};
    s.kind = "uchosma";
    // k_i + χ_i are the coefficients of (s + 3)^n (Hurwitz), with χ_i = k_i / 2 < k_i.
    auto a = detail::binomial_coefficients(n, 3.0);
    std::vector<double> kk(a.size()), chi(a.size());
    for (std::size_t i = 0; i < a.size(); ++i) {
      kk[i] = a[i] * 2.0 / 3.0;
      chi[i] = a[i] / 3.0;
    }
    // α closer to 1 for longer chains (Theorem 1 needs α near 1; α = 0.75 oscillates at n = 4).
    const double alpha = n >= 4 ? 0.85 : 0.75;
    s.params = {{"alpha", {alpha}}, {"k", kk}, {"chi", chi}, {"lambda", {4.4, 3.0}}, {"mu", {1.0, 1.0}}};
    return s;
  };
  k.variant_example = [example = k.example](int n, const std::string& variant) {
    if (variant != "fixed_time" || n < 1) return ControllerSpec{"", "", "", {}};
    // The kind's example plus a high-degree part (docs/theory.md §13): k∞_i the coefficients
    // of (s + 1)^n (Hurwitz), β halfway into (1, 1 + 1/(n − 1)) (1.5 for n = 1).
    ControllerSpec s = example(n);
    s.variant = variant;
    s.params["k_inf"] = detail::binomial_coefficients(n, 1.0);
    s.params["beta"] = {n == 1 ? 1.5 : 1.0 + 0.5 / (n - 1)};
    return s;
  };
  return k;
}

}  // namespace uchosma
