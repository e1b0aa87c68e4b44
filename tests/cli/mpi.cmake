# The programs under MPI (docs/cluster.md): mpirun -n 3 against the one-process run, bad input on
# every rank, an interrupted tune (mpi_check.py). Label "mpi" (ctest -L mpi). Only in an MPI build
# with an mpirun; 3-25 s each (the verify's Lemma 1 search is most of it).
if(UCHOSMA_MPI AND MPIEXEC_EXECUTABLE)
  set(_mpi ${UCHOSMA_CLI_TEST_DIR}/mpi_check.py)
  set(_mw ${CMAKE_CURRENT_BINARY_DIR}/mpi_work)
  set(_small ${UCHOSMA_TESTS_DIR}/reliability/small_chain.toml)
  add_test(NAME cli.mpi.verify_identical
           COMMAND python3 ${_mpi} verify ${MPIEXEC_EXECUTABLE} $<TARGET_FILE:uchosma-verify>
                   ${UCHOSMA_CLI_TEST_DIR}/mpi_chain.toml ${_mw}/verify)
  add_test(NAME cli.mpi.sim_identical
           COMMAND python3 ${_mpi} sim ${MPIEXEC_EXECUTABLE} $<TARGET_FILE:uchosma-sim> ${_small} ${_mw}/sim)
  add_test(NAME cli.mpi.bad_input
           COMMAND python3 ${_mpi} bad ${MPIEXEC_EXECUTABLE} $<TARGET_FILE:uchosma-verify> ${_small} ${_mw}/bad)
  set(_mpi_tests cli.mpi.verify_identical cli.mpi.sim_identical cli.mpi.bad_input)
  if(TARGET uchosma-tune)
    add_test(NAME cli.mpi.tune_identical
             COMMAND python3 ${_mpi} tune ${MPIEXEC_EXECUTABLE} $<TARGET_FILE:uchosma-tune>
                     ${UCHOSMA_TESTS_DIR}/tuner/tiny.toml ${_mw}/tune)
    add_test(NAME cli.mpi.tune_interrupt
             COMMAND python3 ${_mpi} interrupt ${MPIEXEC_EXECUTABLE} $<TARGET_FILE:uchosma-tune>
                     ${UCHOSMA_TESTS_DIR}/tuner/tiny.toml ${_mw}/interrupt)
    list(APPEND _mpi_tests cli.mpi.tune_identical cli.mpi.tune_interrupt)
  endif()
  # Three ranks each: not beside one another on a two-core machine.
  set_tests_properties(${_mpi_tests} PROPERTIES LABELS "cli;mpi" TIMEOUT 300 RESOURCE_LOCK mpi)
endif()
