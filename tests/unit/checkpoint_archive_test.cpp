// The checkpoint byte stream (solver/checkpoint/archive.h): one code path
// saves and restores, and a damaged stream is refused by the section that
// broke, whatever byte is cut or changed.
#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <vector>

#include "solver/checkpoint/archive.h"

namespace {

using whipple::solver::checkpoint::Archive;
using whipple::solver::checkpoint::CheckpointError;

struct Pod {
  double a;
  std::int32_t b;
};

// A component with every kind of member the solver's components use.
struct Component {
  double t = 0;
  long steps = 0;
  std::vector<double> profile;
  std::vector<Pod> events;
  std::string reason;
  std::vector<std::string> names;
  void checkpoint(Archive& ar) {
    ar.begin("component");
    ar.io(t);
    ar.io(steps);
    ar.io(profile);
    ar.io(events);
    ar.io(reason);
    ar.io_each(names, [&](std::string& s) { ar.io(s); });
    ar.end();
  }
};

Component sample() {
  Component c;
  c.t = 1.25e-5;
  c.steps = 4242;
  c.profile = {0.0, 1.5, -2.25e300, 4.9e-324};
  c.events = {{1.0, 7}, {2.0, -3}};
  c.reason = "settled";
  c.names = {"projectile", "", "wall"};
  return c;
}

std::string saved(Component c) {
  Archive a = Archive::for_saving();
  c.checkpoint(a);
  Archive b = Archive::for_saving();  // a second section after it
  b.begin("tail");
  int x = 5;
  b.io(x);
  b.end();
  return a.data() + b.data();
}

TEST(CheckpointArchive, RoundTripRestoresEveryMemberExactly) {
  const std::string bytes = saved(sample());
  Archive a = Archive::for_loading(bytes);
  Component c;
  c.checkpoint(a);
  const Component want = sample();
  EXPECT_EQ(c.t, want.t);
  EXPECT_EQ(c.steps, want.steps);
  EXPECT_EQ(c.profile, want.profile);  // bit for bit, denormal included
  ASSERT_EQ(c.events.size(), 2u);
  EXPECT_EQ(c.events[1].a, 2.0);
  EXPECT_EQ(c.events[1].b, -3);
  EXPECT_EQ(c.reason, "settled");
  EXPECT_EQ(c.names, want.names);
  EXPECT_TRUE(a.next_is("tail"));
  EXPECT_FALSE(a.at_end());
}

// Reads the whole layout `saved` wrote; throws CheckpointError on a bad stream.
void read_all(const std::string& bytes) {
  Archive a = Archive::for_loading(bytes);
  Component c;
  c.checkpoint(a);
  a.begin("tail");
  int x = 0;
  a.io(x);
  a.end();
}

TEST(CheckpointArchive, EveryTruncationIsRefused) {
  const std::string bytes = saved(sample());
  ASSERT_NO_THROW(read_all(bytes));
  // Every proper prefix; the one that ends between the sections is a whole
  // stream that lacks the second (restore_run reads every component).
  for (std::size_t n = 0; n < bytes.size(); ++n)
    EXPECT_THROW(read_all(bytes.substr(0, n)), CheckpointError)
        << "a stream cut to " << n << " of " << bytes.size() << " bytes was accepted";
}

TEST(CheckpointArchive, EveryChangedByteIsRefused) {
  const std::string bytes = saved(sample());
  for (std::size_t i = 0; i < bytes.size(); ++i) {
    std::string bad = bytes;
    bad[i] = static_cast<char>(bad[i] ^ 0x10);
    EXPECT_THROW(read_all(bad), CheckpointError) << "byte " << i << " changed and the stream was accepted";
  }
}

TEST(CheckpointArchive, AnotherLayoutIsRefused) {
  const std::string bytes = saved(sample());
  {  // another section name
    Archive a = Archive::for_loading(bytes);
    EXPECT_THROW(a.begin("other"), CheckpointError);
  }
  {  // a component that reads less than was written
    Archive a = Archive::for_loading(bytes);
    a.begin("component");
    double t = 0;
    a.io(t);
    EXPECT_THROW(a.end(), CheckpointError);
  }
  {  // and one that reads more
    Archive a = Archive::for_loading(bytes);
    Component c;
    c.checkpoint(a);
    a.begin("tail");
    std::int64_t wide = 0;  // 8 bytes where 4 were written
    EXPECT_THROW(a.io(wide), CheckpointError);
  }
  {  // a value that must match
    Archive s = Archive::for_saving();
    s.begin("layout");
    s.expect(std::uint64_t{3}, "number of bodies");
    s.end();
    Archive a = Archive::for_loading(s.data());
    a.begin("layout");
    EXPECT_THROW(a.expect(std::uint64_t{4}, "number of bodies"), CheckpointError);
  }
}

TEST(CheckpointArchive, FirstSectionAloneReadsFromTheFilesBeginning) {
  const std::string bytes = saved(sample());
  // What read_header does: the first bytes of a file, the rest left unread.
  Archive a = Archive::for_loading_first_section(bytes);
  Component c;
  c.checkpoint(a);
  EXPECT_EQ(c.reason, "settled");
  EXPECT_TRUE(a.at_end());
  EXPECT_THROW(Archive::for_loading_first_section(bytes.substr(0, 20)), CheckpointError);
}

}  // namespace
