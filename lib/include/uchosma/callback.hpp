#pragma once
// What a progress callback of uchosma::verify and uchosma::tune returns (uchosma/verify.hpp,
// uchosma/tune.hpp), after Ceres' IterationCallback: going on, or stopping the run cleanly. A
// stop is the same request as SIGINT to the programs: the run ends at its next stop point and
// returns what it has (a tune its best gains so far).
namespace uchosma {

enum class CallbackReturn {
  continue_run,  ///< go on
  stop,          ///< end the run at its next stop point, keeping what is done so far
};

}  // namespace uchosma
