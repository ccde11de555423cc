// What a plugin library exports: one extern "C" descriptor, checked by the loader before any
// C++ object crosses the library boundary. Use CSPM_PLUGIN_LIBRARY once per library.
#pragma once

#include <boost/config.hpp>
#include <cspm/registry.hpp>
#include <cspm/version.hpp>

extern "C" {
/// Plain-C descriptor: only PODs, so it can be read whatever the library was built with.
struct cspm_plugin_descriptor {
  int abi_version;            // CSPM_PLUGIN_ABI_VERSION the library was built against
  const char* core_version;   // CSPM_VERSION
  const char* build_flavour;  // CSPM_BUILD_FLAVOUR
  const char* build_type;     // CMAKE_BUILD_TYPE (informational)
  const char* names;          // "family/name ..." it registers
  void (*register_plugins)(cspm::Registry*);
};
}

#ifndef CSPM_PLUGIN_BUILD_TYPE
#define CSPM_PLUGIN_BUILD_TYPE "unknown"
#endif

/// Defines the library's descriptor. REGISTER is a function void(cspm::Registry&) that calls
/// cspm::register_plugin for every plugin of the library; NAMES lists them ("kernel/a kernel/b").
#define CSPM_PLUGIN_LIBRARY(NAMES, REGISTER)                                                 \
  static void cspm_plugin_register_all(cspm::Registry* r) {                                  \
    REGISTER(*r);                                                                            \
  }                                                                                          \
  extern "C" BOOST_SYMBOL_EXPORT const cspm_plugin_descriptor* cspm_plugin_descriptor_v1() { \
    static const cspm_plugin_descriptor d{                                                   \
        CSPM_PLUGIN_ABI_VERSION, CSPM_VERSION, CSPM_BUILD_FLAVOUR,                           \
        CSPM_PLUGIN_BUILD_TYPE,  NAMES,        &cspm_plugin_register_all};                   \
    return &d;                                                                               \
  }
