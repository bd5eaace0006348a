#include "rmpbench/core/json_check.h"

#include <atomic>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <utility>
#include <vector>

#include "rmpbench/core/error.h"

namespace rmpbench {

namespace {
const char* typeName(const nlohmann::json& v) { return v.type_name(); }
std::string joinPath(const std::string& base, const std::string& key) {
  return base.empty() ? key : base + "." + key;
}
}  // namespace

void JsonIn::fail(const std::string& what) const {
  throw InputError((path_.empty() ? std::string("<root>") : path_) + ": " + what);
}

void JsonIn::requireObject(std::initializer_list<const char*> allowed) const {
  if (!v_->is_object()) fail(std::string("expected an object, got ") + typeName(*v_));
  for (auto it = v_->begin(); it != v_->end(); ++it) {
    bool ok = false;
    for (const char* a : allowed) ok = ok || it.key() == a;
    if (!ok) {
      std::string list;
      for (const char* a : allowed) list += std::string(list.empty() ? "" : ", ") + a;
      throw InputError(joinPath(path_, it.key()) + ": unknown key (allowed: " + list + ")");
    }
  }
}

bool JsonIn::has(const char* key) const { return v_->is_object() && v_->contains(key); }

JsonIn JsonIn::at(const char* key) const {
  if (!v_->is_object()) fail(std::string("expected an object, got ") + typeName(*v_));
  auto it = v_->find(key);
  if (it == v_->end()) throw InputError(joinPath(path_, key) + ": missing required key");
  return JsonIn(*it, joinPath(path_, key));
}

JsonIn JsonIn::at(size_t index) const {
  if (!v_->is_array()) fail(std::string("expected an array, got ") + typeName(*v_));
  if (index >= v_->size()) fail("index " + std::to_string(index) + " out of range");
  return JsonIn((*v_)[index], path_ + "[" + std::to_string(index) + "]");
}

size_t JsonIn::arraySize() const {
  if (!v_->is_array()) fail(std::string("expected an array, got ") + typeName(*v_));
  return v_->size();
}

double JsonIn::number() const {
  if (!v_->is_number()) fail(std::string("expected a number, got ") + typeName(*v_));
  const double x = v_->get<double>();
  if (!std::isfinite(x)) fail("expected a finite number");
  return x;
}

double JsonIn::positive() const {
  const double x = number();
  if (!(x > 0)) fail("must be > 0, got " + v_->dump());
  return x;
}

double JsonIn::nonNegative() const {
  const double x = number();
  if (!(x >= 0)) fail("must be >= 0, got " + v_->dump());
  return x;
}

long long JsonIn::integer(long long min, long long max) const {
  if (!v_->is_number_integer()) {
    if (v_->is_number_float()) {
      const double d = v_->get<double>();
      if (std::isfinite(d) && d == std::floor(d) && std::fabs(d) < 9e15) {
        const auto i = static_cast<long long>(d);
        if (i < min || i > max)
          fail("must be in [" + std::to_string(min) + ", " + std::to_string(max) + "], got " +
               v_->dump());
        return i;
      }
    }
    fail(std::string("expected an integer, got ") + (v_->is_number() ? v_->dump() : typeName(*v_)));
  }
  long long i = 0;
  if (v_->is_number_unsigned()) {
    const auto u = v_->get<unsigned long long>();
    if (u > static_cast<unsigned long long>(max))
      fail("must be in [" + std::to_string(min) + ", " + std::to_string(max) + "], got " +
           v_->dump());
    i = static_cast<long long>(u);
  } else {
    i = v_->get<long long>();
  }
  if (i < min || i > max)
    fail("must be in [" + std::to_string(min) + ", " + std::to_string(max) + "], got " +
         v_->dump());
  return i;
}

bool JsonIn::boolean() const {
  if (!v_->is_boolean()) fail(std::string("expected true/false, got ") + typeName(*v_));
  return v_->get<bool>();
}

std::string JsonIn::string() const {
  if (!v_->is_string()) fail(std::string("expected a string, got ") + typeName(*v_));
  return v_->get<std::string>();
}

Eigen::Vector3d JsonIn::vec3() const {
  if (!v_->is_array() || v_->size() != 3) fail("expected an array of 3 numbers");
  return Eigen::Vector3d(at(size_t{0}).number(), at(1).number(), at(2).number());
}

namespace {

/// The stop flag of long reads (setJsonReadStop); null: none.
std::atomic<const std::atomic<bool>*> g_read_stop{nullptr};
/// Events between two reads of the stop flag (a few microseconds of parsing).
constexpr size_t kStopCheckEvery = 4096;

/// The parser's SAX handler: builds the document (as nlohmann's own DOM parser does, in time
/// linear in its size) and rejects what nlohmann::json accepts but our formats do not: a key
/// repeated within one object (the library keeps the last) and nesting deeper than
/// kMaxJsonDepth (which bounds every recursive reader and writer downstream). It also knows the
/// JSON path of the value being read, for error messages, and stops the read (ReadStopped) once
/// the flag of setJsonReadStop is set. (nlohmann's callback parser did the checks once: it
/// scans a parent array at every end of an object, quadratic in the number of elements.)
class StrictDom {
 public:
  using json = nlohmann::json;
  StrictDom(json& root, const std::atomic<bool>* stop) : root_(root), stop_(stop) {}

  bool null() { return value(nullptr); }
  bool boolean(bool b) { return value(b); }
  bool number_integer(json::number_integer_t x) { return value(x); }
  bool number_unsigned(json::number_unsigned_t x) { return value(x); }
  bool number_float(json::number_float_t x, const json::string_t& /*text*/) { return value(x); }
  bool string(json::string_t& s) { return value(std::move(s)); }
  bool binary(json::binary_t& b) { return value(std::move(b)); }
  bool start_object(size_t /*elements*/) { return open(false); }
  bool start_array(size_t /*elements*/) { return open(true); }
  bool key(json::string_t& k) {
    tick();
    Frame& f = stack_.back();
    f.key = k;
    f.has_key = true;
    auto& object = f.node->get_ref<json::object_t&>();
    const auto [it, inserted] = object.emplace(std::move(k), json());
    if (!inserted) throw InputError(where() + "duplicate key");
    slot_ = &it->second;
    return true;
  }
  bool end_object() { return close(); }
  bool end_array() { return close(); }
  template <class Exception>
  bool parse_error(size_t /*byte*/, const std::string& /*token*/, const Exception& e) {
    throw e;  // as nlohmann's own parsers do: handled by parseWatched
  }

  /// "PATH: " of the value being read ("" at the root); long paths keep both ends.
  std::string where() const { return pathOf(stack_.size()); }
  /// "PATH: " of the innermost array or object not yet closed ("" for the root or none).
  std::string openWhere() const { return pathOf(stack_.empty() ? 0 : stack_.size() - 1); }
  /// '[' or '{' of the innermost array or object not yet closed; 0 at the top level.
  char innermostOpen() const { return stack_.empty() ? 0 : stack_.back().array ? '[' : '{'; }
  /// Events handled so far (values, keys, starts and ends of arrays and objects).
  size_t events() const { return events_; }

 private:
  struct Frame {
    json* node;
    bool array;
    size_t index;     // arrays: elements so far
    bool has_key;     // objects: a key was read
    std::string key;  // objects: the last key read
  };

  void tick() {
    if (++events_ % kStopCheckEvery == 0 && stop_ != nullptr &&
        stop_->load(std::memory_order_relaxed))
      throw ReadStopped();
  }
  /// Where the next value goes: the root, the end of the open array or the last key's slot.
  json* place(json&& v) {
    if (stack_.empty()) {
      root_ = std::move(v);
      return &root_;
    }
    Frame& f = stack_.back();
    if (f.array) {
      auto& array = f.node->get_ref<json::array_t&>();
      array.push_back(std::move(v));
      return &array.back();
    }
    *slot_ = std::move(v);
    return slot_;
  }
  template <class T>
  bool value(T&& v) {
    tick();
    place(json(std::forward<T>(v)));
    advance();
    return true;
  }
  bool open(bool array) {
    tick();
    if (stack_.size() >= static_cast<size_t>(kMaxJsonDepth))
      throw InputError(where() + "nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    json* node = place(array ? json::array() : json::object());
    stack_.push_back(Frame{node, array, 0, false, {}});
    return true;
  }
  bool close() {
    tick();
    stack_.pop_back();
    advance();
    return true;
  }
  void advance() {
    if (!stack_.empty() && stack_.back().array) ++stack_.back().index;
  }
  /// "PATH: " through the first `frames` levels.
  std::string pathOf(size_t frames) const {
    std::vector<std::string> parts;  // ".key" or "[i]" per level
    for (size_t k = 0; k < frames; ++k) {
      const Frame& f = stack_[k];
      if (f.array) {
        parts.push_back("[" + std::to_string(f.index) + "]");
      } else if (f.has_key) {
        parts.push_back("." + f.key);
      }
    }
    const size_t n = parts.size(), head = 6, tail = 4;
    std::string s;
    for (size_t i = 0; i < n; ++i) {
      if (n > head + tail + 2 && i == head) {
        s += "...(" + std::to_string(n - head - tail) + " levels)...";
        i = n - tail;
        s += parts[i][0] == '.' ? parts[i].substr(1) : parts[i];
        continue;
      }
      s += parts[i];
    }
    if (!s.empty() && s[0] == '.') s.erase(0, 1);
    return s.empty() ? s : s + ": ";
  }

  json& root_;
  const std::atomic<bool>* stop_;
  std::vector<Frame> stack_;
  json* slot_ = nullptr;  // the value of the last key read
  size_t events_ = 0;
};

/// Line and column (1-based) of byte offset `byte` (1-based, as nlohmann reports it).
std::string lineColumn(const std::string& text, size_t byte) {
  size_t line = 1, col = 1;
  for (size_t i = 0; i + 1 < byte && i < text.size(); ++i) {
    if (text[i] == '\n') {
      ++line;
      col = 1;
    } else {
      ++col;
    }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(col);
}

/// The library's message without its "[json.exception.x.y] parse error at ...: " prefix (for
/// the errors that are not syntax errors, which have no wording of our own).
std::string reason(const std::string& what) {
  const auto colon = what.find(": ");
  std::string r = what.rfind("[json.exception", 0) == 0 && colon != std::string::npos
                      ? what.substr(colon + 2)
                      : what;
  for (char& c : r)
    if (c == '\n' || c == '\r') c = ' ';
  return r;
}

bool isWordChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '+' || c == '-' || c == '.' ||
         c == '_';
}

/// The 1-based position of the first byte of `text` that is not part of well-formed UTF-8 (no
/// overlong forms, surrogates or code points beyond U+10FFFF), or 0 where all of it is.
size_t firstInvalidUtf8(const std::string& text) {
  const auto* s = reinterpret_cast<const unsigned char*>(text.data());
  const size_t n = text.size();
  for (size_t i = 0; i < n;) {
    const unsigned char c = s[i];
    size_t len = 0;
    unsigned lo = 0x80, hi = 0xBF;  // the allowed range of the second byte
    if (c < 0x80) {
      ++i;
      continue;
    } else if (c >= 0xC2 && c <= 0xDF) {
      len = 2;
    } else if (c >= 0xE0 && c <= 0xEF) {
      len = 3;
      if (c == 0xE0) lo = 0xA0;
      if (c == 0xED) hi = 0x9F;
    } else if (c >= 0xF0 && c <= 0xF4) {
      len = 4;
      if (c == 0xF0) lo = 0x90;
      if (c == 0xF4) hi = 0x8F;
    } else {
      return i + 1;
    }
    if (i + 1 >= n || s[i + 1] < lo || s[i + 1] > hi) return i + 1;
    for (size_t k = 2; k < len; ++k)
      if (i + k >= n || s[i + k] < 0x80 || s[i + k] > 0xBF) return i + 1;
    i += len;
  }
  return 0;
}

/// What is wrong at 1-based byte `byte` (where the parser stopped), in our words
/// (docs/formats.md, Strictness): the token there, with a hint for the usual mistakes (NaN /
/// Infinity, a trailing comma, single quotes, comments); "" where the text ends before the value
/// is complete (the caller says so).
std::string syntaxProblem(const std::string& text, size_t byte, const std::string& what) {
  // A byte that is no UTF-8 (a Latin-1 file, a binary) at or before where the parser stopped.
  if (const size_t bad = firstInvalidUtf8(text); bad != 0 && bad <= std::max<size_t>(byte, 1) + 3)
    return "invalid UTF-8 at byte " + std::to_string(bad) + " (JSON text is UTF-8)";
  const bool unclosed_string = what.find("missing closing quote") != std::string::npos;
  if (!unclosed_string && what.find("invalid string") != std::string::npos)
    return "a string holds a raw control character or a bad escape";
  size_t at = unclosed_string ? text.size() : byte == 0 ? 0 : byte - 1;
  // A bad literal ("tru}") stops one past its last letter.
  if (what.find("invalid literal") != std::string::npos && at > 0 && at < text.size() &&
      !isWordChar(text[at]) && isWordChar(text[at - 1]))
    --at;
  while (at < text.size() && std::isspace(static_cast<unsigned char>(text[at])) != 0) ++at;
  if (at >= text.size()) return "";
  size_t begin = at, end = at + 1;
  if (isWordChar(text[at])) {
    while (begin > 0 && isWordChar(text[begin - 1])) --begin;
    while (end < text.size() && isWordChar(text[end]) && end - begin < 24) ++end;
  }
  const std::string token = text.substr(begin, end - begin);
  std::string lower;
  for (char c : token) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  std::string hint;
  if (lower.find("nan") != std::string::npos || lower.find("inf") != std::string::npos) {
    hint = " (NaN and Infinity are not JSON numbers: write a finite number)";
  } else if (token == "]" || token == "}") {
    size_t k = begin;
    while (k > 0 && std::isspace(static_cast<unsigned char>(text[k - 1])) != 0) --k;
    if (k > 0 && text[k - 1] == ',') hint = " (a comma before it: JSON allows no trailing comma)";
  } else if (token == "'") {
    hint = " (JSON strings take double quotes)";
  } else if (token == "/" || token == "#") {
    hint = " (JSON has no comments)";
  } else if (token == "\"") {
    hint = " (a missing ',' or ':' before it?)";
  }
  if (token.size() == 1 && !isWordChar(token[0])) return "unexpected '" + token + "'" + hint;
  return "'" + token + "' is not a JSON value" + hint;
}

nlohmann::json parseWatched(const std::string& text, const std::string& source,
                            JsonParseStats* stats) {
  nlohmann::json root;
  StrictDom watch(root, g_read_stop.load());
  try {
    nlohmann::json::sax_parse(text, &watch, nlohmann::json::input_format_t::json,
                              /*strict=*/true, /*ignore_comments=*/false);
    if (stats) stats->events = watch.events();
    return root;
  } catch (const InputError& e) {
    throw InputError(source + ": " + e.what());
  } catch (const nlohmann::json::parse_error& e) {
    const size_t last = text.find_last_not_of(" \t\r\n");
    if (last == std::string::npos) throw InputError(source + ": empty file (no JSON value)");
    const std::string problem = syntaxProblem(text, e.byte, e.what());
    if (problem.empty()) {
      // The text ends early: said at its end (just past its last character), with the path of
      // what is left open (once "planners: " for a file that lost its final '}', a member that
      // was complete).
      const bool in_string =
          std::string(e.what()).find("missing closing quote") != std::string::npos;
      const char open = watch.innermostOpen();
      const std::string unclosed = in_string   ? " (an unclosed string)"
                                   : open != 0 ? std::string(" (an unclosed '") + open + "')"
                                               : "";
      throw InputError(source + ": " + watch.openWhere() + "malformed JSON at " +
                       lineColumn(text, last + 2) + ": unexpected end of file" + unclosed);
    }
    throw InputError(source + ": " + watch.where() + "malformed JSON at " +
                     lineColumn(text, e.byte) + ": " + problem);
  } catch (const nlohmann::json::out_of_range& e) {
    // 406: a number beyond the range of double (e.g. 1e999).
    throw InputError(source + ": " + watch.where() +
                     (e.id == 406 ? "number out of range (beyond +-1.8e308)" : reason(e.what())));
  } catch (const nlohmann::json::exception& e) {
    throw InputError(source + ": " + watch.where() + reason(e.what()));
  }
}

}  // namespace

void setJsonReadStop(const std::atomic<bool>* flag) { g_read_stop.store(flag); }

void pollReadStop() {
  const std::atomic<bool>* stop = g_read_stop.load();
  if (stop != nullptr && stop->load(std::memory_order_relaxed)) throw ReadStopped();
}

nlohmann::json parseJson(const std::string& text, const std::string& source,
                         JsonParseStats* stats) {
  return parseWatched(text, source, stats);
}

bool tryParseJson(const std::string& text, nlohmann::json& out, std::string* why) {
  try {
    out = parseWatched(text, "JSON", nullptr);
    return true;
  } catch (const InputError& e) {
    if (why) *why = e.what();
    return false;
  }
}

std::string readJsonText(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status st = fs::status(path, ec);
  if (ec || !fs::exists(st)) throw InputError(path + ": cannot open file (no such file)");
  if (fs::is_directory(st)) throw InputError(path + ": is a directory, not a JSON file");
  // Not a FIFO, device or socket: /dev/zero or a pipe would never end.
  if (!fs::is_regular_file(st)) throw InputError(path + ": not a regular file");
  const auto size = fs::file_size(path, ec);
  if (!ec && size > kMaxJsonFileBytes)
    throw InputError(path + ": too large for a JSON input (" + std::to_string(size) +
                     " bytes; the limit is " + std::to_string(kMaxJsonFileBytes) + ")");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open file");
  // In pieces of 4 MiB, so that a stop ends the read of a large file too (a file of one piece is
  // read whole: the small files read after a stop, to finish cleanly, are not cut short).
  std::string text;
  if (!ec) text.reserve(static_cast<size_t>(size));
  std::vector<char> piece(size_t{1} << 22);
  while (in.read(piece.data(), static_cast<std::streamsize>(piece.size())) || in.gcount() > 0) {
    if (!text.empty()) pollReadStop();
    text.append(piece.data(), static_cast<size_t>(in.gcount()));
  }
  if (in.bad()) throw InputError(path + ": cannot read file");
  return text;
}

nlohmann::json readJsonFile(const std::string& path) { return parseJson(readJsonText(path), path); }

}  // namespace rmpbench
