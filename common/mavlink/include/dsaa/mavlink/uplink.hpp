// The command uplink of the ground link: datagrams from the GCS are parsed, authorised (source
// address, and signature when a key is configured), and COMMAND_LONG is checked and turned into
// a DSAA command plus its COMMAND_ACK. No sockets here: the service passes datagrams in.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "dsaa/core/token_bucket.hpp"
#include "dsaa/mavlink/frame.hpp"
#include "dsaa/mavlink/messages.hpp"
#include "dsaa/mavlink/signing.hpp"

namespace dsaa::mavlink {

enum class GcsAction { kStartTest, kTerminateTest, kPauseTest, kSetAvoidMode };
const char* to_string(GcsAction a);

/// MAV_CMD ids of the DSAA commands (defaults: MAV_CMD_USER_1..4).
struct CommandMap {
  uint16_t start_test = mav_cmd::kUser1;      // no parameters
  uint16_t terminate_test = mav_cmd::kUser2;  // no parameters
  uint16_t set_avoid_mode = mav_cmd::kUser3;  // param1 = 0 OFF, 1 ADVISORY, 2 AUTO
  uint16_t pause_test = mav_cmd::kUser4;      // no parameters
};

struct UplinkOptions {
  uint8_t sysid = 1;                 // this vehicle
  uint8_t compid = 1;
  CommandMap commands;
  std::string allowed_address;       // the GCS's IP address; datagrams from others are refused
  std::vector<uint8_t> allowed_sysids;  // MAVLink system ids commands may come from (empty: any)
  std::optional<SecretKey> key;      // when set, only validly signed frames are accepted
  // Commands accepted at most this many per second on average, command_burst at once (a token
  // bucket on the local signing clock); beyond, TEMPORARILY_REJECTED and counted. 0: no limit.
  double max_commands_per_s = 5;
  double command_burst = 5;
};

struct AcceptedCommand {
  GcsAction action = GcsAction::kStartTest;
  uint16_t mav_command = 0;
  int32_t int_param = 0;
  double float_param = 0;
  uint8_t source_sysid = 0, source_compid = 0;
};

/// One answered COMMAND_LONG. `command` is set when it was accepted; the caller publishes it
/// and, if that fails, sets ack.result = FAILED before sending the ack.
struct CommandDecision {
  std::optional<AcceptedCommand> command;
  CommandAck ack;
  std::string reason;  // why refused ("" when accepted)
};

struct UplinkResult {
  std::vector<CommandDecision> decisions;  // each needs its ack sent back
  std::vector<std::string> refusals;       // log lines: every refused datagram/frame/command
};

/// Cumulative counters (reported in health).
struct UplinkCounters {
  uint64_t datagrams = 0;
  uint64_t frames = 0;               // good frames from the GCS
  uint64_t parse_errors = 0;         // garbage, bad CRC, bad length, truncated, unknown id
  uint64_t refused_source = 0;       // datagrams from an address other than the GCS
  uint64_t refused_unsigned = 0;
  uint64_t refused_signature = 0;    // bad signature, replay, too old
  uint64_t refused_sysid = 0;        // a COMMAND_LONG from a system id not in allowed_sysids
  uint64_t gcs_heartbeats = 0;
  uint64_t other_messages = 0;       // valid frames the gateway does not act on
  uint64_t cmd_accepted = 0;
  uint64_t cmd_denied = 0;           // bad target or parameter
  uint64_t cmd_unsupported = 0;      // unknown command id
  uint64_t cmd_failed = 0;           // accepted but could not be delivered
  uint64_t cmd_rate_limited = 0;     // valid, but over max_commands_per_s: TEMPORARILY_REJECTED
};

class Uplink {
 public:
  explicit Uplink(UplinkOptions options);

  /// Handles one datagram from `source_address` (dotted IP). `now_sign_ts` is the local
  /// signing timestamp, for the signature age check.
  UplinkResult on_datagram(const Bytes& data, const std::string& source_address, uint64_t now_sign_ts);

  /// Checks one COMMAND_LONG (already authorised) and decides its ACK.
  CommandDecision decide(const CommandLong& cmd, uint8_t source_sysid, uint8_t source_compid) const;

  void count_failed() { ++counters_.cmd_failed; if (counters_.cmd_accepted) --counters_.cmd_accepted; }
  const UplinkCounters& counters() const { return counters_; }
  /// Parser errors by kind (to_string(ParseError) -> count).
  const std::map<std::string, uint64_t>& parse_errors_by_kind() const { return errors_by_kind_; }

 private:
  UplinkOptions opt_;
  std::optional<SignatureVerifier> verifier_;
  UplinkCounters counters_;
  std::map<std::string, uint64_t> errors_by_kind_;
  std::optional<core::TokenBucket> commands_;  // the command limit (none: max_commands_per_s 0)
};

}  // namespace dsaa::mavlink
