#pragma once
// The `--json` reports, through nlohmann-json: ordered_json keeps keys in the order they
// were set; numbers print in the shortest form that reads back to the same double; NaN
// and infinities, which JSON cannot carry, print as null.

#include <string>
#include <string_view>

#include <nlohmann/json.hpp>

namespace syncseg::tools {

using Json = nlohmann::ordered_json;

/// The document, indented by two spaces per level, ending without a newline.
inline std::string dump_json(const Json& doc) { return doc.dump(2); }

/// Parse a JSON document (RFC 8259); throws nlohmann::json::parse_error (a std::exception)
/// naming the byte of the first problem.
inline Json parse_json(std::string_view text) { return Json::parse(text); }

}  // namespace syncseg::tools
