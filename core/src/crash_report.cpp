// The crash report (crash_report.hpp). Everything the handler writes is prepared beforehand; in
// the handler only write(2), open(2), rename(2) and integer formatting on the stack, all
// async-signal-safe; then the default action, so the exit status is still the signal's.
#include "crash_report.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cspm/version.hpp>
#include <cstring>
#include <filesystem>

namespace cspm {

namespace {

constexpr int kSignals[] = {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT};
struct sigaction g_old[std::size(kSignals)];
std::string g_summary, g_temp, g_json_head, g_terminal;  // prepared by the constructor
std::atomic<long> g_step{0};                             // lock-free: safe to read in a handler
static_assert(std::atomic<long>::is_always_lock_free);
std::atomic<bool> g_reported{false};
alignas(16) char g_alt_stack[1 << 16];  // a stack overflow must not take the handler with it

const char* signal_name(int sig) {
  switch (sig) {
    case SIGSEGV:
      return "SIGSEGV (invalid memory access)";
    case SIGBUS:
      return "SIGBUS (bus error)";
    case SIGFPE:
      return "SIGFPE (arithmetic exception)";
    case SIGILL:
      return "SIGILL (illegal instruction)";
    default:
      return "SIGABRT (abort)";
  }
}

void put(int fd, const char* s) {
  for (std::size_t n = std::strlen(s); n > 0;) {
    const ssize_t w = ::write(fd, s, n);
    if (w <= 0) return;
    s += w;
    n -= std::size_t(w);
  }
}

void put_long(int fd, long v) {
  char buf[24];
  int i = sizeof buf - 1;
  buf[i] = '\0';
  const bool negative = v < 0;
  unsigned long u = negative ? 0UL - static_cast<unsigned long>(v) : static_cast<unsigned long>(v);
  do {
    buf[--i] = char('0' + u % 10);
    u /= 10;
  } while (u && i > 1);
  if (negative) buf[--i] = '-';
  put(fd, buf + i);
}

void on_crash(int sig) {
  if (!g_reported.exchange(true)) {
    const char* name = signal_name(sig);
    const long step = g_step.load(std::memory_order_relaxed);
    put(2, "cspm: the run crashed with ");
    put(2, name);
    put(2, " in step ");
    put_long(2, step + 1);
    put(2, g_terminal.c_str());
    const int fd = ::open(g_temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW, 0644);
    if (fd >= 0) {
      put(fd, g_json_head.c_str());
      put(fd, "  \"message\": \"crashed with ");
      put(fd, name);
      put(fd, " in step ");
      put_long(fd, step + 1);
      put(fd, " (a bug in cspm or a plugin; no final state was written)\",\n  \"steps\": ");
      put_long(fd, step);
      put(fd, "\n}\n");
      ::close(fd);
      ::rename(g_temp.c_str(), g_summary.c_str());
    }
  }
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

}  // namespace

CrashReport::CrashReport(const std::string& output_dir, const std::string& deck) {
  namespace fs = std::filesystem;
  g_summary = (fs::path(output_dir) / "summary.json").string();
  g_temp =
      (fs::path(output_dir) / (".summary.json.tmp.crash" + std::to_string(::getpid()))).string();
  std::string quoted;  // the deck's path as a JSON string
  for (const char c : deck) {
    if (c == '"' || c == '\\') quoted += '\\';
    if (static_cast<unsigned char>(c) >= 0x20) quoted += c;
  }
  g_json_head = "{\n  \"status\": \"crashed\",\n  \"cspm_version\": \"" CSPM_VERSION
                "\",\n  \"deck\": \"" +
                quoted + "\",\n";
  g_terminal = " (a bug in cspm or a plugin); " + g_summary + " says so\n";
  g_step.store(0, std::memory_order_relaxed);
  g_reported = false;
  stack_t ss{};
  ss.ss_sp = g_alt_stack;
  ss.ss_size = sizeof g_alt_stack;
  sigaltstack(&ss, nullptr);
  struct sigaction sa {};
  sa.sa_handler = on_crash;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_ONSTACK;
  for (std::size_t k = 0; k < std::size(kSignals); ++k) sigaction(kSignals[k], &sa, &g_old[k]);
}

CrashReport::~CrashReport() {
  for (std::size_t k = 0; k < std::size(kSignals); ++k) sigaction(kSignals[k], &g_old[k], nullptr);
}

void CrashReport::at_step(long step) {
  g_step.store(step, std::memory_order_relaxed);
}

}  // namespace cspm
