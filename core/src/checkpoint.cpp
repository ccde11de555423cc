// The checkpoint file (checkpoint.hpp): "CSPMCKPT", u32 format, u64 file size, the records of
// state.hpp (header, then the run's state), u64 FNV-1a of everything before it; little-endian.
#include "checkpoint.hpp"

#include <fmt/format.h>

#include <cspm/atomic_file.hpp>
#include <cspm/errors.hpp>
#include <cspm/version.hpp>
#include <cspm_internal/json_text.hpp>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <vector>

#include "run_log.hpp"

namespace cspm {

namespace fs = std::filesystem;

namespace {

constexpr char kMagic[8] = {'C', 'S', 'P', 'M', 'C', 'K', 'P', 'T'};
constexpr std::uint32_t kFormat = 2;  // 2: the neighbour_lists flag, each frame's pieces
constexpr std::size_t kHead = sizeof kMagic + 4 + 8, kTail = 8;
// The [output] keys that say when to write checkpoints, not what the run computes.
constexpr const char* kCheckpointKeys[] = {"checkpoint_interval", "checkpoint_wall_minutes"};

std::uint64_t fnv1a(const char* p, std::size_t n) {
  std::uint64_t h = 1469598103934665603ull;
  for (std::size_t k = 0; k < n; ++k) h = (h ^ std::uint8_t(p[k])) * 1099511628211ull;
  return h;
}

internal::OrderedJson without_checkpoint_keys(const std::string& resolved) {
  internal::OrderedJson j = internal::OrderedJson::parse(resolved);
  if (j.contains("output") && j["output"].is_object())
    for (const char* k : kCheckpointKeys) j["output"].erase(k);
  return j;
}

/// The first key whose value differs between two resolved decks: "[section] key: A here, B now".
std::string first_difference(const std::string& then, const std::string& now) {
  const internal::OrderedJson a = without_checkpoint_keys(then), b = without_checkpoint_keys(now);
  const auto text = [](const internal::OrderedJson* v) { return v ? v->dump() : "(absent)"; };
  for (const auto* x : {&a, &b})
    for (const auto& [section, keys] : x->items()) {
      const auto* other = x == &a ? &b : &a;
      if (!other->contains(section))
        return "[" + section + "] is " + (x == &a ? "in the checkpoint's deck only" : "new");
      const auto& o = (*other)[section];
      if (o == keys) continue;
      if (!o.is_object() || !keys.is_object())
        return "[" + section + "] = " + (x == &a ? keys : o).dump() + " in the checkpoint, " +
               (x == &a ? o : keys).dump() + " now";
      for (const auto& [key, value] : keys.items()) {
        const internal::OrderedJson* ov = o.contains(key) ? &o[key] : nullptr;
        if (ov && *ov == value) continue;
        const internal::OrderedJson *was = x == &a ? &value : ov, *is = x == &a ? ov : &value;
        return "[" + section + "] " + key + " = " + text(was) + " in the checkpoint, " + text(is) +
               " now";
      }
    }
  return "the resolved values differ";
}

}  // namespace

void CheckpointHeader::state(StateArchive& a) {
  a.value("cspm_version", version);
  a.value("dimension", dimension);
  a.value("deck", deck);
  a.value("deck_resolved", resolved);
  a.value("deck_hash", deck_hash);
  a.value("step", step);
  a.value("t", t);
  std::size_t n = sets.size();
  a.value("sets", n);
  sets.resize(n);
  for (auto& s : sets) a.value("set", s);
}

std::string deck_hash(const std::string& resolved) {
  const std::string text = without_checkpoint_keys(resolved).dump();
  return fmt::format("{:016x}", fnv1a(text.data(), text.size()));
}

void write_checkpoint(const std::string& dir, const StateArchive& state) {
  std::string out(kMagic, sizeof kMagic);
  const std::uint64_t size = kHead + state.bytes().size() + kTail;
  out.append(reinterpret_cast<const char*>(&kFormat), 4);
  out.append(reinterpret_cast<const char*>(&size), 8);
  out += state.bytes();
  const std::uint64_t sum = fnv1a(out.data(), out.size());
  out.append(reinterpret_cast<const char*>(&sum), 8);
  write_text_atomically((fs::path(dir) / kCheckpointFile).string(), out);
}

namespace {

/// The command that runs the run of `summary` again into dir: the one it was run with, if its
/// last part was a `cspm run`, else the deck's.
std::string rerun_command(const internal::OrderedJson& summary, const std::string& dir) {
  std::vector<std::string> words{"cspm"};
  const auto run = summary.find("run");
  if (run != summary.end() && run->is_object() && run->contains("command")) {
    const auto& command = (*run)["command"];
    if (command.is_array() && command.size() > 1 && command[1] == "run")
      for (std::size_t k = 1; k < command.size(); ++k)
        if (command[k].is_string()) words.push_back(command[k]);
  }
  if (words.size() > 1) return "`" + command_text(words) + "`";
  const auto deck = summary.find("deck");
  words.insert(
      words.end(),
      {"run", deck != summary.end() && deck->is_string() ? deck->get<std::string>() : "DECK", "-o",
       dir});
  return "`" + command_text(words) + "` with the run's --set values";
}

/// A run that ended completed, unstable or at max_steps would end the same way again from its
/// checkpoint (its results do not depend on the threads or ranks, and only the checkpoint keys
/// may change): continuing it is refused, naming what its summary says.
void refuse_ended_run(const std::string& dir) {
  const fs::path summary = fs::path(dir) / "summary.json";
  std::ifstream in(summary);
  if (!in) return;
  const auto j = internal::OrderedJson::parse(in, nullptr, /*allow_exceptions=*/false);
  if (!j.is_object() || !j.contains("status") || !j["status"].is_string()) return;
  const std::string status = j["status"];
  if (status != "completed" && status != "unstable" && status != "max_steps") return;
  const std::string when = j.contains("t_final") ? " at t = " + j["t_final"].dump() : "";
  throw InputError(dir + ": the run ended " + status + when + " (" + summary.string() +
                   "): there is nothing to continue, and a resumed run would end the same way; " +
                   rerun_command(j, dir) + " runs it again");
}

}  // namespace

StateArchive read_checkpoint(const std::string& dir, CheckpointHeader& h) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec))
    throw InputError(dir + ": no such folder (expected the output folder of a run)");
  refuse_ended_run(dir);
  const std::string file = (fs::path(dir) / kCheckpointFile).string();
  if (!fs::is_regular_file(file, ec))
    throw InputError(file + ": no checkpoint (expected a folder of a run that wrote one: " +
                     "[output] checkpoint_interval or checkpoint_wall_minutes, or an interrupt)");
  std::ifstream in(file, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::string bytes = ss.str();
  if (!in || bytes.size() < kHead + kTail || std::memcmp(bytes.data(), kMagic, sizeof kMagic))
    throw InputError(file + ": not a cspm checkpoint (" + std::to_string(bytes.size()) +
                     " bytes, expected the header CSPMCKPT)");
  std::uint32_t format = 0;
  std::uint64_t size = 0, sum = 0;
  std::memcpy(&format, bytes.data() + sizeof kMagic, 4);
  std::memcpy(&size, bytes.data() + sizeof kMagic + 4, 8);
  if (format != kFormat)
    throw InputError(file + ": checkpoint format " + std::to_string(format) +
                     ", this cspm reads format " + std::to_string(kFormat));
  if (size != bytes.size())
    throw InputError(file + ": the checkpoint is " + std::to_string(bytes.size()) +
                     " bytes, its header says " + std::to_string(size) + " (truncated or damaged)");
  std::memcpy(&sum, bytes.data() + bytes.size() - kTail, 8);
  if (sum != fnv1a(bytes.data(), bytes.size() - kTail))
    throw InputError(file + ": the checkpoint's checksum does not match its content (damaged)");
  StateArchive a(bytes.substr(kHead, bytes.size() - kHead - kTail), file);
  h.state(a);
  return a;
}

void check_checkpoint(const StateArchive& a, const CheckpointHeader& h, const std::string& resolved,
                      long dimension) {
  if (h.version != CSPM_VERSION)
    throw InputError(a.where() + ": written by cspm " + h.version + ", this is cspm " CSPM_VERSION +
                     "; a checkpoint is read by the version that wrote it");
  if (h.dimension != dimension)
    throw InputError(a.where() + ": a " + std::to_string(h.dimension) +
                     "D run's checkpoint, the deck is " + std::to_string(dimension) + "D");
  if (h.deck_hash != deck_hash(resolved))
    throw InputError(a.where() +
                     ": the deck differs from the one the checkpoint was written with ('" + h.deck +
                     "', hash " + h.deck_hash + ", now " + deck_hash(resolved) +
                     "): " + first_difference(h.resolved, resolved));
}

}  // namespace cspm
