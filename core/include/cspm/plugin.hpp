// Registering plugins: one CSPM_REGISTER_PLUGIN line per plugin, in the plugin's own file, and the
// plain-C descriptor a library exports, checked by the loader before any C++ crosses over.
#pragma once

#include <boost/config.hpp>
#include <cspm/registry.hpp>
#include <cspm/version.hpp>
#include <string>
#include <vector>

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

namespace cspm::detail {

/// One plugin of the library being built: "family/name" and the function that registers it.
struct LibraryPlugin {
  std::string id;
  void (*add)(Registry&);
};

/// The plugins of the library being built, in the order their registration lines ran (at load).
/// Defined once per library by CSPM_PLUGIN_LIBRARY, and hidden: every library has its own list.
__attribute__((visibility("hidden"))) std::vector<LibraryPlugin>& library_plugins();

/// Puts one plugin on its library's list when the library is loaded.
struct PluginRegistrar {
  PluginRegistrar(std::string id, void (*add)(Registry&)) {
    library_plugins().push_back({std::move(id), add});
  }
};

/// Impl's declared parameters: its static `ParamList params()` (the same for every dimension), or
/// none when it declares no such function.
template <template <int> class Impl, int Dim, int...>
ParamList params_of() {
  if constexpr (requires { Impl<Dim>::params(); })
    return Impl<Dim>::params();
  else
    return {};
}

}  // namespace cspm::detail

#define CSPM_DETAIL_CAT2(a, b) a##b
#define CSPM_DETAIL_CAT(a, b) CSPM_DETAIL_CAT2(a, b)

/// Registers class template IMPL (constructible from `const cspm::Params&`, with an optional
/// `static cspm::ParamList params()`) as plugin NAME (a string literal) of FAMILY's interface (a
/// class template of namespace cspm: Kernel, BoundaryTreatment, ...), for the dimensions listed
/// after DESCRIPTION. One line per plugin, in its own file, at namespace scope; for example
///   CSPM_REGISTER_PLUGIN(BoundaryTreatment, PartialSlip, "partial_slip", "Wall friction", 1, 2);
#define CSPM_REGISTER_PLUGIN(FAMILY, IMPL, NAME, DESCRIPTION, ...)                                \
  static const ::cspm::detail::PluginRegistrar CSPM_DETAIL_CAT(cspm_plugin_registrar_, __LINE__)( \
      std::string(::cspm::FamilyOf<::cspm::FAMILY>::name) + "/" NAME, [](::cspm::Registry& r) {   \
        ::cspm::register_plugin<::cspm::FAMILY, IMPL, __VA_ARGS__>(                               \
            r, NAME, DESCRIPTION, ::cspm::detail::params_of<IMPL, __VA_ARGS__>());                \
      })

/// Defines the library's descriptor, its names listed from the library's CSPM_REGISTER_PLUGIN
/// lines. Once per library: cspm_add_plugin (cspm_add_plugin.cmake) adds a file with this line.
#define CSPM_PLUGIN_LIBRARY()                                                                     \
  std::vector<::cspm::detail::LibraryPlugin>& cspm::detail::library_plugins() {                   \
    static std::vector<LibraryPlugin> plugins;                                                    \
    return plugins;                                                                               \
  }                                                                                               \
  extern "C" BOOST_SYMBOL_EXPORT const cspm_plugin_descriptor* cspm_plugin_descriptor_v1() {      \
    static const std::string names = [] {                                                         \
      std::string s;                                                                              \
      for (const auto& p : ::cspm::detail::library_plugins()) s += (s.empty() ? "" : " ") + p.id; \
      return s;                                                                                   \
    }();                                                                                          \
    static const cspm_plugin_descriptor d{                                                        \
        CSPM_PLUGIN_ABI_VERSION,                                                                  \
        CSPM_VERSION,                                                                             \
        CSPM_BUILD_FLAVOUR,                                                                       \
        CSPM_PLUGIN_BUILD_TYPE,                                                                   \
        names.c_str(),                                                                            \
        [](::cspm::Registry* r) {                                                                 \
          for (const auto& p : ::cspm::detail::library_plugins()) p.add(*r);                      \
        }};                                                                                       \
    return &d;                                                                                    \
  }
