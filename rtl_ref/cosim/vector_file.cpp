// The vector file reader and writer of vector_file.hpp.
#include "vector_file.hpp"

#include <fstream>
#include <sstream>

#include "fxr/io/output_set.hpp"

namespace fxr::rtl {

using fxp::i128;
using fxp::u128;

namespace {

[[noreturn]] void fail(const std::string& file, int line, const std::string& msg) {
  throw VectorError(file + (line > 0 ? ":" + std::to_string(line) : "") + ": " + msg);
}

int hexval(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

}  // namespace

std::size_t Vectors::index(const std::string& name) const {
  if (by_name_.empty())
    for (std::size_t i = 0; i < fields.size(); ++i)
      by_name_[fields[i].name] = i;
  auto it = by_name_.find(name);
  if (it == by_name_.end())
    throw VectorError(path + ".json: fields: unit '" + unit + "' has no field '" + name + "'");
  return it->second;
}

const nlohmann::json& Vectors::precision(const std::string& key) const {
  if (!sidecar.contains("precision") || !sidecar["precision"].contains(key))
    throw VectorError(path + ".json: precision." + key + ": missing");
  return sidecar["precision"][key];
}

Vectors read_vectors(const std::string& hex_path) {
  Vectors v;
  v.path = hex_path;
  const std::string side = hex_path + ".json";
  std::ifstream js(side);
  if (!js) fail(side, 0, "cannot open the sidecar");
  try {
    v.sidecar = nlohmann::json::parse(js);
  } catch (const nlohmann::json::exception& e) {
    fail(side, 0, std::string("not JSON: ") + e.what());
  }
  const auto& sc = v.sidecar;
  try {
    v.unit = sc.at("unit").get<std::string>();
    int lsb = 0;
    const auto& fs = sc.at("fields");
    for (const auto& f : fs) {
      VField vf;
      vf.name = f.at("name").get<std::string>();
      vf.width = f.at("width").get<int>();
      vf.is_signed = f.at("signed").get<bool>();
      vf.out = f.at("dir").get<std::string>() == "out";
      if (vf.width < 1 || vf.width > 127)
        fail(side, 0, "fields." + vf.name + ": width out of range");
      v.fields.push_back(vf);
    }
    for (auto it = v.fields.rbegin(); it != v.fields.rend(); ++it) {  // the last field ends at 0
      it->lsb = lsb;
      lsb += it->width;
    }
    v.word_bits = lsb;
    for (std::size_t i = 0; i < fs.size(); ++i) {
      if (fs[i].contains("lsb") && fs[i]["lsb"].get<int>() != v.fields[i].lsb)
        fail(side, 0,
             "fields." + v.fields[i].name + ".lsb: " + fs[i]["lsb"].dump() +
                 " does not follow from the widths (" + std::to_string(v.fields[i].lsb) + ")");
    }
    if (sc.contains("word_bits") && sc["word_bits"].get<int>() != v.word_bits)
      fail(side, 0,
           "word_bits: " + sc["word_bits"].dump() + ", the fields sum to " +
               std::to_string(v.word_bits));
  } catch (const nlohmann::json::exception& e) {
    fail(side, 0, std::string("sidecar: ") + e.what());
  }
  v.hex_digits = (v.word_bits + 3) / 4;

  std::ifstream hx(hex_path);
  if (!hx) fail(hex_path, 0, "cannot open");
  std::string line;
  int ln = 0;
  std::vector<std::uint8_t> bits(std::size_t(4 * v.hex_digits));
  while (std::getline(hx, line)) {
    ++ln;
    if (int(line.size()) != v.hex_digits)
      fail(hex_path, ln,
           std::to_string(line.size()) + " hex digits, expected " + std::to_string(v.hex_digits));
    for (int d = 0; d < v.hex_digits; ++d) {  // digit d holds bits 4*(hex_digits-1-d) + 3..0
      const int h = hexval(line[std::size_t(d)]);
      if (h < 0) fail(hex_path, ln, "column " + std::to_string(d + 1) + ": not a hex digit");
      for (int b = 0; b < 4; ++b)
        bits[std::size_t(4 * (v.hex_digits - 1 - d) + b)] = (h >> b) & 1;
    }
    for (int b = v.word_bits; b < 4 * v.hex_digits; ++b)
      if (bits[std::size_t(b)]) fail(hex_path, ln, "padding bits above word_bits are not zero");
    std::vector<i128> row;
    row.reserve(v.fields.size());
    for (const VField& f : v.fields) {
      u128 x = 0;
      for (int b = f.width - 1; b >= 0; --b)
        x = (x << 1) | bits[std::size_t(f.lsb + b)];
      if (f.is_signed && ((x >> (f.width - 1)) & 1)) x |= ~((u128(1) << f.width) - 1);
      row.push_back(i128(x));
    }
    v.rows.push_back(std::move(row));
  }
  if (v.sidecar.contains("count") && v.sidecar["count"].get<std::size_t>() != v.rows.size())
    fail(side, 0,
         "count: " + v.sidecar["count"].dump() + ", the file has " + std::to_string(v.rows.size()) +
             " lines");
  return v;
}

void write_vectors(const std::string& hex_path, const std::string& unit,
                   const std::vector<VField>& fields, const std::vector<std::vector<i128>>& rows,
                   const nlohmann::json& extra) {
  int word = 0;
  for (const VField& f : fields)
    word += f.width;
  const int digits = (word + 3) / 4;
  nlohmann::ordered_json sc;
  sc["format"] = "fxraster-vectors";
  sc["format_version"] = 1;
  sc["unit"] = unit;
  sc["count"] = rows.size();
  sc["word_bits"] = word;
  sc["hex_digits"] = digits;
  sc["padded_bits"] = 4 * digits;
  sc["fields"] = nlohmann::ordered_json::array();
  int msb = word - 1;
  for (const VField& f : fields) {
    sc["fields"].push_back({{"name", f.name},
                            {"width", f.width},
                            {"signed", f.is_signed},
                            {"dir", f.out ? "out" : "in"},
                            {"msb", msb},
                            {"lsb", msb - f.width + 1}});
    msb -= f.width;
  }
  for (auto it = extra.begin(); it != extra.end(); ++it)
    sc[it.key()] = it.value();
  std::string text;
  std::vector<std::uint8_t> bits(std::size_t(4 * digits));
  for (const auto& row : rows) {
    std::fill(bits.begin(), bits.end(), 0);
    int pos = word;
    for (std::size_t i = 0; i < fields.size(); ++i) {
      pos -= fields[i].width;
      const u128 x = u128(row[i]);
      for (int b = 0; b < fields[i].width; ++b)
        bits[std::size_t(pos + b)] = (x >> b) & 1;
    }
    for (int d = 0; d < digits; ++d) {
      int h = 0;
      for (int b = 0; b < 4; ++b)
        h |= bits[std::size_t(4 * (digits - 1 - d) + b)] << b;
      text.push_back("0123456789abcdef"[h]);
    }
    text.push_back('\n');
  }
  // Both files or neither (fxr/io/output_set.hpp).
  OutputSet out;
  out.stage(hex_path, [&](std::ostream& o) { o << text; });
  out.stage(hex_path + ".json", [&](std::ostream& o) { o << sc.dump(2) << "\n"; });
  out.commit();
}

}  // namespace fxr::rtl
