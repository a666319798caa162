// The golden vector file format (fxr/vectors/format.hpp, vectors/README.md): field layouts, one
// wide hex word per line packed MSB-first, the JSON sidecar, and the precision block through the
// scene loader's own parser.
#include "fxr/vectors/format.hpp"

#include <filesystem>
#include <limits>
#include <sstream>

#include "fxr/common/input_file.hpp"
#include "fxr/common/version.hpp"
#include "fxr/io/output_set.hpp"
#include "fxr/json/reader.hpp"
#include "fxr/pipeline/stats_json.hpp"
#include "fxr/scene/scene.hpp"

namespace fxr::vectors {

using fxp::i128;
using fxp::u128;
using nlohmann::json;
using nlohmann::ordered_json;

namespace {

const char* dir_name(Dir d) {
  return d == Dir::In ? "in" : "out";
}

u128 low_mask(int width) {
  return width >= 128 ? ~u128(0) : (u128(1) << width) - 1;
}

int hex_value(char ch) {
  if (ch >= '0' && ch <= '9') return ch - '0';
  if (ch >= 'a' && ch <= 'f') return ch - 'a' + 10;
  if (ch >= 'A' && ch <= 'F') return ch - 'A' + 10;
  return -1;
}

// Bit `i` of a little-endian nibble array (nibble 0 is the last hex digit).
struct Nibbles {
  std::vector<std::uint8_t> n;
  explicit Nibbles(int digits) : n(std::size_t(digits), 0) {}
  void put(int lsb, int width, u128 bits) {
    for (int i = 0; i < width; ++i)
      if ((bits >> i) & 1) n[std::size_t((lsb + i) / 4)] |= std::uint8_t(1u << ((lsb + i) % 4));
  }
  u128 get(int lsb, int width) const {
    u128 v = 0;
    for (int i = 0; i < width; ++i)
      if ((n[std::size_t((lsb + i) / 4)] >> ((lsb + i) % 4)) & 1) v |= u128(1) << i;
    return v;
  }
};

std::string field_error(const Layout& l, std::size_t i, const std::string& what) {
  return l.unit() + " field '" + l.fields()[i].name + "' (" +
         (l.fields()[i].is_signed ? "s" : "u") + std::to_string(l.fields()[i].width) + "): " + what;
}

// The precision block through the scene loader (a scene of no objects around it).
PrecisionConfig precision_from_scene_text(const json& j, const std::string& source);

}  // namespace

Layout::Layout(std::string unit, std::vector<Field> fields)
    : unit_(std::move(unit)), fields_(std::move(fields)) {
  if (fields_.empty()) throw std::invalid_argument("layout of '" + unit_ + "' has no fields");
  for (std::size_t i = 0; i < fields_.size(); ++i) {
    const Field& f = fields_[i];
    if (f.width < 1 || f.width > kMaxFieldBits)
      throw std::invalid_argument("field '" + f.name + "' of '" + unit_ + "' has width " +
                                  std::to_string(f.width) + " (must be 1.." +
                                  std::to_string(kMaxFieldBits) + ")");
    if (f.name.empty()) throw std::invalid_argument("field " + std::to_string(i) + " has no name");
    for (std::size_t j = 0; j < i; ++j)
      if (fields_[j].name == f.name)
        throw std::invalid_argument("field '" + f.name + "' appears twice in '" + unit_ + "'");
    word_bits_ += f.width;
  }
  lsb_.resize(fields_.size());
  int at = word_bits_;
  for (std::size_t i = 0; i < fields_.size(); ++i) {
    at -= fields_[i].width;
    lsb_[i] = at;
  }
}

std::size_t Layout::index(std::string_view name) const {
  for (std::size_t i = 0; i < fields_.size(); ++i)
    if (fields_[i].name == name) return i;
  throw std::out_of_range("unit '" + unit_ + "' has no field '" + std::string(name) + "'");
}

bool Layout::has(std::string_view name) const {
  for (const Field& f : fields_)
    if (f.name == name) return true;
  return false;
}

bool Layout::operator==(const Layout& o) const {
  if (unit_ != o.unit_ || fields_.size() != o.fields_.size()) return false;
  for (std::size_t i = 0; i < fields_.size(); ++i) {
    const Field &a = fields_[i], &b = o.fields_[i];
    if (a.name != b.name || a.width != b.width || a.is_signed != b.is_signed || a.dir != b.dir)
      return false;
  }
  return true;
}

ordered_json Layout::to_json() const {
  ordered_json a = ordered_json::array();
  for (std::size_t i = 0; i < fields_.size(); ++i) {
    const Field& f = fields_[i];
    a.push_back({{"name", f.name},
                 {"width", f.width},
                 {"signed", f.is_signed},
                 {"dir", dir_name(f.dir)},
                 {"msb", msb(i)},
                 {"lsb", lsb(i)}});
  }
  return a;
}

Layout Layout::from_json(const std::string& unit, const json& fields) {
  if (!fields.is_array()) throw std::invalid_argument("fields: expected an array");
  std::vector<Field> out;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const json& e = fields[i];
    const std::string at = "fields[" + std::to_string(i) + "]";
    if (!e.is_object()) throw std::invalid_argument(at + ": expected an object");
    for (const char* k : {"name", "width", "signed", "dir"})
      if (!e.contains(k)) throw std::invalid_argument(at + ": missing '" + k + "'");
    if (!e["name"].is_string()) throw std::invalid_argument(at + ".name: expected a string");
    if (!e["width"].is_number_integer())
      throw std::invalid_argument(at + ".width: expected an integer");
    if (!e["signed"].is_boolean()) throw std::invalid_argument(at + ".signed: expected a boolean");
    const std::string d = e["dir"].is_string() ? e["dir"].get<std::string>() : "";
    if (d != "in" && d != "out")
      throw std::invalid_argument(at + ".dir: expected \"in\" or \"out\"");
    const long long w = e["width"].get<long long>();
    if (w < 1 || w > kMaxFieldBits)
      throw std::invalid_argument(at + ".width: " + std::to_string(w) + " is out of range [1, " +
                                  std::to_string(kMaxFieldBits) + "]");
    out.push_back(Field{e["name"].get<std::string>(), int(w), e["signed"].get<bool>(),
                        d == "in" ? Dir::In : Dir::Out});
  }
  Layout l(unit, std::move(out));
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const json& e = fields[i];
    if (e.contains("lsb") &&
        !(e["lsb"].is_number_integer() && e["lsb"].get<long long>() == l.lsb(i)))
      throw std::invalid_argument("fields[" + std::to_string(i) + "].lsb: expected " +
                                  std::to_string(l.lsb(i)) + " (fields are packed MSB-first)");
    if (e.contains("msb") &&
        !(e["msb"].is_number_integer() && e["msb"].get<long long>() == l.msb(i)))
      throw std::invalid_argument("fields[" + std::to_string(i) + "].msb: expected " +
                                  std::to_string(l.msb(i)));
  }
  return l;
}

u128 to_bits(const Field& f, Value v) {
  return static_cast<u128>(v) & low_mask(f.width);
}

Value from_bits(const Field& f, u128 bits) {
  bits &= low_mask(f.width);
  if (f.is_signed && ((bits >> (f.width - 1)) & 1)) bits |= ~low_mask(f.width);
  return static_cast<i128>(bits);
}

std::string pack(const Layout& l, const Values& v) {
  if (v.size() != l.size())
    throw std::invalid_argument(l.unit() + ": " + std::to_string(v.size()) + " values for " +
                                std::to_string(l.size()) + " fields");
  Nibbles n(l.hex_digits());
  for (std::size_t i = 0; i < l.size(); ++i) {
    const Field& f = l.fields()[i];
    if (!fxp::fits(v[i], f.width, f.is_signed))
      throw std::invalid_argument(
          field_error(l, i, "value " + fxp::to_string(v[i]) + " does not fit"));
    n.put(l.lsb(i), f.width, to_bits(f, v[i]));
  }
  static constexpr char kDigits[] = "0123456789abcdef";
  std::string s(n.n.size(), '0');
  for (std::size_t i = 0; i < n.n.size(); ++i)
    s[n.n.size() - 1 - i] = kDigits[n.n[i]];
  return s;
}

Values unpack(const Layout& l, std::string_view line) {
  const int digits = l.hex_digits();
  if (int(line.size()) != digits)
    throw std::invalid_argument("expected " + std::to_string(digits) + " hex digits, got " +
                                std::to_string(line.size()));
  Nibbles n(digits);
  for (int i = 0; i < digits; ++i) {
    const int h = hex_value(line[std::size_t(i)]);
    if (h < 0)
      throw std::invalid_argument("column " + std::to_string(i + 1) + ": '" +
                                  std::string(1, line[std::size_t(i)]) + "' is not a hex digit");
    n.n[std::size_t(digits - 1 - i)] = std::uint8_t(h);
  }
  for (int b = l.word_bits(); b < l.padded_bits(); ++b)
    if (n.get(b, 1))
      throw std::invalid_argument("padding bit " + std::to_string(b) + " above the " +
                                  std::to_string(l.word_bits()) + "-bit word is set");
  Values v(l.size());
  for (std::size_t i = 0; i < l.size(); ++i)
    v[i] = from_bits(l.fields()[i], n.get(l.lsb(i), l.fields()[i].width));
  return v;
}

VectorFileError::VectorFileError(const std::string& file, int line, const std::string& msg)
    : std::runtime_error(file + (line > 0 ? ", line " + std::to_string(line) : std::string()) +
                         ": " + msg),
      file_(file),
      line_(line) {}

std::string sidecar_path(const std::string& hex_path) {
  return hex_path + ".json";
}

ordered_json make_sidecar(const Layout& l, const ordered_json& extra, std::size_t count) {
  ordered_json j;
  j["format"] = kFormatName;
  j["format_version"] = kFormatVersion;
  j["unit"] = l.unit();
  j["count"] = count;
  j["word_bits"] = l.word_bits();
  j["hex_digits"] = l.hex_digits();
  j["padded_bits"] = l.padded_bits();
  j["fields"] = l.to_json();
  for (auto it = extra.begin(); it != extra.end(); ++it)
    j[it.key()] = it.value();
  return j;
}

std::string hex_text(const Layout& l, const std::vector<Values>& vectors) {
  std::string s;
  s.reserve(vectors.size() * std::size_t(l.hex_digits() + 1));
  for (const Values& v : vectors) {
    s += pack(l, v);
    s += '\n';
  }
  return s;
}

void write_vector_file(OutputSet& out, const std::string& hex_path, const Layout& l,
                       const ordered_json& extra, const std::vector<Values>& vectors) {
  // Everything is formatted before either file is touched, so a bad value writes nothing.
  const std::string hex = hex_text(l, vectors);
  const std::string side = make_sidecar(l, extra, vectors.size()).dump(2) + "\n";
  out.stage(hex_path, [&](std::ostream& os) { os << hex; });
  out.stage(sidecar_path(hex_path), [&](std::ostream& os) { os << side; });
}

void write_vector_file(const std::string& hex_path, const Layout& l, const ordered_json& extra,
                       const std::vector<Values>& vectors) {
  OutputSet out;
  write_vector_file(out, hex_path, l, extra, vectors);
  out.commit();
}

namespace {

// The scene loader's message without its key prefix and its "(SOURCE, line N)" suffix, which
// point into the synthetic scene text rather than anything the user wrote.
std::string bare_message(const ConfigError& e, const std::string& source) {
  std::string m = e.what();
  const std::string prefix = e.path() + ": ";
  while (!e.path().empty() && m.compare(0, prefix.size(), prefix) == 0)
    m.erase(0, prefix.size());
  const auto at = m.rfind(" (" + source);
  if (at != std::string::npos && m.back() == ')') m.erase(at);
  return m;
}

PrecisionConfig precision_from_scene_text(const json& j, const std::string& source) {
  // A scene of no objects around the block (a 2x2 framebuffer fits every max_viewport_bits).
  const json root = {
      {"precision", j}, {"framebuffer", {{"width", 2}, {"height", 2}}}, {"objects", json::array()}};
  return parse_scene(root.dump(2), source).precision;
}

}  // namespace

PrecisionConfig precision_from_json(const json& j, const std::string& source) {
  if (!j.is_object()) throw ConfigError("precision", source + ": expected an object");
  try {
    return precision_from_scene_text(j, source);
  } catch (const ConfigError& e) {
    throw ConfigError(e.path(), source + ": " + bare_message(e, source));
  }
}

PrecisionConfig precision_from_sets(const std::vector<std::string>& sets) {
  json p = precision_to_json(PrecisionConfig{});
  for (const std::string& spec : sets) {
    const auto eq = spec.find('=');
    const std::string where = "--set " + printable(spec, 200);
    static const std::string kPrefix = "precision.";
    if (eq == std::string::npos || spec.compare(0, kPrefix.size(), kPrefix) != 0 ||
        eq <= kPrefix.size())
      throw ConfigError("", where +
                                ": expected precision.KEY=VALUE (e.g. "
                                "precision.subpixel_bits=4)");
    std::string key = spec.substr(kPrefix.size(), eq - kPrefix.size());
    const std::string text = spec.substr(eq + 1);
    // JSON, or a bare word taken as a string (e.g. depth_format=d16); "1e999" is refused.
    const json value = jsonr::parse_override_value(text, "precision." + key, where);
    // KEY or KEY[i] (one element of an array such as tile_levels).
    const auto br = key.find('[');
    if (br == std::string::npos) {
      if (!p.contains(key))
        throw ConfigError("precision." + key,
                          where + ": unknown precision key '" + printable(key) + "'");
      p[key] = value;
    } else {
      const std::string name = key.substr(0, br);
      // [digits]: an index too long for size_t saturates (no array is that long).
      std::size_t idx = 0;
      const std::string digits = key.substr(br + 1, key.size() - br - 2);
      if (key.back() != ']' || digits.empty() ||
          digits.find_first_not_of("0123456789") != std::string::npos)
        throw ConfigError("precision." + key, where + ": malformed index in '" + key + "'");
      for (const char d : digits)
        idx = idx > (std::numeric_limits<std::size_t>::max() - std::size_t(d - '0')) / 10
                  ? std::numeric_limits<std::size_t>::max()
                  : idx * 10 + std::size_t(d - '0');
      if (!p.contains(name) || !p[name].is_array())
        throw ConfigError("precision." + name, where + ": '" + name + "' is not an array key");
      if (idx >= p[name].size())
        throw ConfigError("precision." + key, where + ": index out of range ('" + name + "' has " +
                                                  std::to_string(p[name].size()) + " elements)");
      p[name][idx] = value;
    }
  }
  try {
    return precision_from_scene_text(p, "--set");
  } catch (const ConfigError& e) {
    std::string joined;
    for (const std::string& s : sets)
      joined += (joined.empty() ? "" : " ") + s;
    throw ConfigError(e.path(), "--set " + joined + ": " + bare_message(e, "--set"));
  }
}

namespace {

VectorFile read_vector_file_guarded(const std::string& hex_path);

}  // namespace

VectorFile read_vector_file(const std::string& hex_path) {
  // What a library throws on a hostile file is bad input too: nlohmann's exceptions name the
  // sidecar (the JSON), the others (std::bad_alloc, ...) the file.
  const std::string side = sidecar_path(hex_path);
  return guard_input(hex_path, [&] {
    try {
      return read_vector_file_guarded(hex_path);
    } catch (const json::exception& e) {
      std::string msg = e.what();
      if (const auto sp = msg.find("] "); sp != std::string::npos) msg = msg.substr(sp + 2);
      throw VectorFileError(side, 0, printable(msg, 200));
    }
  });
}

namespace {

VectorFile read_vector_file_guarded(const std::string& hex_path) {
  VectorFile f;
  f.path = hex_path;
  const std::string side = sidecar_path(hex_path);
  {
    std::error_code ec;
    if (!std::filesystem::exists(side, ec))
      throw VectorFileError(side, 0, "cannot read the sidecar (expected beside the .hex)");
    const std::string text = read_input_file(side, kVectorSidecar);
    if (const std::size_t line = nul_line(text))
      throw VectorFileError(side, int(line), "a NUL byte; the sidecar is JSON text");
    try {
      f.sidecar = ordered_json::parse(text);
    } catch (const json::exception& e) {  // a syntax error, or a number beyond double (1e999)
      throw VectorFileError(side, 0, std::string("not valid JSON: ") + e.what());
    }
  }
  const ordered_json& s = f.sidecar;
  auto need = [&](const char* key) -> const ordered_json& {
    if (!s.is_object() || !s.contains(key))
      throw VectorFileError(side, 0, std::string("missing '") + key + "'");
    return s[key];
  };
  if (need("format") != kFormatName)
    throw VectorFileError(side, 0, std::string("format: expected \"") + kFormatName + "\"");
  if (need("format_version") != kFormatVersion)
    throw VectorFileError(side, 0, "format_version: expected " + std::to_string(kFormatVersion));
  if (!need("unit").is_string()) throw VectorFileError(side, 0, "unit: expected a string");
  f.unit = s["unit"].get<std::string>();
  try {
    f.layout = Layout::from_json(f.unit, need("fields"));
  } catch (const std::invalid_argument& e) {
    throw VectorFileError(side, 0, e.what());
  }
  for (const char* k : {"word_bits", "hex_digits", "padded_bits"}) {
    const int expect = std::string(k) == "word_bits"    ? f.layout.word_bits()
                       : std::string(k) == "hex_digits" ? f.layout.hex_digits()
                                                        : f.layout.padded_bits();
    if (!need(k).is_number_integer() || need(k).get<long long>() != expect)
      throw VectorFileError(
          side, 0,
          std::string(k) + ": expected " + std::to_string(expect) + " for the listed fields");
  }
  if (!need("count").is_number_unsigned())
    throw VectorFileError(side, 0, "count: expected a non-negative integer");
  const std::uint64_t count = s["count"].get<std::uint64_t>();
  if (count > kMaxVectorCount)
    throw VectorFileError(side, 0,
                          "count: " + std::to_string(count) + " is more than the limit of " +
                              std::to_string(kMaxVectorCount) + " vectors a file");
  try {
    if (!need("precision").is_object()) throw ConfigError("precision", "expected an object");
    f.precision = precision_from_scene_text(s["precision"], side);
  } catch (const ConfigError& e) {
    throw VectorFileError(side, 0, e.path() + ": " + bare_message(e, side));
  }
  if (s.contains("generator") && s["generator"].contains("seed") &&
      s["generator"]["seed"].is_number_unsigned())
    f.seed = s["generator"]["seed"].get<std::uint64_t>();

  std::error_code ec;
  if (!std::filesystem::exists(hex_path, ec)) throw VectorFileError(hex_path, 0, "cannot read");
  const std::string text = read_input_file(hex_path, kVectorFile);
  if (const std::size_t line = nul_line(text))
    throw VectorFileError(hex_path, int(line), "a NUL byte; a vector file is text");
  std::istringstream in(text);
  std::string line;
  int lineno = 0;
  while (std::getline(in, line)) {
    ++lineno;
    if (in.eof()) throw VectorFileError(hex_path, lineno, "the last line has no newline");
    if (f.vectors.size() == count)
      throw VectorFileError(hex_path, lineno,
                            "more vectors than the sidecar's count, " + std::to_string(count));
    try {
      f.vectors.push_back(unpack(f.layout, line));
    } catch (const std::invalid_argument& e) {
      throw VectorFileError(hex_path, lineno, e.what());
    }
  }
  if (f.vectors.size() != count)
    throw VectorFileError(hex_path, lineno,
                          std::to_string(f.vectors.size()) +
                              " vectors, but the sidecar's count is " + std::to_string(count));
  return f;
}

}  // namespace

}  // namespace fxr::vectors
