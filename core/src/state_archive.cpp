// The records of a checkpoint's state (state.hpp): u8 type ('f' float, 'i' signed, 'u'
// unsigned, 's' text), u8 element size, u32 name length, the name, u64 element count, the raw
// little-endian elements. The bytes of a double are its own: it reads back bit for bit.
#include <cspm/errors.hpp>
#include <cspm/state.hpp>
#include <cstring>

namespace cspm {

namespace {

template <class T>
void put(std::string& out, T v) {
  out.append(reinterpret_cast<const char*>(&v), sizeof v);
}

std::string type_text(char type, std::size_t size) {
  switch (type) {
    case 'f':
      return std::to_string(8 * size) + "-bit reals";
    case 'i':
      return std::to_string(8 * size) + "-bit integers";
    case 'u':
      return std::to_string(8 * size) + "-bit unsigned integers";
    case 's':
      return "text";
  }
  return "unknown type";
}

}  // namespace

StateArchive::StateArchive(std::string bytes, std::string where)
    : loading_(true), bytes_(std::move(bytes)), where_(std::move(where)) {}

std::size_t StateArchive::begin(const std::string& name, char type, std::size_t size,
                                std::size_t n) {
  if (!loading_) {
    put(bytes_, std::uint8_t(type));
    put(bytes_, std::uint8_t(size));
    put(bytes_, std::uint32_t(name.size()));
    bytes_ += name;
    put(bytes_, std::uint64_t(n));
    return n;
  }
  const auto take = [&](void* p, std::size_t k) {
    if (bytes_.size() - pos_ < k)
      throw InputError(where_ + ": the checkpoint ends inside the record of '" + name +
                       "' (truncated or corrupt)");
    std::memcpy(p, bytes_.data() + pos_, k);
    pos_ += k;
  };
  std::uint8_t t = 0, s = 0;
  std::uint32_t len = 0;
  take(&t, 1);
  take(&s, 1);
  take(&len, 4);
  std::string found(std::min<std::size_t>(len, bytes_.size() - pos_), '\0');
  take(found.data(), found.size());
  if (found.size() != len) take(&len, 1);  // reports the truncation
  if (found != name)
    throw InputError(where_ + ": expected the state '" + name + "' but the checkpoint has '" +
                     found +
                     "' there: it was written by a run with other plugins or another build");
  if (char(t) != type || s != size)
    mismatch(name, type_text(type, size) + " (the checkpoint has " + type_text(char(t), s) + ")");
  std::uint64_t count = 0;
  take(&count, 8);
  if (count > (bytes_.size() - pos_) / std::max<std::size_t>(size, 1))
    throw InputError(where_ + ": the record of '" + name + "' is longer than the checkpoint");
  return std::size_t(count);
}

void StateArchive::data(void* p, std::size_t bytes) {
  if (bytes == 0) return;
  if (!loading_) {
    bytes_.append(static_cast<const char*>(p), bytes);
    return;
  }
  std::memcpy(p, bytes_.data() + pos_, bytes);  // begin checked the length
  pos_ += bytes;
}

void StateArchive::fixed(const std::string& name, char type, std::size_t size, void* p,
                         std::size_t n) {
  const std::size_t found = begin(name, type, size, n);
  if (found != n)
    mismatch(name,
             std::to_string(n) + " value(s) (the checkpoint has " + std::to_string(found) + ")");
  data(p, n * size);
}

void StateArchive::value(const std::string& name, std::string& s) {
  const std::size_t n = begin(name, 's', 1, s.size());
  if (loading_) s.resize(n);
  data(s.data(), n);
}

void StateArchive::value(const std::string& name, std::map<std::string, double>& m) {
  std::size_t n = m.size();
  value(name + ".size", n);
  if (!loading_) {
    for (auto& [k, v] : m) {
      std::string key = k;
      value(name + ".key", key);
      value(name + ".value", v);
    }
    return;
  }
  m.clear();
  for (std::size_t k = 0; k < n; ++k) {
    std::string key;
    double v = 0;
    value(name + ".key", key);
    value(name + ".value", v);
    m[key] = v;
  }
}

void StateArchive::mismatch(const std::string& name, const std::string& expected) const {
  throw InputError(where_ + ": the state '" + name + "' does not fit: expected " + expected +
                   "; it was written by a run with other settings or another build");
}

}  // namespace cspm
