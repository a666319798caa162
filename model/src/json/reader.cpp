// The strict JSON configuration reader (fxr/json/reader.hpp, library fxr_json), shared by the
// scene loader and the timing configuration.
#include "fxr/json/reader.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <limits>

#include "fxr/common/input_file.hpp"
#include "fxr/common/precision.hpp"

namespace fxr::jsonr {

bool under(const std::string& path, const std::string& root) {
  if (path.size() < root.size() || path.compare(0, root.size(), root) != 0) return false;
  return path.size() == root.size() || path[root.size()] == '.' || path[root.size()] == '[';
}

std::string fmt_num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

Ctx::Ctx(std::string source, KeyLines lines, std::vector<Override> overrides, std::string option,
         std::filesystem::path base_dir)
    : source_(std::move(source)),
      lines_(std::move(lines)),
      overrides_(std::move(overrides)),
      option_(std::move(option)),
      base_dir_(std::move(base_dir)) {}

std::string Ctx::where(const std::string& path) const {
  for (auto it = overrides_.rbegin(); it != overrides_.rend(); ++it)
    if (under(path, it->path)) return source_ + ", " + option_ + " " + printable(it->text, 200);
  // An override below the key: for a key the file does not have (`--set nosuch.key=1` makes
  // `nosuch`) it is the place, not the line of the nearest ancestor in the file; for one the file
  // has (`framebuffer` with `--set framebuffer.width=...`) it is named beside the line.
  std::string below;
  for (auto it = overrides_.rbegin(); it != overrides_.rend() && below.empty(); ++it)
    if (under(it->path, path)) below = option_ + " " + printable(it->text, 200);
  if (!below.empty() && !lines_.contains(path)) return source_ + ", " + below;
  const int line = lines_.line_of(path);
  std::string w = line > 0 ? source_ + ", line " + std::to_string(line) : source_;
  return below.empty() ? w : w + ", " + below;
}

void Ctx::fail(const std::string& path, const std::string& msg) const {
  // Keys and string values of the input are in the message: keep it one line whatever they hold.
  throw ConfigError(printable(path, 512), printable(msg + " (" + where(path) + ")", 4096));
}

std::string show(const json& j) {
  // A string an override made from a non-JSON value may hold any bytes: replace what is not
  // UTF-8 (dump() would throw) and escape the control characters (dump() does).
  std::string d = j.dump(-1, ' ', false, json::error_handler_t::replace);
  if (d.size() > 48) d = d.substr(0, 45) + "...";
  return d + " (" + j.type_name() + ")";
}

Obj::Obj(const Ctx& c, const json& j, std::string path) : c_(c), j_(j), path_(std::move(path)) {
  if (!j.is_object()) c.fail(path_, "expected an object, got " + show(j));
}

const json* Obj::opt(const std::string& key) {
  known_.push_back(key);
  const auto it = j_.find(key);
  return it == j_.end() ? nullptr : &*it;
}

const json& Obj::req(const std::string& key) {
  const json* p = opt(key);
  if (!p) c_.fail(at(key), "required key '" + key + "' is missing");
  return *p;
}

void Obj::finish(const std::string& what) const {
  std::string known;
  for (const auto& k : known_)
    known += (known.empty() ? "" : ", ") + k;
  for (const auto& [k, v] : j_.items()) {
    if (std::find(known_.begin(), known_.end(), k) == known_.end())
      c_.fail(at(k), "unknown key '" + printable(k) + "'; the keys of " + what + " are: " + known);
  }
}

double number(const Ctx& c, const json& j, const std::string& path) {
  if (!j.is_number()) c.fail(path, "expected a number, got " + show(j));
  const double v = j.get<double>();
  if (!std::isfinite(v)) c.fail(path, "expected a finite number, got " + show(j));
  return v;
}

double number_in(const Ctx& c, const json& j, const std::string& path, double lo, double hi,
                 bool lo_open, bool hi_open) {
  const double v = number(c, j, path);
  if ((lo_open ? v <= lo : v < lo) || (hi_open ? v >= hi : v > hi)) {
    c.fail(path, "value " + fmt_num(v) + " is out of range " + (lo_open ? "(" : "[") + fmt_num(lo) +
                     ", " + fmt_num(hi) + (hi_open ? ")" : "]"));
  }
  return v;
}

int integer(const Ctx& c, const json& j, const std::string& path, long long lo, long long hi,
            const std::string& why) {
  if (!j.is_number_integer()) c.fail(path, "expected an integer, got " + show(j));
  const bool big = j.is_number_unsigned() &&
                   j.get<std::uint64_t>() > std::uint64_t(std::numeric_limits<long long>::max());
  const long long v = big ? std::numeric_limits<long long>::max() : j.get<long long>();
  if (big || v < lo || v > hi) {
    c.fail(path, "value " + j.dump() + " is out of range [" + std::to_string(lo) + ", " +
                     std::to_string(hi) + "]" + why);
  }
  return int(v);
}

bool boolean(const Ctx& c, const json& j, const std::string& path) {
  if (!j.is_boolean()) c.fail(path, "expected true or false, got " + show(j));
  return j.get<bool>();
}

std::string string(const Ctx& c, const json& j, const std::string& path) {
  if (!j.is_string()) c.fail(path, "expected a string, got " + show(j));
  return j.get<std::string>();
}

json parse_json(const std::string& text, const std::string& source) {
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    // e.byte counts the characters read; the offending one is the last of them.
    const std::size_t end = std::min<std::size_t>(e.byte > 0 ? e.byte - 1 : 0, text.size());
    int line = 1;
    std::size_t line_start = 0;
    for (std::size_t i = 0; i < end; ++i) {
      if (text[i] == '\n') {
        ++line;
        line_start = i + 1;
      }
    }
    std::string msg = e.what();  // "[json.exception.parse_error.101] parse error at ...: detail"
    if (const auto colon = msg.find(": "); colon != std::string::npos) msg = msg.substr(colon + 2);
    throw ConfigError("", source + ", line " + std::to_string(line) + ", column " +
                              std::to_string(end - line_start + 1) + ": JSON " + msg);
  } catch (const json::exception& e) {
    // E.g. "number overflow parsing '1e999'": no position, so find the quoted token.
    std::string msg = e.what();
    if (const auto sp = msg.find("] "); sp != std::string::npos) msg = msg.substr(sp + 2);
    std::string where = source;
    const auto q0 = msg.find('\''), q1 = msg.rfind('\'');
    if (q0 != std::string::npos && q1 > q0 + 1) {
      if (const auto at = text.find(msg.substr(q0 + 1, q1 - q0 - 1)); at != std::string::npos)
        where += ", line " + std::to_string(1 + std::count(text.begin(), text.begin() + at, '\n'));
    }
    throw ConfigError("", where + ": JSON " + msg);
  }
}

void throw_json_error(const std::string& source, const json::exception& e) {
  std::string msg = e.what();
  if (const auto sp = msg.find("] "); sp != std::string::npos) msg = msg.substr(sp + 2);
  throw ConfigError("", source + ": " + printable(msg, 400));
}

namespace {

// The deepest nesting of [ and { in a JSON text, outside its strings.
std::size_t nesting_depth(const std::string& text) {
  std::size_t depth = 0, deepest = 0;
  bool in_string = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char ch = text[i];
    if (in_string) {
      if (ch == '\\')
        ++i;
      else if (ch == '"')
        in_string = false;
    } else if (ch == '"') {
      in_string = true;
    } else if (ch == '[' || ch == '{') {
      deepest = std::max(deepest, ++depth);
    } else if ((ch == ']' || ch == '}') && depth > 0) {
      --depth;
    }
  }
  return deepest;
}

}  // namespace

json parse_override_value(const std::string& text, const std::string& key,
                          const std::string& where) {
  if (nesting_depth(text) > kMaxOverrideDepth) {
    throw ConfigError(printable(key, 512), printable(where, 200) +
                                               ": the value nests deeper than " +
                                               std::to_string(kMaxOverrideDepth) + " levels");
  }
  try {
    return json::parse(text);
  } catch (const json::parse_error&) {
    return text;  // not JSON: the text itself, a string
  } catch (const json::exception& e) {
    // E.g. "number overflow parsing '1e999'" (out_of_range.406): JSON, but no value the
    // configuration could hold.
    std::string msg = e.what();
    if (const auto sp = msg.find("] "); sp != std::string::npos) msg = msg.substr(sp + 2);
    throw ConfigError(printable(key, 512), printable(where, 200) + ": " + printable(msg, 200) +
                                               " (beyond the range of a double)");
  }
}

void apply_override(json& root, const std::string& spec, const std::string& option,
                    const std::string& example, std::vector<Override>& applied) {
  const auto eq = spec.find('=');
  const std::string where = option + " " + printable(spec, 200);
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("", where + ": expected KEY=VALUE (e.g. " + example + ")");
  const std::string key = spec.substr(0, eq), text = spec.substr(eq + 1);
  // Tokenize: names separated by '.', each followed by any number of [index].
  struct Step {
    bool is_index;
    std::string name;  // the key, or the index's digits as given
    std::size_t index;
  };
  std::vector<Step> steps;
  std::size_t i = 0;
  auto bad = [&](const std::string& why) -> void {
    throw ConfigError("", where + ": malformed key '" + printable(key) + "': " + why);
  };
  while (i < key.size()) {
    std::size_t j = i;
    while (j < key.size() && (std::isalnum(static_cast<unsigned char>(key[j])) || key[j] == '_'))
      ++j;
    if (j == i) bad("expected a key name at position " + std::to_string(i + 1));
    steps.push_back({false, key.substr(i, j - i), 0});
    i = j;
    while (i < key.size() && key[i] == '[') {
      std::size_t k = i + 1;
      while (k < key.size() && std::isdigit(static_cast<unsigned char>(key[k])))
        ++k;
      if (k == i + 1 || k >= key.size() || key[k] != ']') bad("expected [index]");
      // Digits only; an index past what size_t holds saturates (no array is that long).
      std::size_t index = 0;
      for (std::size_t d = i + 1; d < k; ++d) {
        const std::size_t digit = std::size_t(key[d] - '0');
        index = index > (std::numeric_limits<std::size_t>::max() - digit) / 10
                    ? std::numeric_limits<std::size_t>::max()
                    : index * 10 + digit;
      }
      steps.push_back({true, key.substr(i + 1, k - i - 1), index});
      i = k + 1;
    }
    if (i < key.size()) {
      if (key[i] != '.' || i + 1 == key.size()) bad("expected '.' or '[' after a key name");
      ++i;
    }
  }
  const json value = parse_override_value(text, key, where);
  json* node = &root;
  std::string path;
  for (std::size_t s = 0; s < steps.size(); ++s) {
    const Step& st = steps[s];
    const bool last = s + 1 == steps.size();
    if (st.is_index) {
      if (node->is_null()) {
        throw ConfigError(
            path, where + ": '" + path + "' is not in the file; set it whole (" + path + "=[...])");
      }
      if (!node->is_array())
        throw ConfigError(path,
                          where + ": '" + path + "' is " + node->type_name() + ", not an array");
      if (st.index >= node->size()) {
        throw ConfigError(path, where + ": index " + st.name + " is out of range ('" + path +
                                    "' has " + std::to_string(node->size()) + " elements)");
      }
      path = index_path(path, st.index);
      node = &(*node)[st.index];
    } else {
      if (node->is_null()) *node = json::object();  // a block the file leaves out
      if (!node->is_object()) {
        throw ConfigError(path,
                          where + ": '" + path + "' is " + node->type_name() + ", not an object");
      }
      path = child_path(path, st.name);
      node = &(*node)[st.name];
    }
    if (last) *node = value;
  }
  applied.push_back({path, spec});
}
}  // namespace fxr::jsonr
