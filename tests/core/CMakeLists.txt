# tests/core: unit tests of syncseg::core, one executable per unit.
syncseg_add_test(core_params_test SOURCES params_test.cpp LIBS syncseg::core LABELS core)
syncseg_add_test(core_plates_test SOURCES plates_test.cpp LIBS syncseg::core LABELS core)
syncseg_add_test(core_impact_test SOURCES impact_test.cpp LIBS syncseg::core LABELS core)
syncseg_add_test(core_contact_test SOURCES contact_test.cpp LIBS syncseg::core LABELS core)
syncseg_add_test(core_bounce_engine_test SOURCES bounce_engine_test.cpp LIBS syncseg::core LABELS core)
syncseg_add_test(core_chatter_test SOURCES chatter_test.cpp LIBS syncseg::core LABELS core)
syncseg_add_test(core_fig1_test SOURCES fig1_test.cpp LIBS syncseg::core LABELS core)
syncseg_add_test(core_random_test SOURCES random_test.cpp LIBS syncseg::core LABELS core)
