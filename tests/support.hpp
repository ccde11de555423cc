// Test support: loads the built-in plugins once and builds plugin objects from a deck snippet.
// Paths of the source and build trees come from CMake.
#pragma once

#include <cspm/deck.hpp>
#include <cspm/registry.hpp>
#include <memory>
#include <string>

namespace cspm::test {

/// Loads the plugin folder of the build tree (once per process).
void load_plugins();

/// Creates plugin `name` of Iface's family for Dim with parameters from "key = value" lines.
template <template <int> class Iface, int Dim>
std::unique_ptr<Iface<Dim>> make(const std::string& name, const std::string& params = "") {
  load_plugins();
  const Deck deck = Deck::from_ini_text("[p]\n" + params, "test");
  const auto& reg = Registry::instance();
  const auto& e = reg.lookup(FamilyOf<Iface>::name, name, Dim, "test");
  return reg.create<Iface, Dim>(e, deck.params("p", e.params));
}

/// Runs a shell command, returns its exit code; stdout+stderr go to `output`.
int run_command(const std::string& cmd, std::string* output = nullptr);

/// A fresh empty folder under the build tree's test scratch space.
std::string scratch_dir(const std::string& name);

std::string read_text(const std::string& path);

}  // namespace cspm::test
