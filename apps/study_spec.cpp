// Reading a study file: [study] (deck, set, axes, exclude, threads_per_job), [axis.NAME]
// (key + values, or named variants "name = k=v | k=v"), [charts]; the case matrix they span.
#include "study_spec.hpp"

#include <algorithm>
#include <cspm/deck.hpp>
#include <cspm/errors.hpp>
#include <cspm/postprocessor.hpp>
#include <cspm/registry.hpp>
#include <cspm/simulation.hpp>
#include <filesystem>
#include <set>

namespace fs = std::filesystem;

namespace cspm::study {

namespace {

struct Axis {
  std::string name;
  std::vector<std::string> values;                       // value names, in file order
  std::map<std::string, std::vector<std::string>> sets;  // value name -> its --sets
};

std::string trimmed(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

/// "a | b | c" -> {"a", "b", "c"} (empty items dropped).
std::vector<std::string> split_bar(const std::string& text) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const auto bar = std::min(text.find('|', start), text.size());
    const auto item = trimmed(text.substr(start, bar - start));
    if (!item.empty()) out.push_back(item);
    start = bar + 1;
  }
  return out;
}

std::string fail_choice(const std::string& what, const std::string& word,
                        const std::vector<std::string>& valid) {
  std::string msg = "unknown " + what + " '" + word + "'. Valid choices: (" + join(valid) + ")";
  const auto near = closest_match(word, valid);
  if (!near.empty()) msg += ". Did you mean '" + near + "'?";
  return msg;
}

/// Checks one override "section.key=value" (or "deck=path") of a study file entry.
void check_set(const Deck& f, const std::string& sec, const std::string& key,
               const std::string& set) {
  const auto eq = set.find('=');
  const std::string lhs = eq == std::string::npos ? "" : trimmed(set.substr(0, eq));
  const auto dot = lhs.rfind('.');
  if (lhs != "deck" && (dot == std::string::npos || dot == 0 || dot + 1 == lhs.size()))
    throw InputError(f.where(sec, key) + ": '" + set +
                     "': expected section.key=value (or deck=PATH), several separated by '|'");
}

Axis read_axis(const Deck& f, const std::string& name) {
  const std::string sec = "axis." + name;
  if (!f.has_section(sec)) {
    std::vector<std::string> axes;  // the [axis.NAME] sections the file has
    for (const auto& s : f.sections())
      if (s.rfind("axis.", 0) == 0) axes.push_back(s.substr(5));
    std::string msg = f.where("study", "axes") + ": axis '" + name + "' has no [" + sec +
                      "] section. The file's axes: (" + join(axes) + ")";
    const auto near = closest_match(name, axes);
    if (!near.empty()) msg += ". Did you mean '" + near + "'?";
    throw InputError(msg);
  }
  Axis a{name, {}, {}};
  const auto keys = f.keys(sec);
  const bool plain = std::find(keys.begin(), keys.end(), "key") != keys.end() ||
                     std::find(keys.begin(), keys.end(), "values") != keys.end();
  if (plain) {
    for (const auto& k : keys)
      if (k != "key" && k != "values")
        throw InputError(f.where(sec, k) + ": an axis with 'key' and 'values' takes no other " +
                         "keys (or drop them and list named variants: NAME = k=v | k=v)");
    if (!f.has(sec, "key") || !f.has(sec, "values"))
      throw InputError(f.where(sec) + ": a plain axis needs both 'key' and 'values'");
    const std::string key = *f.raw(sec, "key");
    check_set(f, sec, "key", key + "=x");
    for (const auto& v : split_list(*f.raw(sec, "values"))) {
      if (a.sets.count(v)) throw InputError(f.where(sec, "values") + ": value '" + v + "' twice");
      a.values.push_back(v);
      a.sets[v] = {key + "=" + v};
    }
  } else {
    for (const auto& k : keys) {
      a.values.push_back(k);
      a.sets[k] = split_bar(*f.raw(sec, k));
      for (const auto& s : a.sets[k]) check_set(f, sec, k, s);
    }
  }
  if (a.values.empty()) throw InputError(f.where(sec) + ": the axis has no values");
  return a;
}

/// exclude = "axis=value axis=value | ...": a case matching every pair of an entry is dropped.
std::vector<std::map<std::string, std::string>> read_excludes(const Deck& f,
                                                              const std::vector<Axis>& axes) {
  std::vector<std::map<std::string, std::string>> out;
  if (!f.has("study", "exclude")) return out;
  std::vector<std::string> names;
  for (const auto& a : axes) names.push_back(a.name);
  for (const auto& entry : split_bar(*f.raw("study", "exclude"))) {
    std::map<std::string, std::string> m;
    for (const auto& pair : split_list(entry)) {
      const auto eq = pair.find('=');
      const std::string ax = pair.substr(0, eq);
      const auto it = std::find_if(axes.begin(), axes.end(), [&](auto& a) { return a.name == ax; });
      if (eq == std::string::npos || it == axes.end())
        throw InputError(
            f.where("study", "exclude") + ": '" + pair + "': " +
            (eq == std::string::npos ? "expected axis=value" : fail_choice("axis", ax, names)));
      const std::string v = pair.substr(eq + 1);
      if (!it->sets.count(v))
        throw InputError(f.where("study", "exclude") + ": " +
                         fail_choice("value of axis " + ax, v, it->values));
      m[ax] = v;
    }
    out.push_back(m);
  }
  return out;
}

/// The columns the postprocessors add to study.csv: the built-in ones and those of the plugin
/// libraries the study's deck loads ([plugins]).
std::vector<std::string> study_columns(const std::string& deck) {
  load_plugins(Deck::load(deck));
  const Registry& reg = Registry::instance();
  std::vector<std::string> out;
  for (const auto& name : reg.names(FamilyOf<Postprocessor>::name))
    for (const auto& c : reg.find(FamilyOf<Postprocessor>::name, name)->study_columns)
      if (std::find(out.begin(), out.end(), c.name) == out.end()) out.push_back(c.name);
  return out;
}

Charts read_charts(const Deck& f, const std::vector<Axis>& axes, const std::string& deck) {
  Charts c;
  if (!f.has_section("charts")) return c;
  const std::vector<std::string> kinds = {"pareto", "convergence", "reflection", "stability"};
  const std::vector<std::string> keys = {"kinds", "resolution", "multiplier",
                                         "scene", "error",      "reference"};
  const std::vector<std::string> errors =
      f.has("charts", "error") ? study_columns(deck) : std::vector<std::string>{};
  std::vector<std::string> names;
  for (const auto& a : axes) names.push_back(a.name);
  for (const auto& k : f.keys("charts")) {
    if (std::find(keys.begin(), keys.end(), k) == keys.end())
      throw InputError(f.where("charts", k) + ": " + fail_choice("key of [charts]", k, keys));
    const std::string v = *f.raw("charts", k);
    if (k == "kinds") {
      for (const auto& kind : split_list(v))
        if (std::find(kinds.begin(), kinds.end(), kind) == kinds.end())
          throw InputError(f.where("charts", k) + ": " + fail_choice("chart", kind, kinds));
      c.kinds = split_list(v);
    } else if (k == "error" && std::find(errors.begin(), errors.end(), v) == errors.end()) {
      throw InputError(f.where("charts", k) + ": " + fail_choice("error column", v, errors));
    } else if (k == "reference") {
      // Other codes' points for the Pareto chart (plot_study.py --reference), relative to the
      // study file; checked here, before any case runs.
      const fs::path p = fs::path(f.path()).parent_path() / v;
      if (!fs::is_regular_file(p))
        throw InputError(f.where("charts", k) + ": reference file '" + p.string() +
                         "' does not exist (a CSV with the columns name, particles, seconds, "
                         "error)");
      c.options[k] = p.lexically_normal().string();
      continue;
    } else if (k != "error" && std::find(names.begin(), names.end(), v) == names.end()) {
      throw InputError(f.where("charts", k) + ": " + fail_choice("axis", v, names));
    }
    if (k != "kinds") c.options[k] = v;
  }
  if (c.options.count("reference") &&
      std::find(c.kinds.begin(), c.kinds.end(), "pareto") == c.kinds.end())
    throw InputError(f.where("charts", "reference") +
                     ": the reference points are drawn on the Pareto chart, but kinds has no "
                     "pareto");
  return c;
}

}  // namespace

std::string Case::label() const {
  std::string s;
  for (const auto& [axis, value] : labels) s += (s.empty() ? "" : " ") + axis + "=" + value;
  return s.empty() ? "(single case)" : s;
}

Spec load_spec(const std::string& path) {
  if (fs::path(path).extension() != ".ini") throw InputError(path + ": a study file is INI (.ini)");
  const Deck f = Deck::load(path);
  Spec spec;
  spec.path = path;
  for (const auto& s : f.sections())
    if (s != "study" && s != "charts" && s.rfind("axis.", 0) != 0)
      throw InputError(f.where(s) + ": unknown section [" + s +
                       "]. Valid sections are: (study, axis.NAME, charts)");
  if (!f.has_section("study")) throw InputError(path + ": missing the [study] section");
  const std::vector<std::string> keys = {"name", "deck",    "set",
                                         "axes", "exclude", "threads_per_job"};
  for (const auto& k : f.keys("study"))
    if (std::find(keys.begin(), keys.end(), k) == keys.end())
      throw InputError(f.where("study", k) + ": " + fail_choice("key of [study]", k, keys));
  if (!f.has("study", "deck")) throw InputError(f.where("study") + ": missing key 'deck'");
  spec.name = f.has("study", "name") ? *f.raw("study", "name") : fs::path(path).stem().string();
  const fs::path dir = fs::path(path).parent_path();
  const auto resolve = [&](const std::string& key, const std::string& deck) {
    const fs::path p = dir / deck;
    if (!fs::is_regular_file(p))
      throw InputError(f.where("study", key) + ": deck '" + deck + "' not found (looked for " +
                       p.string() + ")");
    return p.lexically_normal().string();
  };
  const std::string base = resolve("deck", *f.raw("study", "deck"));
  std::vector<std::string> fixed;
  if (f.has("study", "set")) fixed = split_bar(*f.raw("study", "set"));
  for (const auto& s : fixed) check_set(f, "study", "set", s);
  if (f.has("study", "threads_per_job")) {
    const std::string t = *f.raw("study", "threads_per_job");
    spec.threads_per_job =
        t.find_first_not_of("0123456789") == std::string::npos && !t.empty() ? std::stoi(t) : 0;
    if (spec.threads_per_job < 1)
      throw InputError(f.where("study", "threads_per_job") + ": expected a positive integer");
  }

  std::vector<Axis> axes;
  if (f.has("study", "axes"))
    for (const auto& name : split_list(*f.raw("study", "axes"))) {
      if (std::find(spec.axes.begin(), spec.axes.end(), name) != spec.axes.end())
        throw InputError(f.where("study", "axes") + ": axis '" + name + "' listed twice");
      spec.axes.push_back(name);
      axes.push_back(read_axis(f, name));
    }
  for (const auto& s : f.sections())
    if (s.rfind("axis.", 0) == 0 &&
        std::find(spec.axes.begin(), spec.axes.end(), s.substr(5)) == spec.axes.end())
      throw InputError(f.where(s) + ": axis '" + s.substr(5) + "' is not in [study] axes (" +
                       join(spec.axes) + ")");
  const auto excludes = read_excludes(f, axes);
  spec.charts = read_charts(f, axes, base);

  // The product of the axes, the first axis outermost; exclusions dropped.
  std::vector<std::size_t> at(axes.size(), 0);
  for (bool more = true; more;) {
    Case c;
    c.deck = base;
    c.sets = fixed;
    for (std::size_t a = 0; a < axes.size(); ++a) {
      const std::string& v = axes[a].values[at[a]];
      c.labels.emplace_back(axes[a].name, v);
      for (const auto& s : axes[a].sets.at(v)) {
        if (trimmed(s.substr(0, s.find('='))) == "deck")
          c.deck = resolve("deck", trimmed(s.substr(s.find('=') + 1)));
        else
          c.sets.push_back(s);
      }
    }
    const bool excluded = std::any_of(excludes.begin(), excludes.end(), [&](const auto& ex) {
      return std::all_of(ex.begin(), ex.end(), [&](const auto& kv) {
        const std::pair<std::string, std::string> label(kv.first, kv.second);
        return std::find(c.labels.begin(), c.labels.end(), label) != c.labels.end();
      });
    });
    if (!excluded) spec.cases.push_back(std::move(c));
    more = false;
    for (std::size_t a = axes.size(); a-- > 0;) {
      if (++at[a] < axes[a].values.size()) {
        more = true;
        break;
      }
      at[a] = 0;
    }
  }
  if (spec.cases.empty()) throw InputError(path + ": every case is excluded");
  return spec;
}

}  // namespace cspm::study
