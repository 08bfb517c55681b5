#include "study/search/db_lock.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cstdlib>

namespace whipple::study {

DbLock::DbLock(const std::string& db_path, const std::string& study) : path_(db_path + ".lock") {
  if (!try_lock()) {
    const auto [pid, holder] = read_holder(path_);
    ::close(fd_);
    fd_ = -1;
    throw StudyBusyError("another `whipple run` or `whipple converge` (pid " +
                         (pid > 0 ? std::to_string(pid) : std::string("?")) + ") is writing " + db_path +
                         (holder.empty() ? std::string() : " (study " + holder + ")") +
                         "; wait for it or stop it first");
  }
  write_holder(study);
}

DbLock::DbLock(const std::string& db_path, std::nothrow_t) : path_(db_path + ".lock") {
  if (!try_lock() && fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
}

DbLock::~DbLock() {
  if (fd_ >= 0) ::close(fd_);
}

void DbLock::write_holder(const std::string& study) {
  const std::string text = std::to_string(getpid()) + " " + study;
  if (ftruncate(fd_, 0) == 0 && pwrite(fd_, text.data(), text.size(), 0) < 0) {
    // The holder is only for messages and `whipple cancel`.
  }
}

std::pair<long, std::string> DbLock::read_holder(const std::string& path) {
  char buf[512] = {0};
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return {0, ""};
  const ssize_t n = pread(fd, buf, sizeof buf - 1, 0);
  ::close(fd);
  if (n <= 0) return {0, ""};
  std::string t(buf, static_cast<std::size_t>(n));
  const auto sp = t.find(' ');
  return {std::atol(t.substr(0, sp).c_str()), sp == std::string::npos ? "" : t.substr(sp + 1)};
}

bool DbLock::try_lock() {
  fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw StudyBusyError("cannot open the lock file " + path_);
  return flock(fd_, LOCK_EX | LOCK_NB) == 0;
}

}  // namespace whipple::study
