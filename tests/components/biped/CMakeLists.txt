acausim_add_test(test_flywheel_biped ../../models/test_flywheel_biped.cpp)
