# SuiteSparse::KLU, an imported target for SuiteSparse's KLU (Debian: libsuitesparse-dev,
# whose 5.x packages ship no CMake config). Used by acausim's build and by its installed
# package config, so that a user's find_package(acausim) finds KLU the same way.
#
# With ACAUSIM_STATIC_SOLVERS (see CMakeLists.txt) the target is KLU's static archive with
# those of the libraries it calls (AMD, COLAMD, BTF, SuiteSparse_config), which a static
# archive does not name itself; otherwise the shared libklu, which names them.
if(NOT TARGET SuiteSparse::KLU)
  find_path(ACAUSIM_KLU_INCLUDE_DIR klu.h PATH_SUFFIXES suitesparse)
  if(ACAUSIM_STATIC_SOLVERS)
    set(_acausim_klu_parts klu amd colamd btf suitesparseconfig)
    set(_acausim_klu_archives "")
    foreach(part IN LISTS _acausim_klu_parts)
      find_library(ACAUSIM_${part}_ARCHIVE NAMES lib${part}.a)
      if(NOT ACAUSIM_${part}_ARCHIVE)
        message(FATAL_ERROR "acausim (ACAUSIM_STATIC_SOLVERS=ON) needs SuiteSparse's static lib${part}.a "
                            "(Debian: libsuitesparse-dev); configure with -DACAUSIM_STATIC_SOLVERS=OFF to link the shared libraries")
      endif()
      list(APPEND _acausim_klu_archives "${ACAUSIM_${part}_ARCHIVE}")
    endforeach()
    list(POP_FRONT _acausim_klu_archives ACAUSIM_KLU_LIBRARY)
  else()
    find_library(ACAUSIM_KLU_LIBRARY klu)
    set(_acausim_klu_archives "")
  endif()
  if(NOT ACAUSIM_KLU_INCLUDE_DIR OR NOT ACAUSIM_KLU_LIBRARY)
    message(FATAL_ERROR "acausim needs SuiteSparse's KLU (Debian: libsuitesparse-dev); klu.h or libklu was not found")
  endif()
  add_library(SuiteSparse::KLU UNKNOWN IMPORTED)
  set_target_properties(SuiteSparse::KLU PROPERTIES IMPORTED_LOCATION "${ACAUSIM_KLU_LIBRARY}"
                        INTERFACE_INCLUDE_DIRECTORIES "${ACAUSIM_KLU_INCLUDE_DIR}"
                        INTERFACE_LINK_LIBRARIES "${_acausim_klu_archives}")
endif()
