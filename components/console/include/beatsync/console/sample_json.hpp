// A topic's samples as JSON objects, and the JSON schema they follow: the console's channels
// (encoding "json", schemaEncoding "jsonschema"). Built from the recording's field list
// (recorder/topics.hpp), so the live view and the recording decode a type's fields one way:
// reception_ns, the header's stamps, seq and source_id, then the type's own fields (enums by
// their IDL names, float sequences as arrays of numbers).
#pragma once

#include <nlohmann/json.hpp>

#include <cstdint>
#include <string>
#include <vector>

#include "beatsync/recorder/topics.hpp"

namespace beatsync::console {

// A row's values as one JSON object keyed by the columns' names. A non-finite real is null
// (JSON has no NaN); a blob of numbers an array; a blob of bytes its length.
nlohmann::json RowToJson(const std::vector<recorder::Column>& columns, const std::vector<recorder::Value>& values);
// The JSON schema of RowToJson's objects for those columns, titled `title`.
nlohmann::json RowSchema(const std::string& title, const std::vector<recorder::Column>& columns);

// The columns of a binding without the cdr (the console sends the decoded fields only).
template <typename Binding>
std::vector<recorder::Column> JsonColumns(const Binding& b) {
  auto columns = b.Columns();
  columns.pop_back();  // cdr
  return columns;
}

template <typename Binding>
nlohmann::json SampleToJson(const Binding& b, const typename Binding::Sample& s, std::int64_t reception_ns,
                            const std::vector<recorder::Column>& columns) {
  return RowToJson(columns, b.Values(s, reception_ns, /*with_cdr=*/false));
}

// Standard base64 (RFC 4648, with padding): how JSON carries bytes (Foxglove's image data).
std::string Base64(const std::uint8_t* data, std::size_t size);

}  // namespace beatsync::console
