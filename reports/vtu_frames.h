#pragma once
// Reads back what `whipple simulate` wrote as its VTK series (particles.pvd
// and frames/frame_NNNNN.vtu, solver/output/vtk_writer.h): the frame times,
// and of a frame the particle positions with their material, body and flags.
// Only the layout that writer produces is understood (raw appended data,
// UInt64 block headers); anything else is reported, not guessed.
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace whipple::reports {

class FrameError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct FrameRef {
  double time_s = 0;
  std::filesystem::path file;  // absolute
};

// The frames listed by RUN_DIR/particles.pvd, in file order; empty when the
// run has no particles.pvd.
std::vector<FrameRef> read_frame_index(const std::filesystem::path& run_dir);

struct CloudFrame {
  double time_s = 0;
  std::vector<double> x, y;  // m
  std::vector<std::int32_t> material, body, flags;
};

// One frame; throws FrameError when the file is not the writer's layout.
CloudFrame read_frame(const FrameRef& ref);

}  // namespace whipple::reports
