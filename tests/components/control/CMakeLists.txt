acausim_add_test(test_blocks test_blocks.cpp)
