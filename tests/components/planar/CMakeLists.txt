acausim_add_test(test_planar test_planar.cpp)
