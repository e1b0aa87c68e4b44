# Headless Chromium check of the HTML report (README.md "Reports"), included from
# tests/CMakeLists.txt. The fixture test ReportTest.WritesThreeFilesThatParse writes the report into
# the folder given by UCHOSMA_REPORT_OUT; html_check_run.cmake then opens report.html in Debian's
# chromium (installed by scripts/setup). A missing chromium fails the test: it is not skipped.
if(TARGET test_verify)
  add_test(NAME verify_report_html
    COMMAND ${CMAKE_COMMAND}
      -DTEST_VERIFY=$<TARGET_FILE:test_verify>
      -DOUT_DIR=${CMAKE_CURRENT_BINARY_DIR}/verify_report_html
      -P ${CMAKE_CURRENT_LIST_DIR}/html_check_run.cmake)
  set_tests_properties(verify_report_html PROPERTIES TIMEOUT 180 LABELS verify)
endif()
