// Writes the binary seed corpora of the radar and MAVLink fuzz targets (tests/fuzz/radar,
// tests/fuzz/mavlink) from the real encoders, so every seed starts as a valid stream:
//   make_seeds <tests/fuzz>
// Each file is one fuzz input: the target's control byte (see fuzz_radar.cpp, fuzz_mavlink.cpp)
// followed by the stream. Deterministic: the same files every run.
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "dsaa/mavlink/frame.hpp"
#include "dsaa/mavlink/messages.hpp"
#include "dsaa/radar/protocol.hpp"

namespace r = dsaa::radar;
namespace m = dsaa::mavlink;

namespace {

void write(const std::string& path, uint8_t ctl, const std::vector<uint8_t>& bytes) {
  std::ofstream out(path, std::ios::binary);
  out.put(static_cast<char>(ctl));
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!out) std::fprintf(stderr, "cannot write %s\n", path.c_str());
}

void append(std::vector<uint8_t>& a, const std::vector<uint8_t>& b) { a.insert(a.end(), b.begin(), b.end()); }

r::PlotBatch batch(uint32_t scan, size_t plots) {
  r::PlotBatch b;
  b.scan_id = scan;
  b.scan_start_ns = 1000000000LL * scan;
  b.scan_end_ns = b.scan_start_ns + 500000000;
  for (size_t i = 0; i < plots; ++i) {
    r::Plot p;
    p.plot_id = static_cast<uint32_t>(i);
    p.sample_time_ns = b.scan_start_ns + 1000 * static_cast<int64_t>(i);
    p.range_m = 1500.0 + 250.0 * static_cast<double>(i);
    p.azimuth_rad = -0.5 + 0.1 * static_cast<double>(i);
    p.elevation_rad = 0.05;
    p.range_rate_mps = -40;
    p.snr_db = 18;
    p.range_sigma_m = 5;
    p.azimuth_sigma_rad = 0.01;
    p.elevation_sigma_rad = 0.01;
    p.range_rate_sigma_mps = 0.5;
    b.plots.push_back(p);
  }
  return b;
}

void radar(const std::string& dir) {
  r::Status s;
  s.radar_time_ns = 123456789;
  s.state = r::RadarState::Scanning;
  s.transmitting = true;
  s.scan_period_s = 1.0;
  s.scans_completed = 7;
  const auto st = r::encode(s, 1);
  const auto b0 = r::encode(batch(1, 0), 2);
  const auto b3 = r::encode(batch(2, 3), 3);
  write(dir + "/status", 0, st);
  write(dir + "/batch_empty", 0, b0);
  write(dir + "/batch_3", 0x80, b3);
  std::vector<uint8_t> mixed = {'x', 'y', 'D', 'S', 'R'};  // garbage and a magic prefix first
  append(mixed, st);
  append(mixed, b3);
  append(mixed, r::encode(s, 9));  // a sequence gap
  write(dir + "/mixed_chunked", 7, mixed);
  std::vector<uint8_t> cut(b3.begin(), b3.begin() + 60);  // a frame cut short by the next
  append(cut, st);
  write(dir + "/truncated_then_status", 0, cut);
  std::vector<uint8_t> many = r::encode(batch(3, 20), 4);
  many[30] ^= 0xFF;  // a payload CRC mismatch, repaired when bit 7 is set
  write(dir + "/batch_20_corrupt", 0x80 | 13, many);
}

void mavlink(const std::string& dir) {
  m::Encoder gcs(255, 190);
  m::CommandLong c;
  c.target_system = 1;
  c.target_component = 1;
  c.command = m::mav_cmd::kUser3;
  c.param1 = 2;
  m::Heartbeat hb;
  hb.type = m::mav_type::kGcs;
  m::Bytes d = gcs.encode(hb);
  append(d, gcs.encode(c));
  write(dir + "/heartbeat_command", 0, d);
  c.command = m::mav_cmd::kUser1;
  write(dir + "/command_start", 0x05, gcs.encode(c));
  m::Encoder signer(255, 190);
  m::SigningParams sp;
  for (size_t i = 0; i < sp.key.size(); ++i) sp.key[i] = static_cast<uint8_t>(i * 7 + 1);  // fuzz_mavlink's key
  signer.enable_signing(sp);
  write(dir + "/signed_command", 0x40, signer.encode(c, 4000));
  m::Statustext t;
  t.severity = m::mav_severity::kWarning;
  t.text = "DSAA: fuzz seed";
  m::Bytes g = {0xFE, 0x09, 0x00};  // a MAVLink 1 start and garbage first
  append(g, gcs.encode(t));
  write(dir + "/garbage_statustext", 0, g);
  // "Built" mode records: [selector, sysid, compid, flags, n, payload...]: COMMAND_LONG
  // (selector 4) to system 1 / component 1, signed (flags 1), then a heartbeat.
  m::Bytes rec = {4, 255, 190, 1, 33};
  const m::Bytes p = c.pack();
  rec.insert(rec.end(), p.begin(), p.end());
  append(rec, {0, 255, 190, 0, 9, 0, 0, 0, 0, 6, 8, 0, 0, 3});
  write(dir + "/built_signed_command", 0xC0, rec);
  rec[3] = 0;
  write(dir + "/built_command", 0xA0, rec);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_seeds <tests/fuzz>\n");
    return 2;
  }
  const std::string root = argv[1];
  radar(root + "/radar");
  mavlink(root + "/mavlink");
  return 0;
}
