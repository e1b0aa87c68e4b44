#pragma once
// The controller interface every law implements: a model is a const description (its
// per-trajectory state lives in the simulation), so one controller serves many threads.
//
// A controller reads the chain coordinates e_1..e_n of one loop (tracking errors,
// docs/theory.md §1) and its own internal state z (e.g. UCHOSMA's (I, v)), and returns the
// chain input
//   v_chain = law(e, z),    z' = internal_rate(e, z).
// The plant maps the chain input to its actuator (for chain plants u = g⁻¹ v_chain).
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "uchosma/controllers/comparison_laws.hpp"
#include "uchosma/controllers/super_twisting_law.hpp"
#include "uchosma/controllers/uchosma_loop.hpp"

namespace uchosma {

/// Controllers built as u = u0(e) + u_D(σ, v) with σ = e_n − I (UCHOSMA) or σ = e_1 with no I
/// (the super-twisting laws on a first-order loop) expose this split, so the `implicit` engine can
/// update the super-twisting part implicitly (docs/theory.md §11).
struct SuperTwistingSplit {
  SuperTwistingGains gains;
  int sigma_state = 0;  ///< index into e of the state σ is built from (n − 1)
  int integral_index = -1;  ///< index into z of I (I' = u0), or −1 when there is none
  int v_index = 0;          ///< index into z of v (v' = −λ2 φ2(σ))
};

/// What the vector engine needs of a law: which lane model (a template over the scalar type,
/// instantiated for SIMD lanes in lib/src/sim/vector/) and its gains as plain data. `none`: the
/// law has no lane model yet and runs on the scalar engines.
struct LaneLaw {
  enum class Kind {
    none, uchosma, nominal, linear, twisting, ctsmc, hostc, nested_hosm, quasi_continuous, super_twisting
  };
  Kind kind = Kind::none;
  UchosmaLaw uchosma;   ///< kind uchosma (UchosmaLoopModel)
  NominalLaw nominal;   ///< kind nominal (NominalLoopModel: Bhat–Bernstein)
  /// The comparison laws (controllers/comparison_laws.hpp), one each.
  LinearLaw linear;
  TwistingLaw twisting;
  CtsmcLaw ctsmc;
  HostcLaw hostc;
  NestedHosmLaw nested_hosm;
  QuasiContinuousLaw quasi_continuous;
  StaLaw super_twisting;  ///< kind super_twisting (SuperTwistingLoopModel: uniform_sta and sta)
};

class Controller {
 public:
  virtual ~Controller() = default;

  /// Registry name ("uchosma", "twisting", ...).
  virtual std::string_view kind() const = 0;
  /// Order n of the loop it controls (number of chain coordinates it reads).
  virtual int order() const = 0;
  /// Dimension of the internal state z (0 for static laws).
  virtual int internal_dim() const { return 0; }
  /// Initial internal state for the initial chain state e(0). Default: zeros.
  virtual void initial_internal(const double* e, double* z) const;
  /// The chain input for chain state e and internal state z.
  virtual double control(const double* e, const double* z) const = 0;
  /// z' for chain state e and internal state z. Default: nothing (internal_dim() == 0).
  virtual void internal_rate(const double* e, const double* z, double* dz) const;

  /// The law at (e, z) in one call: the chain input, z' (internal_dim() entries), σ (NaN for laws
  /// without a super-twisting part) and u0 (0 for laws without the split). Default: control(),
  /// internal_rate(), nominal() and σ from super_twisting(); laws with a template override it.
  virtual void evaluate(const double* e, const double* z, double* vchain, double* dz,
                        double* sigma, double* u0) const;
  /// One implicit step of length h > 0 (docs/theory.md §11) for laws with super_twisting(): from
  /// the explicit point's u0 and σ and the lumped disturbance F along the flow with the explicit
  /// input, the chain input to apply and the super-twisting part's next state (v, and I where the
  /// law has one); the caller has set z_next = z + h z' for the rest. Default: through the split.
  virtual void implicit_step(double h, const double* z, double u0, double sigma, double F,
                             double* vchain, double* z_next) const;
  /// The law's lane model for the vector engine (kind none by default).
  virtual LaneLaw lane_law() const { return {}; }

  /// The nominal part u0(e) when the law has the u0 + u_D split, else nullopt.
  virtual std::optional<double> nominal(const double* /*e*/) const { return std::nullopt; }
  /// The split for implicit integration; nullptr for laws without a super-twisting part.
  virtual const SuperTwistingSplit* super_twisting() const { return nullptr; }
  /// Estimate of the lumped disturbance (−v for UCHOSMA, paper eq. 7), when the law has one.
  virtual std::optional<double> disturbance_estimate(const double* /*z*/) const {
    return std::nullopt;
  }
  /// Extra initial-condition coordinates beyond the chain state. The super-twisting laws on a
  /// first-order loop (kinds uniform_sta, sta) return 1: their initial condition is (z1, z2) of
  /// paper eq. (5), z2 = v + F (F the lumped disturbance), so v(0) = z2(0) − F(0), and z2 counts
  /// for settling as well as z1. The simulation handles this through super_twisting().
  virtual int augmented_dim() const { return 0; }
  /// True when control(−e, −z) = −control(e, z) and internal_rate is odd too (contract tests).
  virtual bool is_odd() const { return true; }
  /// Whether the control signal is continuous in e (false for twisting; contract tests, reports).
  virtual bool is_continuous() const { return true; }

  /// One line with the law and its gains, for logs and reports.
  virtual std::string describe() const = 0;
};

}  // namespace uchosma
