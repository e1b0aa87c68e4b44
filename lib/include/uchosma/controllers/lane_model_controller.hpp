#pragma once
// A controller whose law is a loop model on plain data (controllers/comparison_laws.hpp): the
// scalar engines' evaluate and the vector engine's lane_law both come from that one model.
#include "uchosma/controllers/controller.hpp"

namespace uchosma {

/// Model: the loop model; K and Slot: its LaneLaw kind and member. The derived constructor sets
/// law_ from its validated gains.
template <class Model, LaneLaw::Kind K, typename Model::Params LaneLaw::*Slot>
class LaneModelController : public Controller {
 public:
  void evaluate(const double* e, const double* z, double* vchain, double* dz, double* sigma,
                double* u0) const override {
    Model::evaluate(law_, e, z, vchain, dz, sigma, u0);
  }
  /// The model's implicit step (a no-op for laws without a super-twisting part, as the default).
  void implicit_step(double h, const double* z, double u0, double sigma, double F, double* vchain,
                     double* z_next) const override {
    Model::implicit_step(law_, h, z, u0, sigma, F, vchain, z_next);
  }
  LaneLaw lane_law() const override {
    LaneLaw l;
    l.kind = K;
    l.*Slot = law_;
    return l;
  }

 protected:
  typename Model::Params law_;
};

}  // namespace uchosma
