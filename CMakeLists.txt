cmake_minimum_required(VERSION 3.25)
project(acausim VERSION 0.2.0 LANGUAGES CXX
        DESCRIPTION "Acausal, equation-based DAE simulation (SUNDIALS IDAS + KLU)")

# Usable three ways: as the top-level project (tests and benchmarks on), by add_subdirectory
# or FetchContent (only the libraries, nothing forced on the parent), and installed
# (find_package(acausim), see cmake/acausimConfig.cmake.in and examples/).
if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  # A default for a plain `cmake -S . -B build` of this project only; a parent's choice wins.
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type (default Release)" FORCE)
endif()

option(ACAUSIM_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ACAUSIM_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(ACAUSIM_BUILD_BENCH "Build the benchmark programs" ${PROJECT_IS_TOP_LEVEL})
option(ACAUSIM_BUILD_APPS "Build the acausim command-line program" ON)
option(ACAUSIM_INSTALL "Generate the install rules and the CMake package" ON)
option(ACAUSIM_WERROR "Treat warnings as errors" OFF)
# SUNDIALS and SuiteSparse from their static archives (the Debian -dev packages ship both):
# a process then maps 9 fewer shared libraries and resolves none of their symbols at start,
# about 1 ms of the 4-5 ms a short `acausim run` takes (bench/README.md, "Process start").
# The libraries are linked into the acausim program and, through the package, into a user's.
option(ACAUSIM_STATIC_SOLVERS "Link SUNDIALS and SuiteSparse (KLU) from their static archives" ON)
# The acausim program (and the bench's hand-written reference, to compare like with like)
# with libstdc++ and libgcc linked in: another 0.6-0.9 ms of dynamic loading and symbol
# binding saved per process. The plugins (MPI, Cairo) keep the shared runtime; their
# interfaces are C (batch/MpiPlugin.h, apps/pictures/CairoPlugin.h), so no C++ object
# crosses between the two. Not with the sanitizers, whose runtimes expect the shared one.
option(ACAUSIM_STATIC_RUNTIME "Link the acausim program with the C++ runtime's static archives" ON)
function(acausim_link_static_runtime target)
  if(ACAUSIM_STATIC_RUNTIME AND NOT ACAUSIM_SANITIZE AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_link_options(${target} PRIVATE -static-libstdc++ -static-libgcc)
  endif()
endfunction()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
include(GNUInstallDirs)
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)

# Warnings and sanitizers for acausim's own code (directory scope: a parent project's
# targets are not affected).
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

# ---- dependencies (Debian: libsundials-dev libsuitesparse-dev libeigen3-dev nlohmann-json3-dev
#      libcairo2-dev; optional openmpi-bin libopenmpi-dev; the tests also use libmatio-dev as the
#      reference implementation of the .mat format, which acausim writes and reads itself, and
#      chromium for the test that opens a report in a browser) ----
# IDAS (IDA with forward sensitivities) for DAEs; CVODE and ARKODE for the ODE integrators (issue 17; CVODE's library holds the
# fixed-point nonlinear solver of its Adams mode).
find_package(SUNDIALS REQUIRED COMPONENTS idas cvode arkode nvecserial sunlinsoldense sunmatrixsparse sunmatrixdense)
if(ACAUSIM_STATIC_SOLVERS)
  set(ACAUSIM_SUNDIALS_LINKAGE _static)  # SUNDIALS::idas_static ... (SUNDIALS::idas is the shared one)
else()
  set(ACAUSIM_SUNDIALS_LINKAGE "")
endif()
set(ACAUSIM_SUNDIALS_TARGETS "")
foreach(part idas cvode arkode nvecserial sunlinsoldense sunmatrixsparse sunmatrixdense)
  list(APPEND ACAUSIM_SUNDIALS_TARGETS SUNDIALS::${part}${ACAUSIM_SUNDIALS_LINKAGE})
endforeach()
find_package(Eigen3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)
find_package(nlohmann_json REQUIRED)
# KLU itself (SuiteSparse), for engine/solve/KluLinearSolver: ordering once per pattern and
# a fresh factorization per matrix, which SUNDIALS' KLU module cannot do.
include(acausimFindKLU)
find_package(MPI COMPONENTS CXX QUIET)
option(ACAUSIM_MPI "Build the MPI mode of the sweep (OpenMPI: openmpi-bin, libopenmpi-dev)" ${MPI_CXX_FOUND})
if(ACAUSIM_MPI AND NOT MPI_CXX_FOUND)
  message(FATAL_ERROR "ACAUSIM_MPI=ON but no MPI for C++ was found: install openmpi-bin and libopenmpi-dev, or pass -DACAUSIM_MPI=OFF")
endif()

# ---- include layout: every header is included as <acausim/ROOM/...>, in the tree as
#      installed, so that acausim's engine/ or models/ never collide with a user's ----
set(ACAUSIM_INCLUDE_ROOT ${PROJECT_BINARY_DIR}/include)
file(MAKE_DIRECTORY ${ACAUSIM_INCLUDE_ROOT})
if(NOT EXISTS ${ACAUSIM_INCLUDE_ROOT}/acausim)
  file(CREATE_LINK ${PROJECT_SOURCE_DIR} ${ACAUSIM_INCLUDE_ROOT}/acausim SYMBOLIC)
endif()
set(ACAUSIM_GENERATED_ROOT ${PROJECT_BINARY_DIR}/generated)
configure_file(cmake/Version.h.in ${ACAUSIM_GENERATED_ROOT}/acausim/Version.h @ONLY)

# acausim_library(NAME EXPORT_NAME sources...): a library of one room, its headers under
# <acausim/...>, exported as acausim::EXPORT_NAME (and aliased so for add_subdirectory).
function(acausim_library name export_name)
  add_library(${name} ${ARGN})
  add_library(acausim::${export_name} ALIAS ${name})
  set_target_properties(${name} PROPERTIES EXPORT_NAME ${export_name} POSITION_INDEPENDENT_CODE ON)
  target_compile_features(${name} PUBLIC cxx_std_20)
  target_include_directories(${name} PUBLIC
    $<BUILD_INTERFACE:${ACAUSIM_INCLUDE_ROOT}> $<BUILD_INTERFACE:${ACAUSIM_GENERATED_ROOT}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
endfunction()

# ---- engine: expressions, structure, compilation, simulation; knows nothing of mechanics ----
file(GLOB_RECURSE ACAUSIM_ENGINE_SOURCES CONFIGURE_DEPENDS engine/*.cpp)
acausim_library(acausim_engine engine ${ACAUSIM_ENGINE_SOURCES})
if(ACAUSIM_SANITIZE)  # a program linking the sanitized libraries needs the runtimes too
  target_link_options(acausim_engine INTERFACE -fsanitize=address,undefined)
endif()
# engine/plugin/PluginLoader.cpp finds acausim's dlopen plugins (the MPI one, the Cairo one)
# beside the program, in ../LIBDIR/acausim/ from it, through the program's RUNPATH (a program
# linked against the installed package gets PREFIX/LIBDIR/acausim there, below), in this build
# tree (where every plugin is built, beside the acausim program) and in the configured prefix.
set_source_files_properties(engine/plugin/PluginLoader.cpp PROPERTIES COMPILE_DEFINITIONS
    "ACAUSIM_PLUGIN_BUILD_DIR=\"${PROJECT_BINARY_DIR}\";ACAUSIM_PLUGIN_INSTALL_DIR=\"${CMAKE_INSTALL_FULL_LIBDIR}/acausim\";ACAUSIM_INSTALL_LIBDIR=\"${CMAKE_INSTALL_LIBDIR}\"")
target_link_options(acausim_engine INTERFACE "$<INSTALL_INTERFACE:LINKER:-rpath,$<INSTALL_PREFIX>/${CMAKE_INSTALL_LIBDIR}/acausim>")
target_link_libraries(acausim_engine
  PUBLIC Threads::Threads ${CMAKE_DL_LIBS}
  PRIVATE SuiteSparse::KLU ${ACAUSIM_SUNDIALS_TARGETS} $<BUILD_INTERFACE:Eigen3::Eigen>
          $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)

# ---- components: the modelling libraries; know nothing of IDA ----
file(GLOB_RECURSE ACAUSIM_COMPONENT_SOURCES CONFIGURE_DEPENDS components/*.cpp)
acausim_library(acausim_components components ${ACAUSIM_COMPONENT_SOURCES})
target_link_libraries(acausim_components PUBLIC acausim_engine)

# ---- models: the built-in models and their registry; models only ----
file(GLOB ACAUSIM_MODEL_SOURCES CONFIGURE_DEPENDS models/*.cpp)
acausim_library(acausim_models models ${ACAUSIM_MODEL_SOURCES})
target_link_libraries(acausim_models PUBLIC acausim_components)

# ---- pictures: plots, stick figures and run reports from result files; SVG written here,
#      PNG through Cairo (Debian libcairo2-dev); knows nothing of IDA ----
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
file(GLOB ACAUSIM_PICTURES_SOURCES CONFIGURE_DEPENDS apps/pictures/*.cpp)
acausim_library(acausim_pictures pictures ${ACAUSIM_PICTURES_SOURCES})
target_link_libraries(acausim_pictures PUBLIC acausim_engine PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
# Cairo is behind a plugin, libacausim_cairo.so (apps/pictures/CairoPlugin.h), that the
# pictures library loads with dlopen on the first PNG or text measurement
# (apps/pictures/CairoLoader.h): nothing else links Cairo, so `acausim list` or a CSV run
# loads none of Cairo's 19 libraries (pixman, fontconfig, freetype, libpng, xcb, X11, ...).
add_library(acausim_cairo MODULE apps/pictures/cairo_plugin/CairoPlugin.cpp)
target_include_directories(acausim_cairo PRIVATE ${ACAUSIM_INCLUDE_ROOT})
target_link_libraries(acausim_cairo PRIVATE PkgConfig::CAIRO)
set_target_properties(acausim_cairo PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR} CXX_VISIBILITY_PRESET hidden)
add_dependencies(acausim_pictures acausim_cairo)  # a runtime dependency of every program with pictures

# ---- batch: the sweep runner over any registry (threads, shards, resume, MPI, merge) ----
file(GLOB ACAUSIM_BATCH_SOURCES CONFIGURE_DEPENDS batch/*.cpp)
acausim_library(acausim_batch batch ${ACAUSIM_BATCH_SOURCES})
target_link_libraries(acausim_batch PUBLIC acausim_engine PRIVATE acausim_pictures $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)
# MPI is behind a plugin, libacausim_mpi.so (batch/MpiPlugin.h), that `sweep --mpi` loads
# with dlopen (batch/MpiTransport.h) where engine/plugin/PluginLoader.h looks: nothing else
# links MPI, so a process that does not use --mpi loads none of it.
if(ACAUSIM_MPI)
  set_source_files_properties(batch/MpiTransport.cpp PROPERTIES COMPILE_DEFINITIONS ACAUSIM_HAVE_MPI)
  message(STATUS "acausim: MPI sweep mode on (MPI ${MPI_CXX_VERSION}, ${MPIEXEC_EXECUTABLE}; plugin libacausim_mpi.so)")
  add_library(acausim_mpi MODULE batch/mpi_plugin/MpiPlugin.cpp)
  target_include_directories(acausim_mpi PRIVATE ${ACAUSIM_INCLUDE_ROOT})
  target_link_libraries(acausim_mpi PRIVATE MPI::MPI_CXX)
  set_target_properties(acausim_mpi PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR} CXX_VISIBILITY_PRESET hidden)
  add_dependencies(acausim_batch acausim_mpi)  # a runtime dependency of every program with the batch runner
else()
  message(STATUS "acausim: MPI sweep mode off (no MPI found or -DACAUSIM_MPI=OFF); sweep --mpi will say so")
endif()

# ---- workprecision: integrators' work against precision on any model (issue 17) ----
file(GLOB ACAUSIM_WORKPRECISION_SOURCES CONFIGURE_DEPENDS apps/workprecision/*.cpp)
acausim_library(acausim_workprecision workprecision ${ACAUSIM_WORKPRECISION_SOURCES})
target_link_libraries(acausim_workprecision PUBLIC acausim_engine)

# ---- cli: the command line as a library (list, describe, run, sweep, sweep-merge, linearize,
#      workprecision, plot, draw, report) ----
file(GLOB ACAUSIM_CLI_SOURCES CONFIGURE_DEPENDS apps/cli/*.cpp)
acausim_library(acausim_cli cli ${ACAUSIM_CLI_SOURCES})
target_link_libraries(acausim_cli PUBLIC acausim_batch acausim_workprecision acausim_pictures acausim_engine PRIVATE $<BUILD_INTERFACE:nlohmann_json::nlohmann_json>)

# ---- acausim::acausim: everything a user's program links ----
add_library(acausim_all INTERFACE)
add_library(acausim::acausim ALIAS acausim_all)
set_target_properties(acausim_all PROPERTIES EXPORT_NAME acausim)
target_link_libraries(acausim_all INTERFACE acausim_cli acausim_workprecision acausim_batch acausim_pictures acausim_models acausim_components acausim_engine)

# ---- apps: the acausim program over the built-in models ----
if(ACAUSIM_BUILD_APPS)
  add_executable(acausim apps/acausim/main.cpp)
  target_link_libraries(acausim PRIVATE acausim_cli acausim_models)
  acausim_link_static_runtime(acausim)
endif()

if(ACAUSIM_INSTALL)
  include(acausimInstall)
endif()

if(ACAUSIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ACAUSIM_BUILD_BENCH)
  add_subdirectory(bench)
endif()
