#pragma once
// RAII owners of the SUNDIALS handles the `sampled` engine uses: own every handle, check
// every return code at the call site with the function's name in the message.
#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <stdexcept>
#include <string>

namespace uchosma::sim_detail {

/// Throws std::runtime_error naming the SUNDIALS function when flag < 0 (a broken environment or
/// misuse: outcomes of integration are handled by the caller, not here).
inline void check_sundials(int flag, const char* function) {
  if (flag < 0)
    throw std::runtime_error(std::string(function) + " failed with flag " + std::to_string(flag));
}

class SunContext {
 public:
  SunContext() { check_sundials(SUNContext_Create(nullptr, &ctx_), "SUNContext_Create"); }
  ~SunContext() {
    if (ctx_) SUNContext_Free(&ctx_);
  }
  SunContext(const SunContext&) = delete;
  SunContext& operator=(const SunContext&) = delete;
  SUNContext get() const { return ctx_; }

 private:
  SUNContext ctx_ = nullptr;
};

class SerialVector {
 public:
  SerialVector(sunindextype n, SUNContext ctx) : v_(N_VNew_Serial(n, ctx)) {
    if (!v_) throw std::runtime_error("N_VNew_Serial failed");
  }
  ~SerialVector() { N_VDestroy(v_); }
  SerialVector(const SerialVector&) = delete;
  SerialVector& operator=(const SerialVector&) = delete;
  N_Vector get() const { return v_; }
  double* data() const { return N_VGetArrayPointer(v_); }

 private:
  N_Vector v_;
};

class FixedPointSolver {
 public:
  FixedPointSolver(N_Vector y, SUNContext ctx) : s_(SUNNonlinSol_FixedPoint(y, 0, ctx)) {
    if (!s_) throw std::runtime_error("SUNNonlinSol_FixedPoint failed");
  }
  ~FixedPointSolver() { SUNNonlinSolFree(s_); }
  FixedPointSolver(const FixedPointSolver&) = delete;
  FixedPointSolver& operator=(const FixedPointSolver&) = delete;
  SUNNonlinearSolver get() const { return s_; }

 private:
  SUNNonlinearSolver s_;
};

class CvodeMemory {
 public:
  CvodeMemory(int lmm, SUNContext ctx) : mem_(CVodeCreate(lmm, ctx)) {
    if (!mem_) throw std::runtime_error("CVodeCreate failed");
  }
  ~CvodeMemory() { CVodeFree(&mem_); }
  CvodeMemory(const CvodeMemory&) = delete;
  CvodeMemory& operator=(const CvodeMemory&) = delete;
  void* get() const { return mem_; }

 private:
  void* mem_;
};

}  // namespace uchosma::sim_detail
