# tests/sim/tune: the tuner library (qsmf::tune) and its validation against the truth.
add_executable(qsmf_tune_tests test_mask.cpp test_noise.cpp test_score.cpp test_tune.cpp test_format.cpp
                               test_validate.cpp test_sim_row.cpp test_kalman_ratio.cpp
                               test_derivative.cpp test_stage_score.cpp test_gated_score.cpp
                               test_steps.cpp)
target_link_libraries(qsmf_tune_tests PRIVATE qsmf::tune qsmf::tune_validate GTest::gtest_main qsmf::warnings)
target_compile_definitions(qsmf_tune_tests PRIVATE QSMF_TUNE_GOLDEN="${CMAKE_CURRENT_SOURCE_DIR}/golden")
gtest_discover_tests(qsmf_tune_tests TEST_PREFIX tune. PROPERTIES LABELS sim DISCOVERY_TIMEOUT 60)

# The golden files are what the committed Python reference writes now.
add_test(NAME tune.golden_are_current
  COMMAND ${CMAKE_COMMAND} -DPYTHON=${QSMF_PYTHON} -DSCRIPT=${CMAKE_CURRENT_SOURCE_DIR}/reference/score_reference.py
          -DGOLDEN=${CMAKE_CURRENT_SOURCE_DIR}/golden -DOUT=${CMAKE_CURRENT_BINARY_DIR}/golden
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_golden.cmake)
set_tests_properties(tune.golden_are_current PROPERTIES LABELS "sim;tune")

# The validation against the truth on a fixed seed set (deterministic), over the classes the
# README recommends qsmf for: the objective value's x1/x1-oracle ratio (issue 10's targets: median
# <= 1.05, worst <= 1.25), the objective derivative's x2/x2-oracle (issue 20's: median <= 1.05,
# worst <= 1.30) and the objective both's larger ratio over the best compromise a truth-seeing grid
# finds (median <= 1.05). Seeds 1-3 of every class, about 7 s; the full table of docs/tuning.md
# (seeds 1-12) is sim/tune/validate/validate.sh.
add_test(NAME tune.validation COMMAND $<TARGET_FILE:qsmf-tune-validate> --seeds 3 --check --max-median 1.05
                                      --max-worst 1.25 --max-median-d 1.05 --max-worst-d 1.30 --max-both 1.05)
set_tests_properties(tune.validation PROPERTIES LABELS "sim;tune" TIMEOUT 300)

# Issue 23's velocity estimators on a fixed seed set: on seeds 1-3 of the recommended classes and
# of steps-spikes, the velocity qsmf-tune --objective derivative chooses (qsmf's x2, the velocity
# stage or the gated stage) has a median x2 RMSE within 1.02 of the better of the qsmf-x2 oracle
# and the Kalman filter's oracle on every class (issue 23's target is 1.05; measured at most 1.000
# on the recommended classes since the gated stage is chosen, 1.016 before; 0.53 on steps-spikes,
# 386 before its steps were taken out of x2's reference and coasting gated stages refused). About
# 11 s; the full table of docs/tuning.md is sim/tune/validate/validate.sh.
add_test(NAME tune.validation_velocity
  COMMAND $<TARGET_FILE:qsmf-tune-validate> --seeds 3 --objective derivative --velocity-estimators
          --class ultrasonic-0cm,ultrasonic-80cm,false-echoes,encoder-velocity,bursts-dense,dropouts,heavy-tailed,encoder-counts,steps-spikes
          --check --max-median-d 1.05 --max-worst-d 1.30 --max-velocity 1.02)
set_tests_properties(tune.validation_velocity PROPERTIES LABELS "sim;tune" TIMEOUT 300)

# Issue 21's AutoFilter against the truth (qsmf-auto-validate, docs/tuning.md "Self-tuning") on
# seeds 1-2, with the search AutoParams default to (hill for the objective value): a guard against
# getting worse, NOT the issue's targets, which it misses today (24 seeds: changing classes median
# 1.16 against <= 1.15; stationary 1.06 within <= 1.10, but worst 6.6 against <= 1.30): the
# changing classes' median worst-regime ratio <= 1.35, the recommended stationary classes'
# median <= 1.3 and their worst <= 6 (at a memory of a tenth of each recording; measured on these
# seeds 1.15, 1.18 and 3.4; 1.17, 1.12 and 3.4 before the hill's lag CUSUM, which is better on 24
# seeds). About 3 s; the full table is sim/tune/validate/auto_validate.sh's.
add_test(NAME tune.auto_validation COMMAND $<TARGET_FILE:qsmf-auto-validate> --seeds 2 --part all
                                          --memory-fraction 0.1 --check --max-changing 1.35
                                          --max-median 1.3 --max-worst 6 --no-beat-single)
set_tests_properties(tune.auto_validation PROPERTIES LABELS "sim;tune" TIMEOUT 300)
# The same guard for the ladder (--search ladder, the search of the objective derivative, of
# adapt_alpha and of the fixed-point FixedAutoFilter): on these seeds 1.28, 1.24 and 7.7 (24 seeds:
# 1.34 and 1.18, worst 9.4); limits 1.6, 1.5 and 12. About 3 s.
add_test(NAME tune.auto_validation_ladder COMMAND $<TARGET_FILE:qsmf-auto-validate> --seeds 2
                                                 --part all --memory-fraction 0.1 --search ladder
                                                 --check --max-changing 1.6 --max-median 1.5
                                                 --max-worst 12 --no-beat-single)
set_tests_properties(tune.auto_validation_ladder PROPERTIES LABELS "sim;tune" TIMEOUT 300)
# The stationary classes' seed 5 (the default search): ultrasonic-0cm's first move after a rest
# came 8.8 times the offline tuner's error while the lag guard ignored a run it took for an
# impulse's way back (auto_filter.hpp, "Only after an impulse off the tracker too"); 3.46 since,
# the other classes at most 2.61. Worst <= 5, median <= 1.3 (measured 1.00). Under a second.
add_test(NAME tune.auto_validation_lag_onset COMMAND $<TARGET_FILE:qsmf-auto-validate>
                                                    --first-seed 5 --seeds 1 --part stationary
                                                    --memory-fraction 0.1 --check
                                                    --max-median 1.3 --max-worst 5)
set_tests_properties(tune.auto_validation_lag_onset PROPERTIES LABELS "sim;tune" TIMEOUT 300)
