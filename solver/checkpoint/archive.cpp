#include "solver/checkpoint/archive.h"

namespace whipple::solver::checkpoint {

// Section layout: u32 name length, name, u64 payload length, u64 FNV-1a of
// the payload, payload.
namespace {
constexpr std::size_t kHeaderFixed = sizeof(std::uint32_t) + 2 * sizeof(std::uint64_t);

template <class T>
T read_raw(const std::string& s, std::size_t at) {
  T v;
  std::memcpy(&v, s.data() + at, sizeof(T));
  return v;
}
}  // namespace

std::uint64_t fnv1a(const void* data, std::size_t n, std::uint64_t seed) {
  // FNV-1a over 8-byte words, then the tail bytes: a checksum against
  // truncation and corruption at memory speed (not a cryptographic hash).
  const auto* p = static_cast<const unsigned char*>(data);
  constexpr std::uint64_t kPrime = 1099511628211ull;
  std::uint64_t h = seed;
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    std::uint64_t w;
    std::memcpy(&w, p + i, 8);
    h = (h ^ w) * kPrime;
  }
  for (; i < n; ++i) h = (h ^ p[i]) * kPrime;
  return h;
}

namespace {
// Checks the section at `at`; returns where the next one starts.
std::size_t check_section(const std::string& bytes, std::size_t at) {
  if (bytes.size() - at < kHeaderFixed)
    throw CheckpointError("the checkpoint is truncated (a section header is cut at byte " +
                          std::to_string(at) + ")");
  const auto name_len = read_raw<std::uint32_t>(bytes, at);
  if (name_len > 256 || bytes.size() - at < kHeaderFixed + name_len)
    throw CheckpointError("the checkpoint is corrupted (a bad section name at byte " +
                          std::to_string(at) + ")");
  const std::string name = bytes.substr(at + 4, name_len);
  const std::size_t fields = at + 4 + name_len;
  const auto len = read_raw<std::uint64_t>(bytes, fields);
  const auto sum = read_raw<std::uint64_t>(bytes, fields + 8);
  const std::size_t payload = fields + 16;
  if (len > bytes.size() - payload)
    throw CheckpointError("the checkpoint is truncated (section '" + name + "' needs " +
                          std::to_string(len) + " bytes, " +
                          std::to_string(bytes.size() - payload) + " are left)");
  if (fnv1a(bytes.data() + payload, len) != sum)
    throw CheckpointError("the checkpoint is corrupted (section '" + name +
                          "' does not match its checksum)");
  return payload + len;
}
}  // namespace

Archive Archive::for_loading(std::string bytes) {
  // Walk every section first: a damaged file is refused before any
  // component has been touched.
  if (bytes.empty()) throw CheckpointError("the checkpoint is empty");
  for (std::size_t at = 0; at < bytes.size();) at = check_section(bytes, at);
  return Archive(Mode::Load, std::move(bytes));
}

Archive Archive::for_loading_first_section(std::string bytes) {
  if (bytes.empty()) throw CheckpointError("the checkpoint is empty");
  bytes.resize(check_section(bytes, 0));
  return Archive(Mode::Load, std::move(bytes));
}

void Archive::begin(const std::string& name) {
  if (open_) throw std::logic_error("checkpoint section '" + section_ + "' is still open");
  open_ = true;
  section_ = name;
  if (saving()) {
    const auto n = static_cast<std::uint32_t>(name.size());
    out_.append(reinterpret_cast<const char*>(&n), sizeof n);
    out_ += name;
    section_start_ = out_.size();
    out_.append(16, '\0');  // length and checksum, filled in by end()
    return;
  }
  if (pos_ >= in_.size())
    throw CheckpointError("the checkpoint ends before section '" + name + "'");
  const auto name_len = read_raw<std::uint32_t>(in_, pos_);
  const std::string found = in_.substr(pos_ + 4, name_len);
  if (found != name)
    throw CheckpointError("the checkpoint holds section '" + found + "' where this run expects '" +
                          name + "' (another scenario or another version)");
  const std::size_t fields = pos_ + 4 + name_len;
  pos_ = fields + 16;
  section_end_ = pos_ + read_raw<std::uint64_t>(in_, fields);
}

void Archive::end() {
  if (!open_) throw std::logic_error("no checkpoint section is open");
  open_ = false;
  if (saving()) {
    const std::size_t payload = section_start_ + 16;
    const std::uint64_t len = out_.size() - payload;
    const std::uint64_t sum = fnv1a(out_.data() + payload, len);
    std::memcpy(out_.data() + section_start_, &len, 8);
    std::memcpy(out_.data() + section_start_ + 8, &sum, 8);
    return;
  }
  if (pos_ != section_end_)
    throw CheckpointError("section '" + section_ + "' of the checkpoint has another layout (" +
                          std::to_string(section_end_ - pos_) + " bytes left unread)");
}

bool Archive::next_is(const std::string& name) const {
  if (!loading() || pos_ + 4 > in_.size()) return false;
  const auto name_len = read_raw<std::uint32_t>(in_, pos_);
  return in_.compare(pos_ + 4, name_len, name) == 0 && name_len == name.size();
}

void Archive::bytes(void* p, std::size_t n) {
  if (!open_) throw std::logic_error("checkpoint data outside a section");
  if (saving()) {
    out_.append(static_cast<const char*>(p), n);
    return;
  }
  if (n > section_end_ - pos_)
    throw CheckpointError("section '" + section_ + "' of the checkpoint is shorter than this run "
                          "expects (another scenario or another version)");
  std::memcpy(p, in_.data() + pos_, n);
  pos_ += n;
}

void Archive::check_length(std::uint64_t count, std::size_t element_size) const {
  if (count > (section_end_ - pos_) / element_size)
    throw CheckpointError("section '" + section_ + "' of the checkpoint holds a length (" +
                          std::to_string(count) + ") beyond its end");
}

void Archive::io(std::string& s) {
  std::uint64_t n = s.size();
  io(n);
  if (loading()) {
    check_length(n, 1);
    s.resize(n);
  }
  if (n) bytes(s.data(), n);
}

void Archive::expect(const std::string& value, const std::string& what) {
  std::string stored = value;
  io(stored);
  if (loading() && stored != value)
    throw CheckpointError("the checkpoint's " + what + " ('" + stored + "') differs from this run's ('" +
                          value + "')");
}

}  // namespace whipple::solver::checkpoint
