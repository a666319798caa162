// fxr/vectors/format.hpp — the golden vector file format (vectors/README.md defines it): one
// vector per line as one wide hex word, fields packed MSB-first, and a JSON sidecar (NAME.hex.json)
// naming every field with its width, signedness and direction, the precision configuration, the
// generator seed and the model version.
//
// This header is the generic part: field layouts, packing and unpacking of one line, reading and
// writing a file pair. The units (what the fields mean, how the model computes the outputs) are
// in fxr/vectors/units.hpp.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "fixedpoint/core.hpp"
#include "fxr/common/precision.hpp"
#include "fxr/io/output_set.hpp"

namespace fxr::vectors {

inline constexpr const char* kFormatName = "fxraster-vectors";
inline constexpr int kFormatVersion = 1;
inline constexpr int kMaxFieldBits = 127;  // a field value is held in an fxp::i128

enum class Dir : std::uint8_t { In, Out };

struct Field {
  std::string name;
  int width = 1;           // 1..127 bits
  bool is_signed = false;  // two's complement in `width` bits
  Dir dir = Dir::In;
};

// The fields of one unit in file order: the first field sits in the most significant bits.
class Layout {
 public:
  Layout() = default;
  Layout(std::string unit, std::vector<Field> fields);  // throws std::invalid_argument

  const std::string& unit() const { return unit_; }
  const std::vector<Field>& fields() const { return fields_; }
  std::size_t size() const { return fields_.size(); }
  int word_bits() const { return word_bits_; }
  int hex_digits() const { return (word_bits_ + 3) / 4; }
  int padded_bits() const { return 4 * hex_digits(); }
  int lsb(std::size_t i) const { return lsb_[i]; }
  int msb(std::size_t i) const { return lsb_[i] + fields_[i].width - 1; }
  // Index of a field by name; throws std::out_of_range naming the unit and the field.
  std::size_t index(std::string_view name) const;
  bool has(std::string_view name) const;

  // The `fields` array of the sidecar, and the layout rebuilt from one (throws
  // std::invalid_argument naming the offending entry).
  nlohmann::ordered_json to_json() const;
  static Layout from_json(const std::string& unit, const nlohmann::json& fields);

  bool operator==(const Layout& o) const;

 private:
  std::string unit_;
  std::vector<Field> fields_;
  std::vector<int> lsb_;
  int word_bits_ = 0;
};

// One vector: one value per field of its layout, in layout order (signed fields sign-extended).
using Value = fxp::i128;
using Values = std::vector<Value>;

// Pack values into one line of hex digits (no newline). Throws std::invalid_argument naming the
// field when a value does not fit its width and signedness, or the count differs from the layout.
std::string pack(const Layout& layout, const Values& values);
// Unpack one line. Throws std::invalid_argument (digit count, a non-hex character, non-zero
// padding bits) with a message that names the column.
Values unpack(const Layout& layout, std::string_view line);

// A field's raw bits (two's complement in its width), e.g. for driving a Verilated port.
fxp::u128 to_bits(const Field& f, Value v);
// The value of raw bits read from a port of the field's width (sign-extended if signed).
Value from_bits(const Field& f, fxp::u128 bits);

// Malformed vector file or sidecar: the message names the file and, where known, the line.
// The most vectors a file may hold: what `fxraster vectors --count` accepts and what a sidecar's
// count may say (docs/cli.md, "Input limits and option ranges").
inline constexpr std::uint64_t kMaxVectorCount = 10'000'000;

class VectorFileError : public std::runtime_error {
 public:
  VectorFileError(const std::string& file, int line, const std::string& msg);
  const std::string& file() const { return file_; }
  int line() const { return line_; }  // 0: not a line of the file (the sidecar as a whole)

 private:
  std::string file_;
  int line_ = 0;
};

struct VectorFile {
  std::string path;  // the .hex file
  std::string unit;
  Layout layout;
  PrecisionConfig precision;
  std::uint64_t seed = 0;
  nlohmann::ordered_json sidecar;  // as read
  std::vector<Values> vectors;
};

// The sidecar's name for a vector file: the same name plus ".json".
std::string sidecar_path(const std::string& hex_path);

// Read FILE.hex and FILE.hex.json. Checks the sidecar (format, unit, fields, count, word
// widths), rebuilds the precision configuration from its `precision` block, and unpacks every
// line. Throws VectorFileError naming the file and line. It does not check the layout against
// the unit's layout for that precision: units.hpp's load_vector_file() does.
VectorFile read_vector_file(const std::string& hex_path);

// Write FILE.hex and FILE.hex.json as one transaction (fxr/io/output_set.hpp): both files or
// neither. `sidecar` holds the unit-specific members (parameters, precision, budgets, generator,
// model_version); format, unit, count, widths and fields are filled from the layout. Everything
// is formatted before either file is staged.
void write_vector_file(const std::string& hex_path, const Layout& layout,
                       const nlohmann::ordered_json& sidecar, const std::vector<Values>& vectors);
// The same, staged in a run's OutputSet (renamed with the run's other outputs on its commit()).
void write_vector_file(OutputSet& out, const std::string& hex_path, const Layout& layout,
                       const nlohmann::ordered_json& sidecar, const std::vector<Values>& vectors);

// The sidecar that write_vector_file() writes, without writing it (for comparisons).
nlohmann::ordered_json make_sidecar(const Layout& layout, const nlohmann::ordered_json& extra,
                                    std::size_t count);
// The .hex text that write_vector_file() writes.
std::string hex_text(const Layout& layout, const std::vector<Values>& vectors);

// A precision block from `--set precision.KEY=VALUE` overrides of the defaults (the same keys,
// values and checks as a scene's `precision` block, through the scene loader). Throws
// ConfigError naming the key.
PrecisionConfig precision_from_sets(const std::vector<std::string>& sets);
// A precision block from its JSON (a sidecar's `precision`, or a scene's). Throws ConfigError
// naming `source` and the key.
PrecisionConfig precision_from_json(const nlohmann::json& j, const std::string& source);

}  // namespace fxr::vectors
