# tests/ps_analysis: unit tests of syncseg::ps_analysis, one executable per unit, plus
# regression tests for bugs found by them. Test cases tagged [long] are skipped under the
# sanitizers (see the lead's CI labels).

# NLopt's multistart residual search, the independent route two tests check all_orbits
# against: test support, so that only the tests need NLopt.
add_library(syncseg_ps_test_global_search STATIC global_residual_search.cpp)
target_include_directories(syncseg_ps_test_global_search PUBLIC ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(syncseg_ps_test_global_search
  PUBLIC syncseg::ps_analysis PRIVATE NLopt::nlopt syncseg_build_flags)

syncseg_add_test(ps_orbit_equations_test SOURCES orbit_equations_test.cpp LIBS syncseg::ps_analysis LABELS ps_analysis)
syncseg_add_test(ps_orbit_solver_test SOURCES orbit_solver_test.cpp LIBS syncseg_ps_test_global_search LABELS ps_analysis)
syncseg_add_test(ps_jacobian_test SOURCES jacobian_test.cpp LIBS syncseg::ps_analysis LABELS ps_analysis)
syncseg_add_test(ps_windows_test SOURCES windows_test.cpp LIBS syncseg::ps_analysis LABELS ps_analysis)
syncseg_add_test(ps_closed_forms_test SOURCES closed_forms_test.cpp LIBS syncseg::ps_analysis LABELS ps_analysis)
syncseg_add_test(ps_basin_test SOURCES basin_test.cpp LIBS syncseg::ps_analysis LABELS ps_analysis)
syncseg_add_test(ps_window_map_test SOURCES window_map_test.cpp LIBS syncseg::ps_analysis LABELS ps_analysis)
syncseg_add_test(ps_phase_histogram_test SOURCES phase_histogram_test.cpp LIBS syncseg::ps_analysis LABELS ps_analysis)
syncseg_add_test(ps_regression_window_singular_midpoint_test
                 SOURCES regression_window_singular_midpoint_test.cpp LIBS syncseg::ps_analysis LABELS ps_analysis)
syncseg_add_test(ps_regression_unique_pitchfork_kind_test
                 SOURCES regression_unique_pitchfork_kind_test.cpp LIBS syncseg::ps_analysis LABELS ps_analysis)
syncseg_add_test(ps_regression_orbits_near_pole_test
                 SOURCES regression_orbits_near_pole_test.cpp LIBS syncseg_ps_test_global_search LABELS ps_analysis)
syncseg_add_test(ps_regression_basin_start_below_plate_test
                 SOURCES regression_basin_start_below_plate_test.cpp LIBS syncseg::ps_analysis LABELS ps_analysis)
syncseg_add_test(ps_regression_window_near_pole_test
                 SOURCES regression_window_near_pole_test.cpp LIBS syncseg::ps_analysis LABELS ps_analysis)
syncseg_add_test(ps_regression_orbits_pole_zone_test
                 SOURCES regression_orbits_pole_zone_test.cpp LIBS syncseg::ps_analysis LABELS ps_analysis)
syncseg_add_test(ps_regression_orbits_below_pitchfork_test
                 SOURCES regression_orbits_below_pitchfork_test.cpp LIBS syncseg::ps_analysis LABELS ps_analysis)
syncseg_add_test(ps_regression_window_range_test
                 SOURCES regression_window_range_test.cpp LIBS syncseg::ps_analysis LABELS ps_analysis)
syncseg_add_test(ps_regression_window_grazing_departure_test
                 SOURCES regression_window_grazing_departure_test.cpp LIBS syncseg::ps_analysis LABELS ps_analysis)
syncseg_add_test(ps_regression_attractor_resolution_test
                 SOURCES regression_attractor_resolution_test.cpp LIBS syncseg::ps_analysis LABELS ps_analysis)
syncseg_add_test(ps_regression_window_step_work_test
                 SOURCES regression_window_step_work_test.cpp LIBS syncseg::ps_analysis LABELS ps_analysis)
syncseg_add_test(ps_precise_reference_test SOURCES precise_reference_test.cpp LIBS syncseg::ps_analysis LABELS ps_analysis)
syncseg_add_test(ps_window_reference_test SOURCES window_reference_test.cpp LIBS syncseg::ps_analysis LABELS ps_analysis)
syncseg_add_test(ps_regression_window_error_bound_test
                 SOURCES regression_window_error_bound_test.cpp LIBS syncseg::ps_analysis LABELS ps_analysis)
syncseg_add_test(ps_regression_unique_end_kind_test
                 SOURCES regression_unique_end_kind_test.cpp LIBS syncseg::ps_analysis LABELS ps_analysis)
syncseg_add_test(ps_regression_subnormal_frequency_test
                 SOURCES regression_subnormal_frequency_test.cpp LIBS syncseg::ps_analysis LABELS ps_analysis)
