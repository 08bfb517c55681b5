#include "solver/checkpoint/run_checkpoint.h"

#include <cerrno>
#include <csignal>
#include <cstring>
#include <ctime>
#include <fcntl.h>
#include <fstream>
#include <regex>
#include <sstream>
#include <system_error>
#include <unistd.h>

namespace whipple::solver::checkpoint {

namespace fs = std::filesystem;

namespace {

constexpr const char* kMagic = "whipple checkpoint";

void header_io(Archive& a, CheckpointHeader& h) {
  a.begin("header");
  std::string magic = kMagic;
  a.io(magic);
  if (a.loading() && magic != kMagic) throw CheckpointError("not a whipple checkpoint");
  a.io(h.format);
  if (a.loading() && h.format != kFormatVersion)
    throw CheckpointError("the checkpoint has format version " + std::to_string(h.format) +
                          "; this whipple reads version " + std::to_string(kFormatVersion) +
                          " (rerun the simulation from the start)");
  a.io(h.program);
  a.io(h.scenario_file);
  a.io_each(h.overrides, [&](std::string& s) { a.io(s); });
  a.io(h.fingerprint);
  a.io(h.threads);
  a.io(h.checkpoint_every);
  a.io(h.time);
  a.io(h.step);
  a.io(h.end_time);
  a.io(h.written_at);
  a.end();
}

// Every stateful component in the order the run holds them.
void components_io(Archive& a, Simulation& sim) {
  sim.checkpoint(a);
  for (StepObserver* o : sim.observers()) {
    const std::string name = o->checkpoint_name();
    if (name.empty()) continue;
    a.begin(name);
    o->checkpoint(a);
    a.end();
  }
  if (ParticleAdapter* ad = sim.adapter(); ad && !ad->checkpoint_name().empty()) {
    a.begin(ad->checkpoint_name());
    ad->checkpoint(a);
    a.end();
  }
}

std::string utc_now() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_stop_signal(int) { g_stop = 1; }

}  // namespace

std::string save_run(CheckpointHeader header, Simulation& sim) {
  Archive a = Archive::for_saving();
  header.format = kFormatVersion;
  header.time = sim.time();
  header.step = sim.step_count();
  header.end_time = sim.settings().end_time;
  header.written_at = utc_now();
  header_io(a, header);
  components_io(a, sim);
  return a.data();
}

CheckpointHeader restore_run(const std::string& bytes, Simulation& sim) {
  Archive a = Archive::for_loading(bytes);
  CheckpointHeader header;
  header_io(a, header);
  components_io(a, sim);
  if (!a.at_end())
    throw CheckpointError("the checkpoint holds more components than this run (another scenario "
                          "or another version)");
  return header;
}

std::string read_file(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw CheckpointError("no checkpoint " + file.string());
  std::ostringstream s;
  s << in.rdbuf();
  if (!in && !in.eof()) throw CheckpointError("cannot read " + file.string());
  return s.str();
}

CheckpointHeader read_header(const fs::path& file) {
  // The header is the first section; a few kilobytes hold it.
  std::ifstream in(file, std::ios::binary);
  if (!in) throw CheckpointError("no checkpoint " + file.string());
  std::string head(1 << 16, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(in.gcount()));
  Archive a = Archive::for_loading_first_section(std::move(head));
  CheckpointHeader h;
  header_io(a, h);
  return h;
}

void write_file_durably(const fs::path& file, const std::string& bytes) {
  const fs::path tmp = file.parent_path() / ("." + file.filename().string() + ".tmp" +
                                             std::to_string(::getpid()));
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw std::runtime_error("cannot write " + tmp.string() + ": " + std::strerror(errno));
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      const std::string why = std::strerror(errno);
      ::close(fd);
      fs::remove(tmp);
      throw std::runtime_error("cannot write " + tmp.string() + ": " + why);
    }
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const std::string why = std::strerror(errno);
    fs::remove(tmp);
    throw std::runtime_error("cannot write " + tmp.string() + ": " + why);
  }
  std::error_code ec;
  fs::rename(tmp, file, ec);
  if (ec) {
    fs::remove(tmp);
    throw std::runtime_error("cannot rename " + tmp.string() + " to " + file.string() + ": " + ec.message());
  }
  // The rename itself is durable once the directory is synced.
  const int dir = ::open(file.parent_path().empty() ? "." : file.parent_path().c_str(), O_RDONLY | O_CLOEXEC);
  if (dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

void remove_stale_temporaries(const fs::path& directory) {
  static const std::regex name(R"(\.checkpoint\.bin\.tmp[0-9]+)");
  std::error_code ec;
  std::vector<fs::path> stale;
  for (const auto& e : fs::directory_iterator(directory, ec))
    if (std::regex_match(e.path().filename().string(), name)) stale.push_back(e.path());
  for (const auto& p : stale) fs::remove(p, ec);
}

void install_signal_handlers() {
  struct sigaction sa{};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(SIGUSR1, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
}

bool stop_requested() { return g_stop != 0; }
void request_stop() { g_stop = 1; }

Checkpointer::Checkpointer(Simulation& sim, fs::path file, double every, CheckpointHeader header)
    : sim_(sim), file_(std::move(file)), every_(every), header_(std::move(header)),
      last_(Clock::now()) {
  header_.checkpoint_every = every_;  // the one place the header gets its interval
}

void Checkpointer::on_step(const Simulation&) {
  if (stop_requested()) {
    write_now();
    stopped_ = true;
    return;
  }
  if (every_ > 0 && std::chrono::duration<double>(Clock::now() - last_).count() >= every_) write_now();
}

void Checkpointer::write_now() {
  const auto t0 = Clock::now();
  const std::string bytes = save_run(header_, sim_);
  write_file_durably(file_, bytes);
  last_ = Clock::now();
  last_write_seconds_ = std::chrono::duration<double>(last_ - t0).count();
  max_write_seconds_ = std::max(max_write_seconds_, last_write_seconds_);
  last_bytes_ = bytes.size();
  ++written_;
}

void Checkpointer::write_json(output::JsonWriter& w) const {
  w.key("checkpoints");
  w.begin_object();
  w.field("every_s", every_);
  w.field("written", written_);
  w.field("last_bytes", last_bytes_);
  w.field("last_write_s", last_write_seconds_);
  w.field("max_write_s", max_write_seconds_);
  if (resumed_from_ >= 0) w.field("resumed_from_time_s", resumed_from_);
  else w.key("resumed_from_time_s"), w.null();
  w.end_object();
}

}  // namespace whipple::solver::checkpoint
