# Chapter 3 tests beyond the GoogleTest executables (included by chapters/CMakeLists.txt).
# The chapter's agent algorithm in CI's sanitizer pass (cmake/ResbedProcess.cmake).
resbed_sanitizer_unit_tests(test_ch3_estimators)
# Chapter 3 designs (Omega, Omega_1, Omega_2, baseline): CVXOPT reaches the
# same optima as CSDP to 1e-6 (tools/bench_lmi.py exits 1 otherwise, 77 without CVXOPT).
add_test(NAME lmi_crosscheck_cvxopt_ch3
         COMMAND /usr/bin/python3 ${CMAKE_SOURCE_DIR}/tools/bench_lmi.py --resbed $<TARGET_FILE:resbed> --repeat 1
                 --ch3-scenario ${CMAKE_SOURCE_DIR}/scenarios/ch3_fdi.yaml
                 --ch3-scenario ${CMAKE_SOURCE_DIR}/scenarios/ch3_hinf_baseline.yaml)
set_tests_properties(lmi_crosscheck_cvxopt_ch3 PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS "unit;lmi")
