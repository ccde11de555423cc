# The deck fuzzer (CSPM_FUZZ=ON, clang): libFuzzer with ASan and UBSan, against the core and the
# built-in plugins of this build (docs/developer/fuzzing.md).
add_executable(cspm_fuzz_deck fuzz_deck.cpp)
target_link_libraries(cspm_fuzz_deck PRIVATE cspm_core cspm_warnings)
target_include_directories(cspm_fuzz_deck PRIVATE ${PROJECT_SOURCE_DIR}/core/internal)
target_link_options(cspm_fuzz_deck PRIVATE -fsanitize=fuzzer)
set_target_properties(cspm_fuzz_deck PROPERTIES BUILD_RPATH ${PROJECT_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR})
# The plugins the decks name, found in the build's plugin folder beside the core.
foreach(family IN LISTS CSPM_PLUGIN_FAMILIES)
  if(TARGET cspm_${family})
    add_dependencies(cspm_fuzz_deck cspm_${family})
  endif()
endforeach()
