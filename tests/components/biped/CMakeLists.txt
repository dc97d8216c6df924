acausim_add_test(test_flywheel_biped ../../models/test_flywheel_biped.cpp)
acausim_add_test(test_foot_contact test_foot_contact.cpp)
# The 12-gait sweep (two threads, about a minute in Release on a loaded 2-core machine).
add_executable(test_flywheel_biped_sweep ../../models/test_flywheel_biped_sweep.cpp)
target_link_libraries(test_flywheel_biped_sweep PRIVATE acausim_models GTest::gtest GTest::gtest_main)
target_include_directories(test_flywheel_biped_sweep PRIVATE ${PROJECT_SOURCE_DIR})
gtest_discover_tests(test_flywheel_biped_sweep DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
