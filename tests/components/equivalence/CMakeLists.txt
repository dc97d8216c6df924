acausim_add_test(test_dynamic_equivalence test_dynamic_equivalence.cpp)
acausim_add_test(test_equivalence_models ../../models/test_equivalence_models.cpp)
