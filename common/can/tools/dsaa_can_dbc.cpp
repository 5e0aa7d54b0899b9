// dsaa-can-dbc — writes the CAN catalogue as a DBC file (stdout, or the file given).
//   build/bin/dsaa-can-dbc deploy/can/dsaa.dbc
#include <fstream>
#include <iostream>

#include "dsaa/can/dbc.hpp"

int main(int argc, char** argv) {
  const std::string text = dsaa::can::write_dbc();
  if (argc < 2) {
    std::cout << text;
    return 0;
  }
  std::ofstream o(argv[1]);
  o << text;
  if (!o) {
    std::cerr << "dsaa-can-dbc: error: cannot write " << argv[1] << "\n";
    return 2;
  }
  return 0;
}
