// JSON through nlohmann-json: cspm::Json to and from nlohmann::ordered_json, summary.json's
// layout, and reading a JSON file with its types (integers, reals, strings). Not installed.
#pragma once

#include <cspm/json.hpp>
#include <nlohmann/json.hpp>
#include <string>

namespace cspm::internal {

/// Objects keep their members in insertion order, as summary.json lists them.
using OrderedJson = nlohmann::ordered_json;

OrderedJson to_ordered_json(const Json& v);
/// Integers stay integers (an unsigned one beyond long becomes a real), reals reals.
Json from_ordered_json(const OrderedJson& v);

/// summary.json's layout: two spaces per level, one member or element a line, arrays of numbers
/// (and nulls) on one line, scalars as nlohmann-json writes them (a real always has a '.' or an
/// exponent, so it reads back as a real; a non-finite one is null); a final newline after an
/// object at the top.
std::string json_text(const OrderedJson& v);

/// Parses JSON text; throws std::runtime_error "invalid JSON at offset N: ..." on an error.
OrderedJson parse_json(const std::string& text);
/// Reads and parses a JSON file; throws std::runtime_error naming the file.
OrderedJson read_json_file(const std::string& path);

}  // namespace cspm::internal
