# The built-in plugins: one MODULE library per family folder, loaded at run time like any other.
include(${PROJECT_SOURCE_DIR}/cmake/cspm_add_plugin.cmake)
set(CSPM_PLUGIN_FAMILIES kernels neighbours eos approximations integrators stabilizers boundaries motions scenes postprocessors PARENT_SCOPE)
set(CSPM_PLUGIN_FAMILIES kernels neighbours eos approximations integrators stabilizers boundaries motions scenes postprocessors)
foreach(family IN LISTS CSPM_PLUGIN_FAMILIES)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${family}/*.cpp)
  if(NOT sources)
    continue()
  endif()
  cspm_add_plugin(cspm_${family} ${sources})
  target_link_libraries(cspm_${family} PRIVATE cspm_warnings)
  target_include_directories(cspm_${family} PRIVATE ${PROJECT_SOURCE_DIR}/core/internal)
  set_target_properties(cspm_${family} PROPERTIES
    LIBRARY_OUTPUT_DIRECTORY ${CSPM_PLUGIN_OUTPUT_DIR}
    INSTALL_RPATH "$ORIGIN/../..")
  install(TARGETS cspm_${family} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/${CSPM_PLUGIN_SUBDIR})
endforeach()
# The kernel loops are branch-free only if their comparisons may run unconditionally: with
# -fno-trapping-math GCC vectorises them. No value changes (only FP exception flags may differ).
target_compile_options(cspm_kernels PRIVATE -fno-trapping-math)
