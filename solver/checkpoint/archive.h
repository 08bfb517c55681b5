#pragma once
// The byte stream of a checkpoint (docs/checkpoints.md). One code path saves
// and restores each component: `checkpoint(Archive&)` lists the members in
// order and the archive either writes them or reads them back, so the two
// directions cannot drift apart.
//
// The stream is a sequence of named sections. Each section carries its length
// and a 64-bit FNV-1a checksum of its bytes (over 8-byte words), so a truncated or corrupted file
// is reported by the section that broke, never read as a wrong state.
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <vector>

namespace whipple::solver::checkpoint {

// A checkpoint that cannot be used: truncated, corrupted, of another format
// version, of another scenario or of another component layout.
class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

std::uint64_t fnv1a(const void* data, std::size_t n, std::uint64_t seed = 1469598103934665603ull);

class Archive {
 public:
  enum class Mode { Save, Load };

  static Archive for_saving() { return Archive(Mode::Save, {}); }
  // Throws CheckpointError when `bytes` is not a sequence of whole sections.
  static Archive for_loading(std::string bytes);
  // Only the first section of `bytes` (a file's beginning), checked the same way.
  static Archive for_loading_first_section(std::string bytes);

  bool saving() const { return mode_ == Mode::Save; }
  bool loading() const { return mode_ == Mode::Load; }

  // Sections: a component's data lies between begin(name) and end(). Loading
  // checks the name and, at end(), that the component read exactly what was
  // written (a component that reads less or more has another layout).
  void begin(const std::string& name);
  void end();
  // Loading: is the next section `name`? (For optional components.)
  bool next_is(const std::string& name) const;
  // Loading: every section has been read.
  bool at_end() const { return pos_ >= in_.size(); }

  // Trivially copyable values and vectors of them, and strings.
  template <class T>
  void io(T& v) {
    static_assert(std::is_trivially_copyable_v<T>, "io(T&) needs a trivially copyable type");
    bytes(&v, sizeof(T));
  }
  template <class T>
  void io(std::vector<T>& v) {
    static_assert(std::is_trivially_copyable_v<T>, "io(vector<T>&) needs a trivially copyable T");
    std::uint64_t n = v.size();
    io(n);
    if (loading()) {
      check_length(n, sizeof(T));
      v.resize(n);
    }
    if (n) bytes(v.data(), n * sizeof(T));
  }
  void io(std::string& s);
  void io(std::vector<char>& v) { io<char>(v); }
  // Vectors of non-trivial elements: `each(element)` is called per element.
  template <class T, class F>
  void io_each(std::vector<T>& v, F&& each) {
    std::uint64_t n = v.size();
    io(n);
    if (loading()) {
      check_length(n, 1);
      v.resize(n);
    }
    for (auto& e : v) each(e);
  }
  // A value that must equal what was saved (a layout or scenario property):
  // loading throws CheckpointError naming `what` when it differs.
  template <class T>
  void expect(const T& value, const std::string& what) {
    T stored = value;
    io(stored);
    if (loading() && std::memcmp(&stored, &value, sizeof(T)) != 0)
      throw CheckpointError("the checkpoint's " + what + " differs from this run's");
  }
  void expect(const std::string& value, const std::string& what);

  // Saving: the whole stream.
  const std::string& data() const { return out_; }

 private:
  Archive(Mode mode, std::string bytes) : mode_(mode), in_(std::move(bytes)) {}
  void bytes(void* p, std::size_t n);
  void check_length(std::uint64_t count, std::size_t element_size) const;

  Mode mode_;
  std::string out_;          // saving
  std::string in_;           // loading
  std::size_t pos_ = 0;      // loading: read position in in_
  // The open section: saving, where its length field is; loading, where its
  // payload ends and its name.
  std::size_t section_start_ = 0, section_end_ = 0;
  std::string section_;
  bool open_ = false;
};

}  // namespace whipple::solver::checkpoint
