#include "airloads/json_input.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <charconv>
#include <cmath>
#include <system_error>
#include <tuple>

namespace rotorcouple::airloads {

namespace {

std::string in_quotes(std::string_view s) {
  return "\"" + std::string(s) + "\"";
}

std::string join(const std::vector<std::string>& items, std::string_view separator) {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i > 0) out += separator;
    out += items[i];
  }
  return out;
}

std::string unit_suffix(std::string_view unit) {
  if (unit.empty() || unit == "-") return "";
  return " (" + std::string(unit) + ")";
}

std::string catalogue_unit(std::string_view unit) {
  return unit.empty() ? "-" : std::string(unit);
}

// "a number > 0 (m)", "a number in [0, 1]", "a number".
std::string expected_number(const Range& range, std::string_view unit) {
  std::string text = "a number";
  if (range.lower || range.upper) {
    const bool interval = range.lower && range.upper;
    text += interval ? " in " + range.text() : " " + range.text();
  }
  return text + unit_suffix(unit);
}

std::string expected_integer(const IntegerRange& range) {
  const bool interval = range.max.has_value();
  return "an integer" + (interval ? " in " + range.text() : " " + range.text());
}

std::string number_list(const std::vector<double>& values) {
  std::vector<std::string> items;
  items.reserve(values.size());
  for (double v : values)
    items.push_back(round_trip_text(v));
  return "[" + join(items, ", ") + "]";
}

bool is_utf8_continuation(unsigned char c) {
  return (c & 0xC0u) == 0x80u;
}

char lower_ascii(char c) {
  return static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
}

// Optimal string alignment distance (Levenshtein plus adjacent transpositions), case-insensitive.
std::size_t edit_distance(std::string_view a, std::string_view b) {
  const std::size_t n = a.size();
  const std::size_t m = b.size();
  std::vector<std::size_t> d((n + 1) * (m + 1));
  auto at = [m, &d](std::size_t i, std::size_t j) -> std::size_t& { return d[i * (m + 1) + j]; };
  for (std::size_t i = 0; i <= n; ++i)
    at(i, 0) = i;
  for (std::size_t j = 0; j <= m; ++j)
    at(0, j) = j;
  for (std::size_t i = 1; i <= n; ++i) {
    for (std::size_t j = 1; j <= m; ++j) {
      const std::size_t cost = lower_ascii(a[i - 1]) == lower_ascii(b[j - 1]) ? 0 : 1;
      std::size_t best = std::min({at(i - 1, j) + 1, at(i, j - 1) + 1, at(i - 1, j - 1) + cost});
      if (i > 1 && j > 1 && lower_ascii(a[i - 1]) == lower_ascii(b[j - 2]) &&
          lower_ascii(a[i - 2]) == lower_ascii(b[j - 1]))
        best = std::min(best, at(i - 2, j - 2) + 1);
      at(i, j) = best;
    }
  }
  return at(n, m);
}

bool starts_with_ignoring_case(std::string_view text, std::string_view prefix) {
  if (prefix.size() > text.size()) return false;
  for (std::size_t i = 0; i < prefix.size(); ++i)
    if (lower_ascii(text[i]) != lower_ascii(prefix[i])) return false;
  return true;
}

std::string with_suggestion(std::string expected, std::string_view word,
                            const std::vector<std::string>& candidates) {
  if (const auto match = closest_match(word, candidates))
    expected += "; did you mean " + in_quotes(*match) + "?";
  return expected;
}

// ---------------------------------------------------------------------------------------------
// SAX handler that builds the document like nlohmann's own DOM parser, but rejects duplicate keys
// (nlohmann silently keeps the last one, which hides typos such as two "radius_m") and limits the
// nesting depth (error messages print values recursively).
class CheckedDomBuilder {
 public:
  using json = nlohmann::json;

  struct Failure {
    bool syntax = false;  // a parser error at byte offset `position`
    std::size_t position = 0;
    std::string message;  // the parser's message
    std::string pointer;  // for structural errors
    std::string value;
    std::string expected;
  };

  json& result() { return root_; }
  const std::optional<Failure>& failure() const { return failure_; }

  bool null() { return add(json(nullptr)); }
  bool boolean(bool v) { return add(json(v)); }
  bool number_integer(json::number_integer_t v) { return add(json(v)); }
  bool number_unsigned(json::number_unsigned_t v) { return add(json(v)); }
  bool number_float(json::number_float_t v, const json::string_t&) { return add(json(v)); }
  bool string(json::string_t& v) { return add(json(std::move(v))); }
  bool binary(json::binary_t&) { return false; }  // never produced by the JSON parser

  bool start_object(std::size_t) { return open(json::object()); }
  bool start_array(std::size_t) { return open(json::array()); }
  bool end_object() { return close(); }
  bool end_array() { return close(); }

  bool key(json::string_t& k) {
    if (stack_.back()->contains(k)) {
      failure_ = Failure{false,
                         0,
                         {},
                         current_pointer() + "/" + escape(k),
                         "a second key " + in_quotes(k),
                         "each key at most once in an object"};
      return false;
    }
    pending_key_ = std::move(k);
    return true;
  }

  bool parse_error(std::size_t position, const std::string&, const json::exception& ex) {
    failure_ = Failure{true, position, ex.what(), {}, {}, {}};
    return false;
  }

 private:
  static std::string escape(std::string_view token) {
    std::string out;
    for (char c : token) {
      if (c == '~')
        out += "~0";
      else if (c == '/')
        out += "~1";
      else
        out += c;
    }
    return out;
  }

  std::string current_pointer() const { return join(path_, ""); }

  // Where the next value goes; nullptr for the root.
  json* slot() {
    if (stack_.empty()) return &root_;
    json& parent = *stack_.back();
    if (parent.is_array()) {
      parent.push_back(nullptr);
      return &parent.back();
    }
    return &parent[pending_key_];
  }

  std::string next_token() const {
    if (stack_.empty()) return "";
    const json& parent = *stack_.back();
    return "/" + (parent.is_array() ? std::to_string(parent.size()) : escape(pending_key_));
  }

  bool add(json value) {
    *slot() = std::move(value);
    return true;
  }

  bool open(json container) {
    if (stack_.size() >= max_json_depth) {
      failure_ =
          Failure{false,
                  0,
                  {},
                  current_pointer() + next_token(),
                  "a value nested more than " + std::to_string(max_json_depth) + " levels deep",
                  "at most " + std::to_string(max_json_depth) + " levels of nesting"};
      return false;
    }
    const std::string token = next_token();
    json* target = slot();
    *target = std::move(container);
    if (!stack_.empty()) path_.push_back(token);
    stack_.push_back(target);
    return true;
  }

  bool close() {
    stack_.pop_back();
    if (!path_.empty()) path_.pop_back();
    return true;
  }

  json root_;
  std::vector<json*> stack_;
  std::vector<std::string> path_;  // one escaped "/token" per open container below the root
  std::string pending_key_;
  std::optional<Failure> failure_;
};

// nlohmann's messages read "[json.exception.parse_error.101] parse error at line 1, column 5:
// syntax error while parsing value - invalid literal; last read: 'tru'; expected ...". Keep the
// problem ("invalid literal") and what the parser expected; the location and the source excerpt
// are ours (its "last read" text is escaped and may span several tokens).
std::pair<std::string, std::string> split_parser_message(const std::string& message) {
  std::string text = message;
  if (const auto bracket = text.find("] ");
      text.rfind("[json.exception", 0) == 0 && bracket != std::string::npos)
    text = text.substr(bracket + 2);
  if (const auto colon = text.find(": ");
      text.rfind("parse error", 0) == 0 && colon != std::string::npos)
    text = text.substr(colon + 2);
  std::string context;
  static constexpr std::string_view syntax = "syntax error while parsing ";
  if (text.rfind(syntax, 0) == 0) {
    const auto dash = text.find(" - ");
    if (dash != std::string::npos) {
      context = text.substr(syntax.size(), dash - syntax.size());
      text = text.substr(dash + 3);
    }
  }
  std::string expected;
  if (const auto semicolon = text.find("; expected "); semicolon != std::string::npos) {
    expected = text.substr(semicolon + 11);
    text = text.substr(0, semicolon);
  }
  if (const auto last_read = text.find("; last read: "); last_read != std::string::npos)
    text = text.substr(0, last_read);
  std::string where = " (JSON syntax";
  if (!context.empty()) {
    const bool vowel = std::string_view("aeiou").find(context.front()) != std::string_view::npos;
    where += std::string(", while reading ") + (vowel ? "an " : "a ") + context;
  }
  where += ")";
  return {text, (expected.empty() ? std::string("valid JSON") : expected) + where};
}

// Length of the valid UTF-8 sequence starting at text[i], or 0 if the byte does not start one.
std::size_t utf8_sequence_length(std::string_view text, std::size_t i) {
  const auto c = static_cast<unsigned char>(text[i]);
  std::size_t n = 0;
  if (c < 0x80)
    return 1;
  else if (c >= 0xC2 && c <= 0xDF)
    n = 2;
  else if (c >= 0xE0 && c <= 0xEF)
    n = 3;
  else if (c >= 0xF0 && c <= 0xF4)
    n = 4;
  else
    return 0;
  if (i + n > text.size()) return 0;
  for (std::size_t k = 1; k < n; ++k)
    if (!is_utf8_continuation(static_cast<unsigned char>(text[i + k]))) return 0;
  return n;
}

// The line of text up to and including the offending byte (at most about 40 characters, leading
// blanks dropped), with control characters and invalid UTF-8 shown as '?', so that a garbled
// file still gives a readable message.
std::string source_excerpt(std::string_view text, std::size_t offending) {
  std::size_t end = std::min(offending + 1, text.size());
  if (end > 0 && (text[end - 1] == '\n' || text[end - 1] == '\r')) --end;
  std::size_t start = end;
  while (start > 0 && text[start - 1] != '\n')
    --start;
  while (start < end && (text[start] == ' ' || text[start] == '\t'))
    ++start;
  std::string prefix;
  if (end - start > 40) {
    start = end - 40;
    while (start < end && is_utf8_continuation(static_cast<unsigned char>(text[start])))
      ++start;
    prefix = "...";
  }
  std::string out = prefix;
  for (std::size_t i = start; i < end;) {
    const std::size_t n = utf8_sequence_length(text, i);
    const auto c = static_cast<unsigned char>(text[i]);
    if (n == 0 || c < 0x20 || c == 0x7F) {
      out += '?';
      i += n == 0 ? 1 : n;
    } else {
      out.append(text.substr(i, std::min(n, end - i)));
      i += n;
    }
  }
  return out;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

bool Range::contains(double x) const {
  if (!std::isfinite(x)) return false;
  if (lower && (lower_inclusive ? x < *lower : x <= *lower)) return false;
  if (upper && (upper_inclusive ? x > *upper : x >= *upper)) return false;
  return true;
}

std::string Range::text() const {
  if (lower && upper)
    return std::string(lower_inclusive ? "[" : "(") + round_trip_text(*lower) + ", " +
           round_trip_text(*upper) + (upper_inclusive ? "]" : ")");
  if (lower) return std::string(lower_inclusive ? ">= " : "> ") + round_trip_text(*lower);
  if (upper) return std::string(upper_inclusive ? "<= " : "< ") + round_trip_text(*upper);
  return "any";
}

std::string IntegerRange::text() const {
  if (max) return "[" + std::to_string(min) + ", " + std::to_string(*max) + "]";
  return ">= " + std::to_string(min);
}

std::string ArrayLength::text() const {
  if (max && *max == min) return "exactly " + std::to_string(min);
  if (max) return std::to_string(min) + " to " + std::to_string(*max);
  return "at least " + std::to_string(min);
}

void KeyCatalogue::record(KeyDescription key) {
  for (const KeyDescription& k : keys_) {
    if (k.pointer != key.pointer) continue;
    if (k.type != key.type || k.unit != key.unit || k.default_value != key.default_value ||
        k.allowed != key.allowed) {
      if (std::find(conflicts_.begin(), conflicts_.end(), key) == conflicts_.end())
        conflicts_.push_back(std::move(key));
    }
    return;
  }
  keys_.push_back(std::move(key));
}

const KeyDescription* KeyCatalogue::find(std::string_view pointer) const {
  for (const KeyDescription& k : keys_)
    if (k.pointer == pointer) return &k;
  return nullptr;
}

std::string KeyCatalogue::markdown_table(std::string_view prefix) const {
  std::string out =
      "| key | type | unit | default | allowed | description |\n"
      "|---|---|---|---|---|---|\n";
  for (const KeyDescription& k : keys_) {
    if (k.pointer.rfind(prefix, 0) != 0) continue;
    out += "| `" + k.pointer + "` | " + k.type + " | " + k.unit + " | " + k.default_value + " | " +
           k.allowed + " | " + k.description + " |\n";
  }
  return out;
}

// ---------------------------------------------------------------------------------------------

std::pair<std::size_t, std::size_t> line_and_column(std::string_view text, std::size_t offset) {
  offset = std::min(offset, text.size());
  std::size_t line = 1;
  std::size_t column = 1;
  for (std::size_t i = 0; i < offset; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\n') {
      ++line;
      column = 1;
    } else if (!is_utf8_continuation(c)) {
      ++column;
    }
  }
  return {line, column};
}

nlohmann::json parse_json(std::string_view text, const std::string& file,
                          InputErrorThrower thrower) {
  CheckedDomBuilder builder;
  const bool ok = nlohmann::json::sax_parse(text.begin(), text.end(), &builder);
  if (ok) return std::move(builder.result());
  const auto& failure = builder.failure();
  std::string location;
  std::string value;
  std::string expected;
  if (failure && failure->syntax) {
    // The parser reports how many bytes it had read, the offending one included.
    const std::size_t offending = failure->position > 0 ? failure->position - 1 : 0;
    const auto [line, column] = line_and_column(text, offending);
    location = line_column(line, column);
    std::tie(value, expected) = split_parser_message(failure->message);
    const std::string excerpt = source_excerpt(text, offending);
    value += excerpt.empty() ? std::string(" (empty input)") : " at '" + excerpt + "'";
  } else if (failure) {
    location = failure->pointer;
    value = failure->value;
    expected = failure->expected;
  } else {
    location = line_column(1, 1);
    value = "unreadable input";
    expected = "valid JSON";
  }
  thrower(file, location, value, expected);
  throw JsonInputError(file, location, value, expected);
}

std::string describe_json_value(const nlohmann::json& value, std::size_t max_chars) {
  std::string text = value.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
  if (text.size() <= max_chars) return text;
  std::size_t cut = max_chars;
  while (cut > 0 && is_utf8_continuation(static_cast<unsigned char>(text[cut])))
    --cut;
  return text.substr(0, cut) + "...";
}

std::optional<std::string> closest_match(std::string_view word,
                                         std::span<const std::string> candidates) {
  // A plausible typo: at most a third of the word's letters wrong (at least one, at most three),
  // or the word is the start of a candidate ("radius" for "radius_m", "omega" for "omega_rad_s").
  const std::size_t allowed = std::clamp<std::size_t>(word.size() / 3, 1, 3);
  std::optional<std::string> best;
  std::size_t best_distance = 0;
  for (const std::string& candidate : candidates) {
    const std::size_t distance = edit_distance(word, candidate);
    const bool prefix = word.size() >= 3 && starts_with_ignoring_case(candidate, word);
    if (distance > allowed && !prefix) continue;
    if (!best || distance < best_distance) {
      best = candidate;
      best_distance = distance;
    }
  }
  return best;
}

// ---------------------------------------------------------------------------------------------

JsonObjectReader::JsonObjectReader(const json& value, json_pointer pointer,
                                   const JsonReadContext& context)
    : JsonObjectReader(value, pointer, pointer.to_string(), context, false) {}

JsonObjectReader::JsonObjectReader(const json& value, json_pointer pointer, std::string pattern,
                                   const JsonReadContext& context, bool is_map)
    : object_(&value),
      pointer_(std::move(pointer)),
      pattern_(std::move(pattern)),
      context_(&context),
      is_map_(is_map) {
  if (!value.is_object())
    raise(pointer_.to_string().empty() ? std::string("/") : pointer_.to_string(),
          describe_json_value(value), "a JSON object {...}");
}

std::string JsonObjectReader::pointer_to(std::string_view key) const {
  return (pointer_ / std::string(key)).to_string();
}

std::string JsonObjectReader::pattern_of(std::string_view key) const {
  json_pointer token = json_pointer() / std::string(key);
  return pattern_ + (is_map_ ? std::string("/*") : token.to_string());
}

void JsonObjectReader::record(std::string_view key, std::string type, std::string_view unit,
                              std::string default_value, std::string allowed,
                              std::string_view description) const {
  if (context_->catalogue == nullptr) return;
  context_->catalogue->record(KeyDescription{
      pattern_of(key), std::move(type), catalogue_unit(unit), std::move(default_value),
      allowed.empty() ? "-" : std::move(allowed), std::string(description)});
}

void JsonObjectReader::raise(std::string location, std::string value, std::string expected) const {
  context_->thrower(context_->file, location, value, expected);
  throw JsonInputError(context_->file, std::move(location), std::move(value), std::move(expected));
}

void JsonObjectReader::raise_at(std::string_view key, const json* value,
                                std::string expected) const {
  raise(pointer_to(key),
        value != nullptr ? describe_json_value(*value) : "no value (the key is missing)",
        std::move(expected));
}

const nlohmann::json* JsonObjectReader::take(std::string_view key) {
  if (std::find(read_keys_.begin(), read_keys_.end(), key) == read_keys_.end())
    read_keys_.emplace_back(key);
  const auto it = object_->find(key);
  return it == object_->end() ? nullptr : &*it;
}

bool JsonObjectReader::has(std::string_view key) const {
  return object_->contains(key);
}

std::vector<std::string> JsonObjectReader::names() const {
  std::vector<std::string> out;
  for (const auto& item : object_->items())
    out.push_back(item.key());
  return out;
}

std::string_view JsonObjectReader::exactly_one_of(
    std::initializer_list<std::string_view> keys) const {
  std::vector<std::string> present;
  std::vector<std::string> all;
  std::string_view found;
  for (std::string_view k : keys) {
    all.push_back(in_quotes(k));
    if (has(k)) {
      present.push_back(in_quotes(k));
      found = k;
    }
  }
  if (present.size() == 1) return found;
  const std::string location = pointer_.to_string().empty() ? "/" : pointer_.to_string();
  if (present.empty())
    raise(location, "none of " + join(all, ", "), "exactly one of " + join(all, ", "));
  raise(location, "both " + join(present, " and "), "exactly one of " + join(all, ", "));
}

void JsonObjectReader::forbid(std::string_view key, std::string_view reason) const {
  if (!has(key)) return;
  raise_at(key, &object_->at(std::string(key)),
           "no " + in_quotes(key) + " key here: " + std::string(reason));
}

void JsonObjectReader::fail(std::string_view key, std::string_view expected) const {
  const auto it = object_->find(key);
  raise_at(key, it == object_->end() ? nullptr : &*it, std::string(expected));
}

void JsonObjectReader::fail_at_element(std::string_view key, std::size_t index,
                                       std::string_view expected) const {
  const auto it = object_->find(key);
  if (it == object_->end() || !it->is_array() || index >= it->size()) fail(key, expected);
  raise((pointer_ / std::string(key) / index).to_string(), describe_json_value((*it)[index]),
        std::string(expected));
}

void JsonObjectReader::finish() {
  for (const auto& item : object_->items()) {
    const std::string& key = item.key();
    if (std::find(read_keys_.begin(), read_keys_.end(), key) != read_keys_.end()) continue;
    std::string expected;
    if (read_keys_.empty())
      expected = "no keys in this object";
    else if (const auto match = closest_match(key, read_keys_))
      expected = "a known key; did you mean " + in_quotes(*match) + "?";
    else {
      std::vector<std::string> known;
      for (const std::string& k : read_keys_)
        known.push_back(in_quotes(k));
      expected = "one of the keys " + join(known, ", ");
    }
    raise(pointer_to(key), "unknown key " + in_quotes(key), expected);
  }
}

// ---------------------------------------------------------------------------------------------

double JsonObjectReader::number_value(std::string_view key, const json& value, const Range& range,
                                      std::string_view unit) const {
  if (!value.is_number() || !range.contains(value.get<double>()))
    raise_at(key, &value, expected_number(range, unit));
  return value.get<double>();
}

double JsonObjectReader::required_number(std::string_view key, const Range& range,
                                         std::string_view unit, std::string_view description) {
  record(key, "number", unit, "required", range.lower || range.upper ? range.text() : "",
         description);
  const json* value = take(key);
  if (value == nullptr) raise_at(key, nullptr, expected_number(range, unit));
  return number_value(key, *value, range, unit);
}

double JsonObjectReader::optional_number(std::string_view key, double default_value,
                                         const Range& range, std::string_view unit,
                                         std::string_view description) {
  record(key, "number", unit, round_trip_text(default_value),
         range.lower || range.upper ? range.text() : "", description);
  const json* value = take(key);
  return value == nullptr ? default_value : number_value(key, *value, range, unit);
}

std::optional<double> JsonObjectReader::maybe_number(std::string_view key, const Range& range,
                                                     std::string_view unit,
                                                     std::string_view description) {
  record(key, "number", unit, "optional", range.lower || range.upper ? range.text() : "",
         description);
  const json* value = take(key);
  if (value == nullptr) return std::nullopt;
  return number_value(key, *value, range, unit);
}

long long JsonObjectReader::integer_value(std::string_view key, const json& value,
                                          const IntegerRange& range) const {
  const double x = value.is_number() ? value.get<double>() : std::nan("");
  // 2^53: beyond it doubles no longer hold every integer (and the cast below must not overflow).
  const bool integral =
      std::isfinite(x) && std::floor(x) == x && std::fabs(x) <= 9007199254740992.0;
  if (!integral || x < static_cast<double>(range.min) ||
      (range.max && x > static_cast<double>(*range.max)))
    raise_at(key, &value, expected_integer(range));
  return static_cast<long long>(x);
}

long long JsonObjectReader::required_integer(std::string_view key, const IntegerRange& range,
                                             std::string_view description) {
  record(key, "integer", "-", "required", range.text(), description);
  const json* value = take(key);
  if (value == nullptr) raise_at(key, nullptr, expected_integer(range));
  return integer_value(key, *value, range);
}

long long JsonObjectReader::optional_integer(std::string_view key, long long default_value,
                                             const IntegerRange& range,
                                             std::string_view description) {
  record(key, "integer", "-", std::to_string(default_value), range.text(), description);
  const json* value = take(key);
  return value == nullptr ? default_value : integer_value(key, *value, range);
}

bool JsonObjectReader::required_bool(std::string_view key, std::string_view description) {
  record(key, "boolean", "-", "required", "true, false", description);
  const json* value = take(key);
  if (value == nullptr || !value->is_boolean()) raise_at(key, value, "true or false");
  return value->get<bool>();
}

bool JsonObjectReader::optional_bool(std::string_view key, bool default_value,
                                     std::string_view description) {
  record(key, "boolean", "-", default_value ? "true" : "false", "true, false", description);
  const json* value = take(key);
  if (value == nullptr) return default_value;
  if (!value->is_boolean()) raise_at(key, value, "true or false");
  return value->get<bool>();
}

std::string JsonObjectReader::required_string(std::string_view key, std::string_view description) {
  record(key, "string", "-", "required", "non-empty", description);
  const json* value = take(key);
  if (value == nullptr || !value->is_string() || value->get_ref<const std::string&>().empty())
    raise_at(key, value, "a non-empty string");
  return value->get<std::string>();
}

std::string JsonObjectReader::optional_string(std::string_view key, std::string_view default_value,
                                              std::string_view description) {
  record(key, "string", "-", in_quotes(default_value), "non-empty", description);
  const json* value = take(key);
  if (value == nullptr) return std::string(default_value);
  if (!value->is_string() || value->get_ref<const std::string&>().empty())
    raise_at(key, value, "a non-empty string");
  return value->get<std::string>();
}

std::optional<std::string> JsonObjectReader::maybe_string(std::string_view key,
                                                          std::string_view description) {
  record(key, "string", "-", "optional", "non-empty", description);
  const json* value = take(key);
  if (value == nullptr) return std::nullopt;
  if (!value->is_string() || value->get_ref<const std::string&>().empty())
    raise_at(key, value, "a non-empty string");
  return value->get<std::string>();
}

std::size_t JsonObjectReader::choice(std::string_view key, const std::vector<std::string>& names,
                                     std::optional<std::size_t> default_index,
                                     std::string_view description) {
  std::vector<std::string> quoted_names;
  for (const std::string& n : names)
    quoted_names.push_back(in_quotes(n));
  const std::string default_text = default_index && *default_index < names.size()
                                       ? in_quotes(names[*default_index])
                                       : "required";
  record(key, "enum", "-", default_text, join(names, ", "), description);
  const json* value = take(key);
  const std::string expected = "one of " + join(quoted_names, ", ");
  if (value == nullptr) {
    if (default_index && *default_index < names.size()) return *default_index;
    raise_at(key, nullptr, expected);
  }
  if (!value->is_string()) raise_at(key, value, expected);
  const std::string& given = value->get_ref<const std::string&>();
  const auto it = std::find(names.begin(), names.end(), given);
  if (it == names.end()) raise_at(key, value, with_suggestion(expected, given, names));
  return static_cast<std::size_t>(it - names.begin());
}

std::filesystem::path JsonObjectReader::path_value(std::string_view key, const json& value,
                                                   const std::filesystem::path& base_directory,
                                                   PathCheck check) const {
  if (!value.is_string() || value.get_ref<const std::string&>().empty() ||
      value.get_ref<const std::string&>().find('\0') != std::string::npos)
    raise_at(key, &value, "a non-empty path string");
  std::filesystem::path path(value.get<std::string>());
  if (path.is_relative()) path = base_directory / path;
  path = path.lexically_normal();
  if (check == PathCheck::existing_file) {
    std::error_code error;
    if (!std::filesystem::is_regular_file(path, error))
      raise_at(key, &value,
               "the path of an existing file (relative paths are relative to the case file); it "
               "resolves to " +
                   in_quotes(path.string()) + ", which is not a file");
  }
  return path;
}

std::filesystem::path JsonObjectReader::required_path(std::string_view key,
                                                      const std::filesystem::path& base_directory,
                                                      PathCheck check,
                                                      std::string_view description) {
  record(key, "path", "-", "required", check == PathCheck::existing_file ? "existing file" : "",
         description);
  const json* value = take(key);
  if (value == nullptr) raise_at(key, nullptr, "a non-empty path string");
  return path_value(key, *value, base_directory, check);
}

std::filesystem::path JsonObjectReader::optional_path(std::string_view key,
                                                      std::string_view default_value,
                                                      const std::filesystem::path& base_directory,
                                                      PathCheck check,
                                                      std::string_view description) {
  record(key, "path", "-", in_quotes(default_value),
         check == PathCheck::existing_file ? "existing file" : "", description);
  const json* value = take(key);
  if (value == nullptr) {
    std::filesystem::path path(std::string{default_value});
    if (path.is_relative()) path = base_directory / path;
    return path.lexically_normal();
  }
  return path_value(key, *value, base_directory, check);
}

std::optional<std::filesystem::path> JsonObjectReader::maybe_path(
    std::string_view key, const std::filesystem::path& base_directory, PathCheck check,
    std::string_view description) {
  record(key, "path", "-", "optional", check == PathCheck::existing_file ? "existing file" : "",
         description);
  const json* value = take(key);
  if (value == nullptr) return std::nullopt;
  return path_value(key, *value, base_directory, check);
}

std::vector<double> JsonObjectReader::numbers_value(std::string_view key, const json& value,
                                                    const ArrayLength& length, const Range& range,
                                                    std::string_view unit) const {
  const std::string expected = "an array of " + length.text() + " numbers" +
                               (range.lower || range.upper ? ", each " + range.text() : "") +
                               unit_suffix(unit);
  if (!value.is_array() || !length.contains(value.size())) raise_at(key, &value, expected);
  std::vector<double> out;
  out.reserve(value.size());
  for (std::size_t i = 0; i < value.size(); ++i) {
    const json& element = value[i];
    if (!element.is_number() || !range.contains(element.get<double>()))
      raise((pointer_ / std::string(key) / i).to_string(), describe_json_value(element),
            expected_number(range, unit));
    out.push_back(element.get<double>());
  }
  return out;
}

std::vector<double> JsonObjectReader::required_numbers(std::string_view key,
                                                       const ArrayLength& length,
                                                       const Range& range, std::string_view unit,
                                                       std::string_view description) {
  record(key, "array of numbers", unit, "required",
         length.text() + (range.lower || range.upper ? ", each " + range.text() : ""), description);
  const json* value = take(key);
  if (value == nullptr) raise_at(key, nullptr, "an array of " + length.text() + " numbers");
  return numbers_value(key, *value, length, range, unit);
}

std::vector<double> JsonObjectReader::optional_numbers(std::string_view key,
                                                       std::vector<double> default_value,
                                                       const ArrayLength& length,
                                                       const Range& range, std::string_view unit,
                                                       std::string_view description) {
  record(key, "array of numbers", unit, number_list(default_value),
         length.text() + (range.lower || range.upper ? ", each " + range.text() : ""), description);
  const json* value = take(key);
  if (value == nullptr) return default_value;
  return numbers_value(key, *value, length, range, unit);
}

std::vector<std::string> JsonObjectReader::required_strings(std::string_view key,
                                                            const ArrayLength& length,
                                                            std::string_view description) {
  record(key, "array of strings", "-", "required", length.text() + ", each non-empty", description);
  const json* value = take(key);
  const std::string expected = "an array of " + length.text() + " non-empty strings";
  if (value == nullptr || !value->is_array() || !length.contains(value->size()))
    raise_at(key, value, expected);
  std::vector<std::string> out;
  for (std::size_t i = 0; i < value->size(); ++i) {
    const json& element = (*value)[i];
    if (!element.is_string() || element.get_ref<const std::string&>().empty())
      raise((pointer_ / std::string(key) / i).to_string(), describe_json_value(element),
            "a non-empty string");
    out.push_back(element.get<std::string>());
  }
  return out;
}

JsonObjectReader JsonObjectReader::child(std::string_view key, const json& value,
                                         bool is_map) const {
  return JsonObjectReader(value, pointer_ / std::string(key), pattern_of(key), *context_, is_map);
}

JsonObjectReader JsonObjectReader::required_object(std::string_view key,
                                                   std::string_view description) {
  record(key, "object", "-", "required", "", description);
  const json* value = take(key);
  if (value == nullptr) raise_at(key, nullptr, "a JSON object {...}");
  return child(key, *value, false);
}

std::optional<JsonObjectReader> JsonObjectReader::optional_object(std::string_view key,
                                                                  std::string_view description) {
  record(key, "object", "-", "optional", "", description);
  const json* value = take(key);
  if (value == nullptr) return std::nullopt;
  return child(key, *value, false);
}

std::vector<JsonObjectReader> JsonObjectReader::objects_value(std::string_view key,
                                                              const json& value,
                                                              const ArrayLength& length) const {
  const std::string expected = "an array of " + length.text() + " objects";
  if (!value.is_array() || !length.contains(value.size())) raise_at(key, &value, expected);
  std::vector<JsonObjectReader> out;
  out.reserve(value.size());
  for (std::size_t i = 0; i < value.size(); ++i)
    out.push_back(JsonObjectReader(value[i], pointer_ / std::string(key) / i,
                                   pattern_of(key) + "/*", *context_, false));
  return out;
}

std::vector<JsonObjectReader> JsonObjectReader::required_objects(std::string_view key,
                                                                 const ArrayLength& length,
                                                                 std::string_view description) {
  record(key, "array of objects", "-", "required", length.text(), description);
  const json* value = take(key);
  if (value == nullptr) raise_at(key, nullptr, "an array of " + length.text() + " objects");
  return objects_value(key, *value, length);
}

std::vector<JsonObjectReader> JsonObjectReader::optional_objects(std::string_view key,
                                                                 const ArrayLength& length,
                                                                 std::string_view description) {
  record(key, "array of objects", "-", "[]", length.text(), description);
  const json* value = take(key);
  if (value == nullptr) return {};
  return objects_value(key, *value, length);
}

JsonObjectReader JsonObjectReader::required_map(std::string_view key, std::size_t min_entries,
                                                std::string_view description) {
  record(key, "object (map)", "-", "required",
         "at least " + std::to_string(min_entries) + (min_entries == 1 ? " entry" : " entries"),
         description);
  const json* value = take(key);
  if (value == nullptr) raise_at(key, nullptr, "a JSON object {...}");
  JsonObjectReader map = child(key, *value, true);
  if (value->size() < min_entries)
    raise_at(key, value,
             "an object with at least " + std::to_string(min_entries) +
                 (min_entries == 1 ? " entry" : " entries"));
  return map;
}

}  // namespace rotorcouple::airloads
