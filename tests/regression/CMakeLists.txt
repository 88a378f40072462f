# tests/regression: one file per core bug fixed, each failing before its fix.
syncseg_add_test(regression_contact_ulp_floor SOURCES contact_ulp_floor_test.cpp LIBS syncseg::core LABELS regression)
syncseg_add_test(regression_contact_band_margin SOURCES contact_band_margin_test.cpp LIBS syncseg::core LABELS regression)
syncseg_add_test(regression_restitution_ragged_rows SOURCES restitution_ragged_rows_test.cpp LIBS syncseg::core LABELS regression)
syncseg_add_test(regression_drive_subnormal_frequency SOURCES drive_subnormal_frequency_test.cpp LIBS syncseg::core LABELS regression)
syncseg_add_test(regression_impact_header_self_contained SOURCES impact_header_self_contained_test.cpp LIBS syncseg::core LABELS regression)
syncseg_add_test(regression_liftoff_rounding SOURCES liftoff_rounding_test.cpp LIBS syncseg::core LABELS regression)
syncseg_add_test(regression_unresolved_fall SOURCES unresolved_fall_test.cpp LIBS syncseg::core LABELS regression)
