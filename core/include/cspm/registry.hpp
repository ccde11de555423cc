// Registry of plugins per interface family: name, description, declared parameters and one
// factory per supported dimension (ASPECT-style register_plugin; OpenFOAM-style error on lookup).
#pragma once

#include <any>
#include <array>
#include <cspm/errors.hpp>
#include <cspm/params.hpp>
#include <cspm/study_column.hpp>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace cspm {

template <int Dim>
class Kernel;
template <int Dim>
class NeighbourSearch;
template <int Dim>
class EquationOfState;
template <int Dim>
class Approximation;
template <int Dim>
class Integrator;
template <int Dim>
class Stabilizer;
template <int Dim>
class BoundaryTreatment;
template <int Dim>
class Scene;
template <int Dim>
class Postprocessor;
template <int Dim>
class WallMotion;

/// Family name of an interface ("kernel", "neighbours", ...): used in decks and messages.
template <template <int> class Iface>
struct FamilyOf;
#define CSPM_FAMILY(IFACE, NAME)              \
  template <>                                 \
  struct FamilyOf<IFACE> {                    \
    static constexpr const char* name = NAME; \
  }
CSPM_FAMILY(Kernel, "kernel");
CSPM_FAMILY(NeighbourSearch, "neighbours");
CSPM_FAMILY(EquationOfState, "eos");
CSPM_FAMILY(Approximation, "approximation");
CSPM_FAMILY(Integrator, "integrator");
CSPM_FAMILY(Stabilizer, "stabilizer");
CSPM_FAMILY(BoundaryTreatment, "boundary");
CSPM_FAMILY(Scene, "scene");
CSPM_FAMILY(Postprocessor, "postprocessor");
CSPM_FAMILY(WallMotion, "motion");
#undef CSPM_FAMILY

/// The families in the order `cspm plugins` lists them.
const std::vector<std::string>& families();

struct PluginEntry {
  std::string family;
  std::string name;
  std::string description;
  ParamList params;
  std::string library;                // file it was loaded from
  std::array<std::any, 4> factories;  // [Dim]: std::function<std::unique_ptr<Iface<Dim>>(Params)>
  std::vector<StudyColumn> study_columns;  // a postprocessor's columns of study.csv

  bool supports(int dim) const { return dim >= 1 && dim <= 3 && factories[dim].has_value(); }
  std::string dimensions() const;  // "1, 2, 3"
};

class Registry {
 public:
  static Registry& instance();

  /// Adds an entry; a name registered twice in a family is a PluginError naming both libraries.
  void add(PluginEntry entry);
  const PluginEntry* find(const std::string& family, const std::string& name) const;
  std::vector<std::string> names(const std::string& family) const;
  std::vector<const PluginEntry*> entries() const;

  /// The entry or an InputError: "<where>: unknown <family> 'x'. Valid <family> names are:
  /// (a, b). Did you mean 'a'?" and the dimension check.
  const PluginEntry& lookup(const std::string& family, const std::string& name, int dim,
                            const std::string& where) const;

  template <template <int> class Iface, int Dim>
  std::unique_ptr<Iface<Dim>> create(const PluginEntry& e, const Params& params) const {
    using F = std::function<std::unique_ptr<Iface<Dim>>(const Params&)>;
    return std::any_cast<const F&>(e.factories[Dim])(params);
  }

  /// Library currently registering (set by the loader).
  std::string current_library;

 private:
  std::map<std::string, std::map<std::string, PluginEntry>> entries_;
};

/// Impl's study.csv columns: its static `std::vector<StudyColumn> study_columns()`, or none.
template <template <int> class Impl, int Dim, int...>
std::vector<StudyColumn> study_columns_of() {
  if constexpr (requires { Impl<Dim>::study_columns(); })
    return Impl<Dim>::study_columns();
  else
    return {};
}

/// Registers Impl<Dim> for each of Dims as plugin `name` of Iface's family. Impl<Dim> must be
/// constructible from `const Params&`.
template <template <int> class Iface, template <int> class Impl, int... Dims>
void register_plugin(Registry& r, std::string name, std::string description, ParamList params) {
  PluginEntry e;
  e.family = FamilyOf<Iface>::name;
  e.name = std::move(name);
  e.description = std::move(description);
  e.params = std::move(params);
  e.study_columns = study_columns_of<Impl, Dims...>();
  ((e.factories[Dims] = std::function<std::unique_ptr<Iface<Dims>>(const Params&)>(
        [](const Params& p) -> std::unique_ptr<Iface<Dims>> {
          return std::make_unique<Impl<Dims>>(p);
        })),
   ...);
  r.add(std::move(e));
}

}  // namespace cspm
