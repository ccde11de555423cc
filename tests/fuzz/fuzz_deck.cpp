// libFuzzer target of the deck: bytes read as an INI or XML deck (Deck::load) and validated as a
// whole as `cspm check` does (plugins, parameters, scene, walls); docs/developer/fuzzing.md.
#include <omp.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cspm/deck.hpp>
#include <cspm/errors.hpp>
#include <cspm/simulation.hpp>
#include <cspm_internal/memory_budget.hpp>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

/// The memory a scene may ask for: a few times this (the sanitizers' overhead) stays well within
/// libFuzzer's default rss limit of 2 GB, and a scene this size is built in about a second.
constexpr double kMemoryBudget = 64e6;

std::string deck_folder;

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  spdlog::set_level(spdlog::level::off);
  omp_set_num_threads(1);  // one worker, one core
  cspm::internal::set_memory_budget(kMemoryBudget);
  // A folder of its own per process (libFuzzer's -jobs run several), as a deck is a file.
  deck_folder =
      (std::filesystem::temp_directory_path() / ("cspm_fuzz_deck." + std::to_string(::getpid())))
          .string();
  std::filesystem::create_directories(deck_folder);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  // XML if it begins with '<' (after a byte-order mark and white space), as every XML deck does,
  // so that a found input is a deck `cspm check` reads the same way under its own name.
  const auto first = text.find_first_not_of(" \t\r\n", text.rfind("\xEF\xBB\xBF", 0) == 0 ? 3 : 0);
  const bool xml = first != std::string::npos && text[first] == '<';
  const std::string path = deck_folder + (xml ? "/deck.xml" : "/deck.ini");
  std::ofstream(path, std::ios::binary | std::ios::trunc).write(text.data(), long(text.size()));
  try {
    const cspm::Deck deck = cspm::Deck::load(path);
    // A deck that names plugin libraries loads code (it is trusted like a script): not fuzzed.
    if (deck.has("plugins", "libraries") || deck.has("plugins", "paths")) return 0;
    (void)cspm::check_deck(deck);
  } catch (const cspm::InputError&) {
    // The expected answer to a bad deck (exit code 2 in cspm).
  } catch (const std::exception& e) {  // what cspm reports as an internal error: a finding
    std::fprintf(stderr, "cspm_fuzz_deck: internal error: %s\n", e.what());
    std::abort();
  }
  return 0;
}
