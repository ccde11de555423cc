# The cspm command line program.
file(GLOB CSPM_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(cspm ${CSPM_APP_SOURCES})
target_link_libraries(cspm PRIVATE cspm_core cspm_warnings Boost::program_options
  nlohmann_json::nlohmann_json)
# The core's internal headers (core/internal): the program is part of the engine.
target_include_directories(cspm PRIVATE ${PROJECT_SOURCE_DIR}/core/internal)
set_target_properties(cspm PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS cspm RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# cspm study finds share/scripts/plot_study.py in the install tree, else in the source tree.
target_compile_definitions(cspm PRIVATE CSPM_SOURCE_SHARE="${PROJECT_SOURCE_DIR}/share")
if(CSPM_MPI)
  target_compile_definitions(cspm PRIVATE CSPM_MPI)  # --version says so
endif()
