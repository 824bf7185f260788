#include "mpsph/core/archive.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <fstream>

namespace mpsph {

namespace {

constexpr char kMagic[8] = {'M', 'P', 'S', 'P', 'H', 'C', 'K', 'P'};
constexpr char kEnd[8] = {'M', 'P', 'S', 'P', 'H', 'E', 'N', 'D'};
constexpr std::size_t kHeader = 8 + 4 + 4 + 8, kTrailer = 8 + 8;

void append(std::vector<std::byte>& out, const void* p, std::size_t n) {
  const auto* b = static_cast<const std::byte*>(p);
  out.insert(out.end(), b, b + n);
}

template <class T>
T read_at(const std::vector<std::byte>& d, std::size_t off) {
  T v;
  std::memcpy(&v, d.data() + off, sizeof v);
  return v;
}

// write(2) until everything is out; false on error.
bool write_all(int fd, const std::byte* p, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    p += w;
    n -= std::size_t(w);
  }
  return true;
}

}  // namespace

std::uint64_t fnv1a(std::span<const std::byte> data, std::uint64_t h) {
  for (std::byte b : data) {
    h ^= std::uint64_t(b);
    h *= 0x100000001b3ull;
  }
  return h;
}

void ArchiveWriter::put_bytes(std::string_view name, const void* data, std::size_t n) {
  const auto len = std::uint32_t(name.size());
  const auto size = std::uint64_t(n);
  append(payload_, &len, sizeof len);
  append(payload_, name.data(), name.size());
  append(payload_, &size, sizeof size);
  if (n > 0) append(payload_, data, n);
}

void ArchiveWriter::commit(const std::filesystem::path& path) const {
  std::vector<std::byte> head;
  const std::uint32_t version = kArchiveVersion, zero = 0;
  const auto n = std::uint64_t(payload_.size());
  append(head, kMagic, 8);
  append(head, &version, 4);
  append(head, &zero, 4);
  append(head, &n, 8);
  const std::uint64_t sum = fnv1a(payload_, fnv1a(head));
  std::vector<std::byte> tail;
  append(tail, &sum, 8);
  append(tail, kEnd, 8);

  const std::filesystem::path tmp = path.string() + ".tmp";
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  if (fd < 0) throw Error(tmp.string() + ": cannot create checkpoint file: " + std::strerror(errno));
  const bool ok = write_all(fd, head.data(), head.size()) && write_all(fd, payload_.data(), payload_.size()) &&
                  write_all(fd, tail.data(), tail.size()) && ::fsync(fd) == 0;
  const int err = errno;
  ::close(fd);
  if (!ok) {
    std::filesystem::remove(tmp);
    throw Error(tmp.string() + ": writing the checkpoint failed: " + std::strerror(err));
  }
  if (std::getenv("MPSPH_TEST_KILL_BEFORE_RENAME")) ::_exit(137);  // fault test: killed between write and rename
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw Error(path.string() + ": cannot rename the new checkpoint into place: " + ec.message());
  // The rename itself is durable once the folder is synced.
  if (const int dir = ::open(path.parent_path().empty() ? "." : path.parent_path().c_str(), O_RDONLY); dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

ArchiveReader::ArchiveReader(const std::filesystem::path& path) : path_(path) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw error("cannot open the checkpoint");
  const auto size = std::size_t(in.tellg());
  if (size < kHeader + kTrailer) throw error("truncated checkpoint (" + std::to_string(size) + " bytes)");
  data_.resize(size);
  in.seekg(0);
  in.read(reinterpret_cast<char*>(data_.data()), std::streamsize(size));
  if (!in) throw error("cannot read the checkpoint");
  if (std::memcmp(data_.data(), kMagic, 8) != 0) throw error("not an mpsph checkpoint (bad magic)");
  const auto version = read_at<std::uint32_t>(data_, 8);
  if (version != kArchiveVersion)
    throw error("checkpoint format version " + std::to_string(version) + ", this mpsph reads version " +
                std::to_string(kArchiveVersion));
  const auto n = read_at<std::uint64_t>(data_, 16);
  if (n != size - kHeader - kTrailer)
    throw error("truncated or extended checkpoint: header says " + std::to_string(n) + " payload bytes, file has " +
                std::to_string(size - kHeader - kTrailer > size ? 0 : size - kHeader - kTrailer));
  if (std::memcmp(data_.data() + size - 8, kEnd, 8) != 0) throw error("truncated checkpoint (no end marker)");
  const auto sum = read_at<std::uint64_t>(data_, size - kTrailer);
  if (sum != fnv1a(std::span(data_).first(size - kTrailer))) throw error("corrupted checkpoint (checksum mismatch)");
  std::size_t off = kHeader;
  const std::size_t end = size - kTrailer;
  while (off < end) {
    if (end - off < 4) throw error("malformed section table");
    const auto len = read_at<std::uint32_t>(data_, off);
    off += 4;
    if (end - off < std::size_t(len) + 8) throw error("malformed section table");
    std::string name(reinterpret_cast<const char*>(data_.data() + off), len);
    off += len;
    const auto sz = read_at<std::uint64_t>(data_, off);
    off += 8;
    if (end - off < sz) throw error("malformed section '" + name + "'");
    index_[name] = {off, std::size_t(sz)};
    off += std::size_t(sz);
  }
}

std::span<const std::byte> ArchiveReader::bytes(std::string_view name) const {
  const auto it = index_.find(name);
  if (it == index_.end()) throw error("checkpoint has no section '" + std::string(name) + "'");
  return std::span(data_).subspan(it->second.first, it->second.second);
}

std::span<const std::byte> ArchiveReader::sized(std::string_view name, std::size_t elem, std::size_t count) const {
  const auto b = bytes(name);
  if ((count > 0 && b.size() != elem * count) || (count == 0 && b.size() % elem != 0))
    throw error("section '" + std::string(name) + "' has " + std::to_string(b.size()) + " bytes, expected " +
                (count > 0 ? std::to_string(elem * count) : "a multiple of " + std::to_string(elem)));
  return b;
}

}  // namespace mpsph
