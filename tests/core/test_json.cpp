// summary.json's JSON (cspm/json.hpp over nlohmann-json): its layout byte for byte, numbers that
// keep their type through a write and a read, non-finite numbers as null, parse errors.
#include <gtest/gtest.h>

#include <cmath>
#include <cspm/json.hpp>
#include <cspm_internal/json_text.hpp>
#include <stdexcept>

namespace cspm {
namespace {

Json sample() {
  Json j = Json::object();
  j.set("status", "completed");
  j.set("steps", 12);
  j.set("t_end", 0.2);
  j.set("two", 2.0);
  j.set("nan", NAN);
  j.set("momentum", std::vector<double>{0.0, -1.5e-20});
  Json& list = j["walls"] = Json::array();
  list.push(Json::object()).set("name", "left \"end\"\n");
  j.set("empty", Json::object());
  j.set("none", Json::array());
  return j;
}

// The layout of summary.json: one member a line, two spaces per level, arrays of numbers on one
// line; the numbers as nlohmann-json writes them (2.0 keeps its '.0', so it reads back a real).
TEST(Json, WritesSummaryLayout) {
  EXPECT_EQ(sample().dump(),
            "{\n"
            "  \"status\": \"completed\",\n"
            "  \"steps\": 12,\n"
            "  \"t_end\": 0.2,\n"
            "  \"two\": 2.0,\n"
            "  \"nan\": null,\n"
            "  \"momentum\": [0.0, -1.5e-20],\n"
            "  \"walls\": [\n"
            "    {\n"
            "      \"name\": \"left \\\"end\\\"\\n\"\n"
            "    }\n"
            "  ],\n"
            "  \"empty\": {},\n"
            "  \"none\": []\n"
            "}\n");
}

// What is written reads back with its types: an integer as an integer, a real as a real (the
// Boost.PropertyTree reader made every one a string), the text unchanged when written again.
TEST(Json, NumbersKeepTheirTypesThroughTextAndBack) {
  const std::string text = sample().dump();
  const Json back = Json::parse(text);
  EXPECT_EQ(back.find("steps")->kind(), Json::Kind::integer);
  EXPECT_EQ(back.find("steps")->integer(), 12);
  EXPECT_EQ(back.find("two")->kind(), Json::Kind::number);
  EXPECT_EQ(back.find("two")->number(), 2.0);
  EXPECT_EQ(back.find("t_end")->number(), 0.2);  // the shortest text that reads back exactly
  EXPECT_TRUE(back.find("nan")->is_null());
  EXPECT_TRUE(std::isnan(back.find("nan")->number()));
  EXPECT_EQ(back.find("walls")->items()[0].second.find("name")->string(), "left \"end\"\n");
  EXPECT_EQ(back.dump(), text);
  // Through nlohmann's value as the study runner reads it.
  const internal::OrderedJson o = internal::parse_json(text);
  EXPECT_TRUE(o.at("steps").is_number_integer());
  EXPECT_TRUE(o.at("two").is_number_float());
  EXPECT_EQ(internal::json_text(o), text);
}

TEST(Json, LargeIntegersStayExact) {
  const long big = (1L << 62) + 1;  // not a double: through number() it would round
  Json j = Json::object();
  j.set("n", big);
  EXPECT_EQ(Json::parse(j.dump()).find("n")->integer(), big);
}

TEST(Json, ParseErrorNamesTheOffset) {
  try {
    Json::parse("{\"a\": 1,, }");
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("invalid JSON at offset 9"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace cspm
