acausim_add_test(test_dynamic_equivalence test_dynamic_equivalence.cpp)
acausim_add_test(test_equivalence_models ../../models/test_equivalence_models.cpp)
acausim_add_test(test_capture_point_rimless ../../models/test_capture_point_rimless.cpp)
acausim_add_test(test_pendulum_on_base ../../models/test_pendulum_on_base.cpp)
