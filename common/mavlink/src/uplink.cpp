#include "dsaa/mavlink/uplink.hpp"

#include <stdexcept>

#include <algorithm>

#include <cmath>
#include <sstream>

namespace dsaa::mavlink {

const char* to_string(GcsAction a) {
  switch (a) {
    case GcsAction::kStartTest: return "start_test";
    case GcsAction::kTerminateTest: return "terminate_test";
    case GcsAction::kPauseTest: return "pause_test";
    case GcsAction::kSetAvoidMode: return "set_avoid_mode";
  }
  return "?";
}

Uplink::Uplink(UplinkOptions options) : opt_(std::move(options)) {
  if (opt_.key) verifier_.emplace(*opt_.key);
  if (!(opt_.max_commands_per_s >= 0) || !(opt_.command_burst >= 1))
    throw std::invalid_argument("uplink: max_commands_per_s must be >= 0 and command_burst >= 1");
  if (opt_.max_commands_per_s > 0) commands_.emplace(opt_.max_commands_per_s, opt_.command_burst);
}

CommandDecision Uplink::decide(const CommandLong& cmd, uint8_t src_sys, uint8_t src_comp) const {
  CommandDecision d;
  d.ack.command = cmd.command;
  d.ack.target_system = src_sys;
  d.ack.target_component = src_comp;
  auto refuse = [&](uint8_t result, const std::string& why) {
    d.ack.result = result;
    d.reason = "COMMAND_LONG " + std::to_string(cmd.command) + " from " + std::to_string(src_sys) + "/" +
               std::to_string(src_comp) + ": " + why;
    return d;
  };
  if (cmd.target_system != 0 && cmd.target_system != opt_.sysid) {
    return refuse(mav_result::kDenied, "target_system " + std::to_string(cmd.target_system) +
                                           " is not this system (" + std::to_string(opt_.sysid) + ")");
  }
  if (cmd.target_component != 0 && cmd.target_component != opt_.compid) {
    return refuse(mav_result::kDenied, "target_component " + std::to_string(cmd.target_component) +
                                           " is not this component (" + std::to_string(opt_.compid) + ")");
  }
  AcceptedCommand a;
  a.mav_command = cmd.command;
  a.source_sysid = src_sys;
  a.source_compid = src_comp;
  const CommandMap& m = opt_.commands;
  if (cmd.command == m.start_test) {
    a.action = GcsAction::kStartTest;
  } else if (cmd.command == m.terminate_test) {
    a.action = GcsAction::kTerminateTest;
  } else if (cmd.command == m.pause_test) {
    a.action = GcsAction::kPauseTest;
  } else if (cmd.command == m.set_avoid_mode) {
    a.action = GcsAction::kSetAvoidMode;
    const float p = cmd.param1;
    if (!std::isfinite(p)) return refuse(mav_result::kDenied, "set_avoid_mode param1 is not a number");
    if (p != std::floor(p) || p < 0 || p > 2) {
      std::ostringstream os;
      os << "set_avoid_mode param1 " << p << " out of range (0 OFF, 1 ADVISORY, 2 AUTO)";
      return refuse(mav_result::kDenied, os.str());
    }
    a.int_param = static_cast<int32_t>(p);
  } else {
    return refuse(mav_result::kUnsupported, "command id not supported by the DSAA gateway");
  }
  d.ack.result = mav_result::kAccepted;
  d.command = a;
  return d;
}

namespace {
// The DENIED answer to a COMMAND_LONG frame refused before its content was decided on.
CommandDecision denied(const Frame& f, std::string why) {
  CommandDecision d;
  d.ack.command = CommandLong::unpack(f.payload).command;
  d.ack.result = mav_result::kDenied;
  d.ack.target_system = f.sysid;
  d.ack.target_component = f.compid;
  d.reason = std::move(why);
  return d;
}
}  // namespace

UplinkResult Uplink::on_datagram(const Bytes& data, const std::string& source, uint64_t now_sign_ts) {
  UplinkResult r;
  ++counters_.datagrams;
  if (source != opt_.allowed_address) {
    ++counters_.refused_source;
    r.refusals.push_back("datagram of " + std::to_string(data.size()) + " bytes from " + source +
                         " refused: not the configured GCS address " + opt_.allowed_address);
    return r;
  }
  Parser parser;  // one datagram holds whole frames: a frame never spans datagrams
  auto events = parser.feed(data);
  auto tail = parser.flush();
  events.insert(events.end(), std::make_move_iterator(tail.begin()), std::make_move_iterator(tail.end()));
  for (auto& ev : events) {
    if (!ev.frame) {
      ++counters_.parse_errors;
      ++errors_by_kind_[to_string(ev.error)];
      r.refusals.push_back(std::string("malformed data from ") + source + " (" + to_string(ev.error) + "): " + ev.reason);
      continue;
    }
    const Frame& f = *ev.frame;
    const auto info = message_info(f.msgid);
    if (verifier_) {
      const auto v = verifier_->verify(f.raw, now_sign_ts);
      if (v != SignatureVerifier::Verdict::kOk) {
        if (v == SignatureVerifier::Verdict::kUnsigned) ++counters_.refused_unsigned;
        else ++counters_.refused_signature;
        const std::string why = std::string(info->name) + " from " + std::to_string(f.sysid) + "/" +
                                std::to_string(f.compid) + " refused: " + SignatureVerifier::describe(v);
        r.refusals.push_back(why);
        if (f.msgid == CommandLong::kId) {
          ++counters_.cmd_denied;
          r.decisions.push_back(denied(f, why));
        }
        continue;
      }
    }
    ++counters_.frames;
    if (f.msgid == Heartbeat::kId) {
      ++counters_.gcs_heartbeats;
    } else if (f.msgid == CommandLong::kId && !opt_.allowed_sysids.empty() &&
               std::find(opt_.allowed_sysids.begin(), opt_.allowed_sysids.end(), f.sysid) == opt_.allowed_sysids.end()) {
      // A sender this vehicle does not take commands from: DENIED, counted.
      const std::string why = "COMMAND_LONG " + std::to_string(CommandLong::unpack(f.payload).command) + " from system " +
                              std::to_string(f.sysid) + " refused: not an allowed GCS system id";
      ++counters_.refused_sysid;
      ++counters_.cmd_denied;
      r.refusals.push_back(why);
      r.decisions.push_back(denied(f, why));
    } else if (f.msgid == CommandLong::kId) {
      CommandDecision d = decide(CommandLong::unpack(f.payload), f.sysid, f.compid);
      // The bucket runs on the local signing clock (10 us units).
      if (d.ack.result == mav_result::kAccepted && commands_ &&
          !commands_->take(static_cast<int64_t>(now_sign_ts) * 10000)) {
        d.command.reset();
        d.ack.result = mav_result::kTemporarilyRejected;
        d.reason = std::string("COMMAND_LONG ") + std::to_string(d.ack.command) + " from " + std::to_string(f.sysid) +
                   " refused: over the rate limit of " + std::to_string(opt_.max_commands_per_s) + " commands/s";
        ++counters_.cmd_rate_limited;
        r.refusals.push_back(d.reason);
        r.decisions.push_back(std::move(d));
        continue;
      }
      switch (d.ack.result) {
        case mav_result::kAccepted: ++counters_.cmd_accepted; break;
        case mav_result::kUnsupported: ++counters_.cmd_unsupported; break;
        default: ++counters_.cmd_denied; break;
      }
      if (!d.reason.empty()) r.refusals.push_back(d.reason);
      r.decisions.push_back(std::move(d));
    } else {
      ++counters_.other_messages;
    }
  }
  return r;
}

}  // namespace dsaa::mavlink
