#include "json_writer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

using dsaa::gcs::JsonWriter;

TEST(GcsJsonWriter, NestingAndSeparators) {
  JsonWriter j;
  j.begin_object().kv("a", 1).key("b").begin_array().value(1.5).value("x").begin_object().end_object().end_array();
  j.kv("c", true).key("d").raw("null").end_object();
  EXPECT_EQ(j.str(), R"({"a":1,"b":[1.5,"x",{}],"c":true,"d":null})");
}

TEST(GcsJsonWriter, EscapesStrings) {
  JsonWriter j;
  j.begin_array().value(std::string("q\"b\\n\nt\t\x01")).end_array();
  EXPECT_EQ(j.str(), "[\"q\\\"b\\\\n\\nt\\t\\u0001\"]");
}

TEST(GcsJsonWriter, NonFiniteIsNull) {
  JsonWriter j;
  j.begin_array().value(std::nan("")).value(std::numeric_limits<double>::infinity()).value(-0.25).end_array();
  EXPECT_EQ(j.str(), "[null,null,-0.25]");
}

TEST(GcsJsonWriter, IntegersKeepFullPrecision) {
  JsonWriter j;
  j.begin_array().value(static_cast<int64_t>(1765640000123456789LL)).value(static_cast<uint64_t>(18446744073709551615ULL)).end_array();
  EXPECT_EQ(j.str(), "[1765640000123456789,18446744073709551615]");
}
