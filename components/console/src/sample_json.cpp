#include "beatsync/console/sample_json.hpp"

#include <cmath>
#include <cstring>

#include "beatsync/common/error.hpp"

namespace beatsync::console {

using nlohmann::json;
using recorder::BlobElement;
using recorder::ColumnType;

namespace {

template <typename Number>
json NumbersOf(const recorder::Blob& b) {
  json out = json::array();
  const std::size_t n = b.size() / sizeof(Number);
  for (std::size_t i = 0; i < n; ++i) {
    Number v;
    std::memcpy(&v, b.data() + i * sizeof(Number), sizeof(Number));
    if (std::isfinite(v))
      out.push_back(v);
    else
      out.push_back(nullptr);
  }
  return out;
}

}  // namespace

json RowToJson(const std::vector<recorder::Column>& columns, const std::vector<recorder::Value>& values) {
  if (columns.size() != values.size())
    throw InputError("a row of " + std::to_string(values.size()) + " values for " + std::to_string(columns.size()) +
                     " columns");
  json out = json::object();
  for (std::size_t i = 0; i < columns.size(); ++i) {
    const auto& c = columns[i];
    const auto& v = values[i];
    if (const auto* n = std::get_if<std::int64_t>(&v)) {
      out[c.name] = *n;
    } else if (const auto* r = std::get_if<double>(&v)) {
      if (std::isfinite(*r))
        out[c.name] = *r;
      else
        out[c.name] = nullptr;
    } else if (const auto* t = std::get_if<std::string>(&v)) {
      out[c.name] = *t;
    } else if (const auto* b = std::get_if<recorder::Blob>(&v)) {
      switch (c.element) {
        case BlobElement::kFloat32: out[c.name] = NumbersOf<float>(*b); break;
        case BlobElement::kFloat64: out[c.name] = NumbersOf<double>(*b); break;
        case BlobElement::kBytes: out[c.name] = b->size(); break;
      }
    }
  }
  return out;
}

json RowSchema(const std::string& title, const std::vector<recorder::Column>& columns) {
  json properties = json::object();
  for (const auto& c : columns) {
    switch (c.type) {
      case ColumnType::kInteger: properties[c.name] = {{"type", "integer"}}; break;
      case ColumnType::kReal: properties[c.name] = {{"type", {"number", "null"}}}; break;
      case ColumnType::kText: properties[c.name] = {{"type", "string"}}; break;
      case ColumnType::kBlob:
        if (c.element == BlobElement::kBytes)
          properties[c.name] = {{"type", "integer"}, {"description", "length in bytes"}};
        else
          properties[c.name] = {{"type", "array"}, {"items", {{"type", {"number", "null"}}}}};
        break;
    }
  }
  return {{"title", title}, {"type", "object"}, {"properties", properties}};
}

std::string Base64(const std::uint8_t* data, std::size_t size) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  std::size_t i = 0;
  for (; i + 2 < size; i += 3) {
    const std::uint32_t v = (std::uint32_t{data[i]} << 16) | (std::uint32_t{data[i + 1]} << 8) | data[i + 2];
    out.push_back(kAlphabet[(v >> 18) & 63]);
    out.push_back(kAlphabet[(v >> 12) & 63]);
    out.push_back(kAlphabet[(v >> 6) & 63]);
    out.push_back(kAlphabet[v & 63]);
  }
  if (i + 1 == size) {
    const std::uint32_t v = std::uint32_t{data[i]} << 16;
    out.push_back(kAlphabet[(v >> 18) & 63]);
    out.push_back(kAlphabet[(v >> 12) & 63]);
    out += "==";
  } else if (i + 2 == size) {
    const std::uint32_t v = (std::uint32_t{data[i]} << 16) | (std::uint32_t{data[i + 1]} << 8);
    out.push_back(kAlphabet[(v >> 18) & 63]);
    out.push_back(kAlphabet[(v >> 12) & 63]);
    out.push_back(kAlphabet[(v >> 6) & 63]);
    out.push_back('=');
  }
  return out;
}

}  // namespace beatsync::console
