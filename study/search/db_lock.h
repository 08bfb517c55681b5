#pragma once
// One writing process per database (`whipple run`, `whipple converge`): an
// advisory lock on FILE.lock that the kernel drops when the process dies,
// however it dies (SIGKILL, power cut), so a stale lock never blocks a resume.
// The lock file holds "PID STUDY" of its holder, for the refusal's message
// and for `whipple cancel`, which stops the holder of the study it cancels.
#include <new>
#include <stdexcept>
#include <string>
#include <utility>

namespace whipple::study {

// Another process holds this database (exit status 1).
class StudyBusyError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class DbLock {
 public:
  // Throws StudyBusyError when another process holds the lock.
  explicit DbLock(const std::string& db_path, const std::string& study = "");
  // Not throwing: for `whipple cancel`, which waits for the holder to go.
  DbLock(const std::string& db_path, std::nothrow_t);
  ~DbLock();  // releases the lock
  DbLock(const DbLock&) = delete;
  DbLock& operator=(const DbLock&) = delete;

  bool held() const { return fd_ >= 0; }
  void write_holder(const std::string& study);
  static std::pair<long, std::string> read_holder(const std::string& path);

 private:
  bool try_lock();
  std::string path_;
  int fd_ = -1;
};

}  // namespace whipple::study
