cmake_minimum_required(VERSION 3.25)
project(acausim VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ACAUSIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ACAUSIM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ACAUSIM_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(ACAUSIM_WERROR "Treat warnings as errors" OFF)

add_compile_options(-Wall -Wextra)
# GCC 12 reports -Wrestrict false positives inside libstdc++ for "literal" + std::string
# (GCC bug 105329); they are not about our code.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  add_compile_options(-Wno-restrict)
endif()
if(ACAUSIM_WERROR)
  add_compile_options(-Werror)
endif()
if(ACAUSIM_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(SUNDIALS REQUIRED COMPONENTS ida nvecserial sunlinsoldense sunmatrixsparse sunmatrixdense)
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(MATIO REQUIRED IMPORTED_TARGET matio)
# KLU itself (SuiteSparse), for engine/solve/KluLinearSolver: ordering once per pattern and
# a fresh factorization per matrix, which SUNDIALS' KLU module cannot do.
find_path(KLU_INCLUDE_DIR klu.h PATH_SUFFIXES suitesparse REQUIRED)
find_library(KLU_LIBRARY klu REQUIRED)

# ---- engine: knows nothing of mechanics ----
add_library(acausim_engine
  engine/expr/Expression.cpp
  engine/expr/Transform.cpp
  engine/expr/Differentiation.cpp
  engine/model/Component.cpp
  engine/model/FlatSystem.cpp
  engine/model/Flatten.cpp
  engine/structure/Matching.cpp
  engine/structure/Pantelides.cpp
  engine/structure/DummyDerivatives.cpp
  engine/structure/BlockTriangular.cpp
  engine/transform/BalanceCheck.cpp
  engine/transform/AliasElimination.cpp
  engine/transform/IndexReduction.cpp
  engine/compile/Tape.cpp
  engine/compile/TapeSpecialization.cpp
  engine/compile/SymbolicJacobian.cpp
  engine/compile/EventExtraction.cpp
  engine/compile/CompiledModel.cpp
  engine/solve/ParameterValues.cpp
  engine/solve/Initialization.cpp
  engine/solve/IntegratorLayout.cpp
  engine/solve/ResultSink.cpp
  engine/solve/ExplicitElimination.cpp
  engine/solve/KluLinearSolver.cpp
  engine/solve/Simulation.cpp
  engine/io/CsvWriter.cpp
  engine/io/SummaryJson.cpp
  engine/io/MatWriter.cpp
)
target_include_directories(acausim_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(acausim_engine PRIVATE ${KLU_INCLUDE_DIR})
target_link_libraries(acausim_engine
  PUBLIC Threads::Threads
  PRIVATE PkgConfig::MATIO ${KLU_LIBRARY} SUNDIALS::ida SUNDIALS::nvecserial SUNDIALS::sunlinsoldense
          SUNDIALS::sunmatrixsparse SUNDIALS::sunmatrixdense Eigen3::Eigen)

# ---- components: knows nothing of IDA ----
file(GLOB_RECURSE ACAUSIM_COMPONENT_SOURCES CONFIGURE_DEPENDS components/*.cpp)
add_library(acausim_components ${ACAUSIM_COMPONENT_SOURCES})
target_link_libraries(acausim_components PUBLIC acausim_engine)

# ---- models: runnable examples built only from components, plus the command ----
file(GLOB ACAUSIM_MODEL_SOURCES CONFIGURE_DEPENDS models/*.cpp)
list(FILTER ACAUSIM_MODEL_SOURCES EXCLUDE REGEX ".*/main\\.cpp$")
# The MPI mode of `acausim sweep` (models/SweepMpi.h): optional, on when MPI is found.
find_package(MPI COMPONENTS CXX QUIET)
option(ACAUSIM_MPI "Build the MPI mode of acausim sweep (OpenMPI: openmpi-bin, libopenmpi-dev)" ${MPI_CXX_FOUND})
if(ACAUSIM_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "ACAUSIM_MPI=ON but no MPI for C++ was found: install openmpi-bin and libopenmpi-dev, or pass -DACAUSIM_MPI=OFF")
endif()
if(ACAUSIM_MPI)
  message(STATUS "acausim: MPI sweep mode on (MPI ${MPI_CXX_VERSION}, ${MPIEXEC_EXECUTABLE})")
else()
  message(STATUS "acausim: MPI sweep mode off (no MPI found or -DACAUSIM_MPI=OFF); acausim sweep --mpi will say so")
  list(FILTER ACAUSIM_MODEL_SOURCES EXCLUDE REGEX ".*/SweepMpi\\.cpp$")
endif()
add_library(acausim_models ${ACAUSIM_MODEL_SOURCES})
target_link_libraries(acausim_models PUBLIC acausim_components)
if(ACAUSIM_MPI)
  target_link_libraries(acausim_models PRIVATE MPI::MPI_CXX)
  target_compile_definitions(acausim_models PRIVATE ACAUSIM_HAVE_MPI)
endif()

add_executable(acausim models/main.cpp)
target_link_libraries(acausim PRIVATE acausim_models)

enable_testing()
if(ACAUSIM_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(ACAUSIM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
