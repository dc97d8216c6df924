acausim_add_test(test_flywheel_biped ../../models/test_flywheel_biped.cpp)
acausim_add_test(test_foot_contact test_foot_contact.cpp)
