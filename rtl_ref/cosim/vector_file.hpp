// vector_file.hpp — the cosim's own reader (and a small writer) of the golden vector format of
// vectors/README.md: NAME.hex (one wide hex word per line, fields MSB-first in the sidecar's
// order) and NAME.hex.json. Written separately from the model's fxr_vectors library, so that
// reading the golden files here is a second, independent check of the format.
#pragma once

#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "fixedpoint/core.hpp"

namespace fxr::rtl {

// Bad input: the message names the file and, where there is one, the line. Exit status 2.
struct VectorError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct VField {
  std::string name;
  int width = 1;
  bool is_signed = false;
  bool out = false;
  int lsb = 0;  // filled from the order and widths (and checked against the sidecar's)
};

struct Vectors {
  std::string path, unit;
  std::vector<VField> fields;
  int word_bits = 0, hex_digits = 0;
  nlohmann::json sidecar;
  std::vector<std::vector<fxp::i128>> rows;  // one value per field, signed fields sign-extended

  std::size_t index(const std::string& name) const;  // throws VectorError naming the field
  fxp::i128 get(std::size_t row, const std::string& name) const { return rows[row][index(name)]; }
  // A `precision.KEY` of the sidecar (throws VectorError when absent).
  const nlohmann::json& precision(const std::string& key) const;

 private:
  mutable std::map<std::string, std::size_t> by_name_;
};

// Reads FILE.hex and FILE.hex.json; checks the sidecar's fields (name, width, signedness, dir,
// msb/lsb), word width, count, and every line (digit count, hex digits, zero padding).
Vectors read_vectors(const std::string& hex_path);

// Writes a pair in the same format, as one transaction (both files or neither): `extra` is merged
// into the sidecar.
void write_vectors(const std::string& hex_path, const std::string& unit,
                   const std::vector<VField>& fields,
                   const std::vector<std::vector<fxp::i128>>& rows, const nlohmann::json& extra);

}  // namespace fxr::rtl
