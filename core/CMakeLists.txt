# libcspm_core: interfaces, registry, plugin loader, particle store, deck, time loop, output,
# summary.json and the exact solutions. Plugins and the cspm program link it.
configure_file(include/cspm/version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/cspm/version.hpp @ONLY)

file(GLOB_RECURSE CSPM_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# The MPI layer (src/mpi/) only in a CSPM_MPI build.
if(NOT CSPM_MPI)
  list(FILTER CSPM_CORE_SOURCES EXCLUDE REGEX "/src/mpi/")
endif()
add_library(cspm_core SHARED ${CSPM_CORE_SOURCES})
add_library(cspm::core ALIAS cspm_core)
set_target_properties(cspm_core PROPERTIES EXPORT_NAME core VERSION ${PROJECT_VERSION}
                                           SOVERSION ${PROJECT_VERSION_MAJOR})
target_include_directories(cspm_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# The core's own helpers (internal/cspm_internal), shared with the built-in plugins, not installed.
target_include_directories(cspm_core PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/internal)
# Boost.DLL on std::filesystem: no Boost.Filesystem library to link (or to install).
target_compile_definitions(cspm_core PUBLIC BOOST_DLL_USE_STD_FS
  PRIVATE CSPM_PLUGIN_SUBDIR="${CSPM_PLUGIN_SUBDIR}")
target_link_libraries(cspm_core
  PUBLIC Eigen3::Eigen Boost::headers spdlog::spdlog OpenMP::OpenMP_CXX
  PRIVATE cspm_warnings nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS}
          VTK::CommonCore VTK::CommonDataModel VTK::IOXML)
if(CSPM_MPI)
  # PRIVATE: no plugin and no installed header sees MPI. CSPM_SORTED_ROWS: every neighbour row in
  # ascending index order, so that a rank's rows are summed in the single process's order.
  target_link_libraries(cspm_core PRIVATE MPI::MPI_C)
  target_compile_definitions(cspm_core PRIVATE CSPM_MPI CSPM_SORTED_ROWS OMPI_SKIP_MPICXX MPICH_SKIP_MPICXX)
endif()
if(NOT CSPM_FUZZ)  # the fuzzer's sanitizer and coverage runtimes are in its executable
  target_link_options(cspm_core PRIVATE -Wl,--no-undefined)
endif()
# PUBLIC: plugins (in-tree and built against an installed cspm) get the same instruction set,
# hence the same Eigen alignment, as the core they are loaded into. No contraction into FMA:
# a loop's vector body and its scalar remainder would round differently, and results would
# depend on where a row or a thread's range starts.
if(CSPM_NATIVE)
  target_compile_options(cspm_core PUBLIC -march=native -ffp-contract=off)
endif()
# The grad W loop of the pair pass vectorises only if its r > 0 test may run unconditionally.
# -fno-trapping-math changes no value (only FP exception flags may differ).
set_source_files_properties(src/neighbours.cpp PROPERTIES COMPILE_OPTIONS -fno-trapping-math)

install(TARGETS cspm_core EXPORT cspmTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/cspm DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} PATTERN "*.in" EXCLUDE)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/include/cspm/version.hpp
  DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/cspm)

# CMake package: find_package(cspm) gives cspm::core and cspm_add_plugin().
include(CMakePackageConfigHelpers)
set(CSPM_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/cspm)
install(EXPORT cspmTargets NAMESPACE cspm:: DESTINATION ${CSPM_CMAKE_DIR})
configure_package_config_file(cspmConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/cspmConfig.cmake
  INSTALL_DESTINATION ${CSPM_CMAKE_DIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/cspmConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/cspmConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/cspmConfigVersion.cmake
  ${PROJECT_SOURCE_DIR}/cmake/cspm_add_plugin.cmake DESTINATION ${CSPM_CMAKE_DIR})
