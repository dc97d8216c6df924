find_package(GTest REQUIRED)
include(GoogleTest)

# acausim_add_test(NAME source...): one GoogleTest executable, registered with ctest per test.
function(acausim_add_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE acausim_models GTest::gtest GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endfunction()

acausim_add_test(test_structure
  engine/structure/test_matching.cpp
  engine/structure/test_pantelides.cpp
  engine/structure/test_dummy_derivatives.cpp
  engine/structure/test_block_triangular.cpp)
acausim_add_test(test_expr engine/expr/test_expression.cpp engine/expr/test_differentiation.cpp)
acausim_add_test(test_model engine/model/test_flatten.cpp)
acausim_add_test(test_transform engine/transform/test_alias_elimination.cpp engine/transform/test_index_reduction.cpp engine/transform/test_balance_check.cpp)
acausim_add_test(test_compile engine/compile/test_tape.cpp engine/compile/test_tape_specialization.cpp engine/compile/test_jacobian.cpp)
acausim_add_test(test_solve engine/solve/test_simulation.cpp engine/solve/test_errors.cpp engine/solve/test_events.cpp
  engine/solve/test_explicit_elimination.cpp)
acausim_add_test(test_models models/test_models.cpp models/test_command_line.cpp)

file(GLOB ACAUSIM_EXTRA_TEST_DIRS LIST_DIRECTORIES true ${CMAKE_CURRENT_SOURCE_DIR}/components/*)
foreach(dir ${ACAUSIM_EXTRA_TEST_DIRS})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
add_subdirectory(batch)
