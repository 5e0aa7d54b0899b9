#include "dsaa/mavlink/signing.hpp"

#include <gtest/gtest.h>

#include "dsaa/mavlink/frame.hpp"
#include "vectors.hpp"

using namespace dsaa::mavlink;
using dsaa::mavlink::test::from_hex;

TEST(MavlinkSigning, Sha256KnownAnswer) {
  // FIPS 180-2 example "abc".
  const std::string s = "abc";
  const auto h = sha256(reinterpret_cast<const uint8_t*>(s.data()), s.size());
  EXPECT_EQ(Bytes(h.begin(), h.end()),
            from_hex("ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"));
}

TEST(MavlinkSigning, KeyFromPassphraseAndHex) {
  const SecretKey k = key_from_passphrase("dsaa-test");
  EXPECT_EQ(Bytes(k.begin(), k.end()), from_hex(test::kSigningKey));
  EXPECT_EQ(key_from_hex(test::kSigningKey), k);
  EXPECT_FALSE(key_from_hex("12"));
  EXPECT_FALSE(key_from_hex(std::string(64, 'g')));
}

TEST(MavlinkSigning, TimestampEpoch) {
  EXPECT_EQ(signing_timestamp_from_unix_ns(kSigningEpochUnixNs), 0u);
  EXPECT_EQ(signing_timestamp_from_unix_ns(kSigningEpochUnixNs + 1234567890LL * 1000000LL), 123456789000ULL);
  EXPECT_EQ(signing_timestamp_from_unix_ns(0), 0u);
}

TEST(MavlinkSigning, EncoderMatchesNodeMavlink) {
  Encoder e(255, 190);
  e.enable_signing({key_from_passphrase("dsaa-test"), 5});
  CommandLong c;
  c.target_system = 1; c.target_component = 1; c.command = 31012; c.param1 = 2;
  for (int i = 0; i < 4; ++i) e.encode(c, i + 1);  // seq 0..3, timestamps 1..4
  EXPECT_EQ(e.encode(c, 123456789000ULL), from_hex(test::kCommandLongSigned));
}

TEST(MavlinkSigning, EncoderTimestampStrictlyIncreases) {
  Encoder e(1, 1);
  e.enable_signing({key_from_passphrase("k"), 0});
  Parser p;
  const auto a = p.feed(e.encode(Heartbeat{}, 1000));
  const auto b = p.feed(e.encode(Heartbeat{}, 1000));
  ASSERT_TRUE(a.at(0).frame && b.at(0).frame);
  EXPECT_EQ(a[0].frame->signature->timestamp, 1000u);
  EXPECT_EQ(b[0].frame->signature->timestamp, 1001u);
}

TEST(MavlinkSigning, VerifierAcceptsRejectsReplayAndTamper) {
  const SecretKey key = key_from_passphrase("dsaa-test");
  const uint64_t now = 123456789000ULL + 100;
  SignatureVerifier v(key);
  const Bytes good = from_hex(test::kCommandLongSigned);
  EXPECT_EQ(v.verify(good, now), SignatureVerifier::Verdict::kOk);
  EXPECT_EQ(v.verify(good, now), SignatureVerifier::Verdict::kReplay);

  SignatureVerifier fresh(key);
  Bytes tampered = good;
  tampered[12] ^= 0x40;  // payload byte: signature no longer matches
  EXPECT_EQ(fresh.verify(tampered, now), SignatureVerifier::Verdict::kBadSignature);
  SignatureVerifier other(key_from_passphrase("wrong"));
  EXPECT_EQ(other.verify(good, now), SignatureVerifier::Verdict::kBadSignature);
  EXPECT_EQ(fresh.verify(from_hex(test::kCommandLong), now), SignatureVerifier::Verdict::kUnsigned);
  // A new stream whose first timestamp is more than a minute (6e6 * 10 us) old is refused.
  SignatureVerifier late(key);
  EXPECT_EQ(late.verify(good, 123456789000ULL + 6000001ULL), SignatureVerifier::Verdict::kTooOld);
}
