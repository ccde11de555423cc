// Plugin registry: one table of entries per family, with OpenFOAM-style "unknown name, valid
// names are (...)" errors and a dimension check.
#include <cspm/deck.hpp>
#include <cspm/registry.hpp>

namespace cspm {

const std::vector<std::string>& families() {
  static const std::vector<std::string> f{"scene",  "kernel",       "neighbours", "approximation",
                                          "eos",    "integrator",   "stabilizer", "boundary",
                                          "motion", "postprocessor"};
  return f;
}

std::string PluginEntry::dimensions() const {
  std::vector<std::string> d;
  for (int k = 1; k <= 3; ++k)
    if (supports(k)) d.push_back(std::to_string(k));
  return join(d);
}

Registry& Registry::instance() {
  static Registry* r = new Registry();  // outlives every static destructor
  return *r;
}

void Registry::add(PluginEntry entry) {
  entry.library = current_library.empty() ? "(built into the program)" : current_library;
  auto& table = entries_[entry.family];
  if (const auto it = table.find(entry.name); it != table.end())
    throw PluginError(entry.library + ": " + entry.family + " '" + entry.name +
                      "' is already registered by " + it->second.library);
  const std::string name = entry.name;
  table.emplace(name, std::move(entry));
}

const PluginEntry* Registry::find(const std::string& family, const std::string& name) const {
  const auto f = entries_.find(family);
  if (f == entries_.end()) return nullptr;
  const auto e = f->second.find(name);
  return e == f->second.end() ? nullptr : &e->second;
}

std::vector<std::string> Registry::names(const std::string& family) const {
  std::vector<std::string> out;
  if (const auto f = entries_.find(family); f != entries_.end())
    for (const auto& kv : f->second) out.push_back(kv.first);
  return out;
}

std::vector<const PluginEntry*> Registry::entries() const {
  std::vector<const PluginEntry*> out;
  for (const auto& family : families())
    if (const auto f = entries_.find(family); f != entries_.end())
      for (const auto& kv : f->second) out.push_back(&kv.second);
  return out;
}

const PluginEntry& Registry::lookup(const std::string& family, const std::string& name, int dim,
                                    const std::string& where) const {
  const PluginEntry* e = find(family, name);
  if (!e) {
    const auto valid = names(family);
    std::string msg = where + ": unknown " + family + " '" + name + "'. Valid " + family +
                      " names are: (" + join(valid) + ")";
    const std::string near = closest_match(name, valid);
    if (!near.empty()) msg += ". Did you mean '" + near + "'?";
    throw InputError(msg);
  }
  if (!e->supports(dim))
    throw InputError(where + ": " + family + " '" + name + "' does not support dimension " +
                     std::to_string(dim) + " (it supports: " + e->dimensions() + ")");
  return *e;
}

}  // namespace cspm
