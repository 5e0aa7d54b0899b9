// The catalogue as a DBC file (the format CAN tools read: Vector CANdb++, cantools, SavvyCAN),
// and a reader of the subset this project writes (BU_, BO_, SG_, CM_, BA_ cycle time and
// saturation, VAL_), used by test_can_dbc to check the committed file against the catalogue.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "dsaa/can/catalogue.hpp"

namespace dsaa::can {

/// The DBC text of catalogue().
std::string write_dbc();

struct DbcSignal {
  std::string name;
  unsigned start = 0, length = 0;
  bool little_endian = true, is_signed = false;
  double scale = 1, offset = 0, min = 0, max = 0;
  std::string unit;
  std::vector<std::string> receivers;
  std::string comment;
  bool saturate = false;
  std::map<long long, std::string> values;  // VAL_ table
};
struct DbcMessage {
  unsigned id = 0;
  std::string name;
  unsigned dlc = 0;
  std::string sender;
  unsigned cycle_ms = 0;
  std::string comment;
  std::vector<DbcSignal> signals;
};
struct Dbc {
  std::vector<std::string> nodes;
  std::vector<DbcMessage> messages;
};

/// Parses DBC text; throws std::runtime_error naming the line that could not be read.
Dbc parse_dbc(const std::string& text);

}  // namespace dsaa::can
