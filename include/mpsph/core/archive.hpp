#pragma once
// A checkpoint file: named binary sections behind a magic, a format version
// and the payload length, closed by a checksum of everything before it.
// Each area saves what it owns under its own prefix ("tree/gas/nodes",
// "store/Coordinates", "starformation/formed_total", ...); the Simulation
// decides what goes into one file (src/sim/checkpoint.cpp, docs/restarts.md).
//
// Layout (little-endian, as the machine writes it):
//   "MPSPHCKP" | u32 format version | u32 0 | u64 payload bytes
//   payload: per section  u32 name length | name | u64 size | bytes
//   u64 FNV-1a of header + payload | "MPSPHEND"
// A reader checks the magic, the version, the length against the file size
// and the checksum before it hands out any section, so a truncated,
// corrupted or foreign file is rejected with its name and the reason.

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "mpsph/core/error.hpp"

namespace mpsph {

inline constexpr std::uint32_t kArchiveVersion = 1;

class ArchiveWriter {
 public:
  void put_bytes(std::string_view name, const void* data, std::size_t n);
  template <class T>
  void put(std::string_view name, const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    put_bytes(name, &value, sizeof value);
  }
  template <class T>
  void put_vector(std::string_view name, const std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>);
    put_bytes(name, v.data(), v.size() * sizeof(T));
  }
  void put_string(std::string_view name, std::string_view s) { put_bytes(name, s.data(), s.size()); }

  // Writes `path`.tmp, flushes it to disk (fsync) and renames it over
  // `path`: whatever stops the process, `path` holds either the previous
  // complete file or this one. Throws mpsph::Error naming the file.
  void commit(const std::filesystem::path& path) const;
  std::size_t bytes() const { return payload_.size(); }

 private:
  std::vector<std::byte> payload_;
};

class ArchiveReader {
 public:
  // Reads and verifies the whole file; throws mpsph::Error naming it and
  // what is wrong (missing, truncated, not a checkpoint, other version,
  // checksum mismatch, malformed section table).
  explicit ArchiveReader(const std::filesystem::path& path);

  bool has(std::string_view name) const { return index_.count(std::string(name)) > 0; }
  std::span<const std::byte> bytes(std::string_view name) const;
  template <class T>
  T get(std::string_view name) const {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto b = sized(name, sizeof(T), 1);
    T v;
    std::memcpy(&v, b.data(), sizeof v);
    return v;
  }
  template <class T>
  std::vector<T> get_vector(std::string_view name) const {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto b = sized(name, sizeof(T), 0);
    std::vector<T> v(b.size() / sizeof(T));
    if (!v.empty()) std::memcpy(v.data(), b.data(), b.size());
    return v;
  }
  std::string get_string(std::string_view name) const {
    const auto b = bytes(name);
    return std::string(reinterpret_cast<const char*>(b.data()), b.size());
  }
  const std::filesystem::path& path() const { return path_; }
  // "<file>: <what>", for errors about the content.
  Error error(const std::string& what) const { return Error(path_.string() + ": " + what); }

 private:
  // The section's bytes, checked to be `count` elements of `elem` bytes
  // (count 0: any whole number of elements).
  std::span<const std::byte> sized(std::string_view name, std::size_t elem, std::size_t count) const;

  std::filesystem::path path_;
  std::vector<std::byte> data_;
  std::map<std::string, std::pair<std::size_t, std::size_t>, std::less<>> index_;  // name -> (offset, size)
};

// A class lists its running state once, as f("name", member) calls, and
// saves and loads it with the same list:
//   template <class Self, class F> static void each_state(Self& m, F&& f) { f("total", m.total_); }
//   each_state(*this, ArchiveSave{a, prefix});  /  each_state(*this, ArchiveLoad{a, prefix});
struct ArchiveSave {
  ArchiveWriter& a;
  const std::string& prefix;
  template <class T>
  void operator()(const char* name, const T& v) const {
    a.put(prefix + name, v);
  }
  template <class T>
  void operator()(const char* name, const std::vector<T>& v) const {
    a.put_vector(prefix + name, v);
  }
};
struct ArchiveLoad {
  const ArchiveReader& a;
  const std::string& prefix;
  template <class T>
  void operator()(const char* name, T& v) const {
    v = a.get<T>(prefix + name);
  }
  template <class T>
  void operator()(const char* name, std::vector<T>& v) const {
    v = a.get_vector<T>(prefix + name);
  }
};

// FNV-1a, 64 bit.
std::uint64_t fnv1a(std::span<const std::byte> data, std::uint64_t h = 0xcbf29ce484222325ull);

}  // namespace mpsph
