// The committed DBC file and the codec's catalogue agree on every message and signal, and a
// frame packed by the codec reads back through the DBC's own bit positions (an extraction
// written here from the DBC definition, not the codec's).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <random>
#include <sstream>

#include "dsaa/can/codec.hpp"
#include "dsaa/can/dbc.hpp"
#include "dbc_reference.hpp"

using namespace dsaa::can;

namespace {

Dbc committed() {
  std::ifstream in(std::string(DSAA_SOURCE_DIR) + "/deploy/can/dsaa.dbc");
  std::stringstream s;
  s << in.rdbuf();
  return parse_dbc(s.str());
}

}  // namespace

TEST(CanDbc, CommittedFileIsTheGeneratedOne) {
  std::ifstream in(std::string(DSAA_SOURCE_DIR) + "/deploy/can/dsaa.dbc");
  ASSERT_TRUE(in) << "deploy/can/dsaa.dbc missing";
  std::stringstream s;
  s << in.rdbuf();
  EXPECT_EQ(s.str(), write_dbc()) << "regenerate: build/bin/dsaa-can-dbc deploy/can/dsaa.dbc";
}

TEST(CanDbc, FileAndCodecAgreeOnEverySignal) {
  const Dbc d = committed();
  EXPECT_EQ(d.nodes, (std::vector<std::string>{"FCC", "RTT"}));
  ASSERT_EQ(d.messages.size(), catalogue().size());
  for (const auto& m : d.messages) {
    const FrameDef* f = find_frame(m.id);
    ASSERT_NE(f, nullptr) << m.name;
    EXPECT_EQ(m.name, f->name);
    EXPECT_EQ(m.dlc, 8u);
    EXPECT_LT(m.id, 0x800u) << "11-bit identifier";
    EXPECT_EQ(m.sender, to_string(f->sender));
    EXPECT_EQ(m.cycle_ms, f->period_ms) << m.name;
    EXPECT_FALSE(m.comment.empty()) << m.name;
    ASSERT_EQ(m.signals.size(), f->signals.size()) << m.name;
    std::vector<bool> used(64, false);
    for (size_t i = 0; i < m.signals.size(); ++i) {
      const auto& a = m.signals[i];
      const auto& b = f->signals[i];
      const std::string where = m.name + "." + a.name;
      EXPECT_EQ(a.name, b.name) << where;
      EXPECT_EQ(a.start, b.start) << where;
      EXPECT_EQ(a.length, b.length) << where;
      EXPECT_TRUE(a.little_endian) << where;
      EXPECT_EQ(a.is_signed, b.is_signed) << where;
      EXPECT_DOUBLE_EQ(a.scale, b.scale) << where;
      EXPECT_DOUBLE_EQ(a.offset, b.offset) << where;
      EXPECT_DOUBLE_EQ(a.min, b.min) << where;
      EXPECT_DOUBLE_EQ(a.max, b.max) << where;
      EXPECT_EQ(a.unit, b.unit) << where;
      EXPECT_EQ(a.saturate, b.clamp) << where;
      EXPECT_EQ(a.values.size(), b.has_none ? 1u : 0u) << where;
      EXPECT_FALSE(a.comment.empty()) << where;
      // Fits the frame, overlaps nothing, the range is representable.
      ASSERT_LE(a.start + a.length, 64u) << where;
      for (unsigned k = a.start; k < a.start + a.length; ++k) {
        EXPECT_FALSE(used[k]) << where << " overlaps bit " << k;
        used[k] = true;
      }
      const double lo = a.is_signed ? -std::ldexp(1.0, a.length - 1) : 0.0;
      const double hi = (a.is_signed ? std::ldexp(1.0, a.length - 1) : std::ldexp(1.0, a.length)) - 1 - (b.has_none ? 1 : 0);
      EXPECT_GE(std::round((a.min - a.offset) / a.scale), lo) << where;
      EXPECT_LE(std::round((a.max - a.offset) / a.scale), hi) << where;
    }
    EXPECT_EQ(m.signals[m.signals.size() - 2].name, "Counter");
    EXPECT_EQ(m.signals.back().name, "CRC");
  }
}

TEST(CanDbc, CodecFramesReadBackThroughTheDbcDefinition) {
  const Dbc d = committed();
  std::mt19937 rng(11);
  for (const auto& m : d.messages) {
    const FrameDef& f = *find_frame(m.id);
    for (int k = 0; k < 100; ++k) {
      Values v{};
      for (size_t i = 0; i + 2 < m.signals.size(); ++i) {
        std::uniform_real_distribution<double> u(m.signals[i].min, m.signals[i].max);
        v[i] = u(rng);
      }
      Frame fr;
      ASSERT_EQ(encode(f, v, static_cast<uint8_t>(k), fr), "") << m.name;
      for (size_t i = 0; i + 2 < m.signals.size(); ++i)
        EXPECT_NEAR(reference::unpack(m.signals[i], fr.data), v[i], m.signals[i].scale / 2 + 1e-9 * std::abs(v[i]))
            << m.name << "." << m.signals[i].name;
      EXPECT_EQ(reference::unpack(m.signals[m.signals.size() - 2], fr.data), k % 16);
    }
  }
}
