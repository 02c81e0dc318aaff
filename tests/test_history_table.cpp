// The contact history's table as the force stage writes it (model/state.hpp,
// HistoryTable; docs/contact-geometry.md): after a step, contact ci's entry is
// entries[ci], and the slots group the contacts by body a, each body's in contact order,
// each slot naming its contact's partner. The slots come from a counting sort that runs
// on every thread (each counting a share of the contacts); they must be the ones one
// thread gives, or the next step would match springs to the wrong contacts.
#include <gtest/gtest.h>

#include <vector>

#include "scene/load_scene.hpp"
#include "same_run.hpp"

namespace millsim::test {
namespace {

MillState stepped(int threads) {
  const MillModel m = load_scene(std::string(MILLSIM_SOURCE_DIR) + "/scenes/lab-3d.toml",
                                 {"simulation.settle_time=0.05", "drive.ramp_time=0",
                                  "simulation.threads=" + std::to_string(threads)});
  return run_steps(m, 2500).s;  // settled and driven: thousands of pair and mesh contacts
}

TEST(HistoryTable, EachContactHasOneSlotUnderItsBodyAInContactOrder) {
  const MillState s = stepped(1);
  const HistoryTable& t = s.history;
  const std::size_t nc = s.contacts.size(), n = t.start.size() - 1;
  ASSERT_GT(nc, 1000u);
  ASSERT_EQ(t.entries.size(), nc);
  ASSERT_EQ(t.partner.size(), nc);
  ASSERT_EQ(t.at.size(), nc);
  ASSERT_EQ(t.start[0], 0);
  ASSERT_EQ(static_cast<std::size_t>(t.start[n]), nc);
  std::vector<int> seen(nc, 0);
  std::size_t mesh = 0;
  for (std::size_t a = 0; a < n; ++a) {
    int last = -1;
    for (int e = t.start[a]; e < t.start[a + 1]; ++e) {
      const int ci = t.at[e];
      ASSERT_GE(ci, 0);
      ASSERT_LT(static_cast<std::size_t>(ci), nc);
      ++seen[ci];
      const Contact& c = s.contacts[ci];
      EXPECT_EQ(c.a, static_cast<int>(a)) << "slot " << e;
      EXPECT_GT(ci, last) << "body " << a << "'s slots out of contact order";
      last = ci;
      EXPECT_EQ(t.partner[e], c.b);
      if (c.b < 0) EXPECT_EQ(t.normal(e), c.normal) << "the entry is its own contact's";
      EXPECT_EQ(&t.entry(e), &t.entries[ci]) << "the slot names its contact's entry";
      mesh += c.b < 0;
    }
  }
  for (std::size_t ci = 0; ci < nc; ++ci) EXPECT_EQ(seen[ci], 1) << "contact " << ci;
  EXPECT_GT(mesh, 0u);
  EXPECT_LT(mesh, nc);
}

TEST(HistoryTable, ThreadsGiveTheSlotsOneThreadGives) {
  const MillState one = stepped(1), two = stepped(2), three = stepped(3);
  for (const MillState* other : {&two, &three}) {
    EXPECT_EQ(one.history.start, other->history.start);
    EXPECT_EQ(one.history.partner, other->history.partner);
    EXPECT_EQ(one.history.at, other->history.at);
    ASSERT_EQ(one.history.entries.size(), other->history.entries.size());
    for (std::size_t ci = 0; ci < one.history.entries.size(); ++ci) {  // field by field, each by its meaning
      const HistoryEntry &x = one.history.entries[ci], &y = other->history.entries[ci];
      ASSERT_EQ(x.h.xi, y.h.xi);
      ASSERT_EQ(x.h.mr, y.h.mr);
      ASSERT_EQ(x.e_t, y.e_t);
      ASSERT_EQ(x.e_r, y.e_r);
    }
    for (std::size_t e = 0; e < one.history.partner.size(); ++e)  // the normals kept: the mesh contacts'
      if (one.history.partner[e] < 0) ASSERT_EQ(one.history.normal(e), other->history.normal(e)) << "slot " << e;
  }
}

}  // namespace
}  // namespace millsim::test
