// The strict JSON configuration reader shared by the scene loader and the timing configuration:
// a source map that places each message (the file and line of a key, or the command-line
// override a value came from), objects whose unknown keys are refused, typed readers with
// ranges, the JSON parse with the position of a syntax error, and KEY=VALUE overrides. The
// namespace is fxr::jsonr, not fxr::json, so that `json` stays the nlohmann type where the
// reader is used.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "fxr/common/input_file.hpp"
#include "fxr/json/key_lines.hpp"

namespace fxr::jsonr {

using nlohmann::json;

// One command-line override: the normalized key path it replaced and KEY=VALUE as given.
struct Override {
  std::string path;
  std::string text;
};

// Is `path` the key path `root` or below it ("a.b[2]" is under "a.b" and "a")?
bool under(const std::string& path, const std::string& root);

// A value for a message: its JSON (cut at 48 characters) and its type.
std::string show(const json& j);
// %.10g.
std::string fmt_num(double v);

// Where the values of one configuration came from, to place its messages.
class Ctx {
 public:
  // `option` names the command-line switch of the overrides ("--set", "--timing-set").
  Ctx(std::string source, KeyLines lines, std::vector<Override> overrides, std::string option,
      std::filesystem::path base_dir = {});
  const std::string& source() const { return source_; }
  const std::filesystem::path& base_dir() const { return base_dir_; }
  // "FILE, line N", or "FILE, --set KEY=VALUE" for a value an override set.
  std::string where(const std::string& path) const;
  [[noreturn]] void fail(const std::string& path, const std::string& msg) const;

 private:
  std::string source_;
  KeyLines lines_;
  std::vector<Override> overrides_;
  std::string option_;
  std::filesystem::path base_dir_;
};

// One JSON object whose keys are read by name; finish() refuses the keys nobody asked for.
class Obj {
 public:
  Obj(const Ctx& c, const json& j, std::string path);
  const json* opt(const std::string& key);
  const json& req(const std::string& key);
  std::string at(const std::string& key) const { return child_path(path_, key); }
  const std::string& path() const { return path_; }
  const Ctx& ctx() const { return c_; }
  // `what` names the object for the message ("the camera", "a sphere object").
  void finish(const std::string& what) const;

 private:
  const Ctx& c_;
  const json& j_;
  std::string path_;
  std::vector<std::string> known_;
};

double number(const Ctx& c, const json& j, const std::string& path);
// A number in the interval from lo to hi; open ends exclude the bound.
double number_in(const Ctx& c, const json& j, const std::string& path, double lo, double hi,
                 bool lo_open = false, bool hi_open = false);
int integer(const Ctx& c, const json& j, const std::string& path, long long lo, long long hi,
            const std::string& why = "");
bool boolean(const Ctx& c, const json& j, const std::string& path);
std::string string(const Ctx& c, const json& j, const std::string& path);

// nlohmann's parse, with a syntax error placed at "SOURCE, line L, column C".
json parse_json(const std::string& text, const std::string& source);

// The VALUE of KEY=VALUE: JSON, or the text as a string when it is not JSON. ConfigError (naming
// `key` and `where`, the override as given) for JSON no configuration can hold: a number beyond
// the double range ("1e999"), nesting deeper than kMaxOverrideDepth.
inline constexpr std::size_t kMaxOverrideDepth = 256;
json parse_override_value(const std::string& text, const std::string& key,
                          const std::string& where);

// guard_input (fxr/common/input_file.hpp) for the reading of a JSON input: nlohmann's own
// exceptions, too, become a ConfigError naming `source` ("[json.exception...]" left out).
[[noreturn]] void throw_json_error(const std::string& source, const json::exception& e);

template <class F>
auto guard_json_input(const std::string& source, F&& load) -> decltype(load()) {
  return guard_input(source, [&]() -> decltype(load()) {
    try {
      return load();
    } catch (const json::exception& e) {
      throw_json_error(source, e);
    }
  });
}

// KEY=VALUE: KEY a dotted path with optional [i] indices; VALUE JSON, or a string if it is not.
// Blocks the text leaves out are created; indices must exist. `option` and `example` are for
// the messages ("--set", "precision.subpixel_bits=4").
void apply_override(json& root, const std::string& spec, const std::string& option,
                    const std::string& example, std::vector<Override>& applied);

}  // namespace fxr::jsonr
