// JSON files through nlohmann-json, written atomically (fxr/io/json_io.hpp).
#include "fxr/io/json_io.hpp"

#include <fstream>
#include <stdexcept>

namespace fxr {
namespace {

template <class J>
void write_any(OutputSet& out, const std::string& path, const J& j, int indent) {
  const std::string text = j.dump(indent, ' ', false, J::error_handler_t::replace) + "\n";
  out.stage(path, [&](std::ostream& os) { os.write(text.data(), std::streamsize(text.size())); });
}

template <class J>
void write_alone(const std::string& path, const J& j, int indent) {
  OutputSet out;
  write_any(out, path, j, indent);
  out.commit();
}

}  // namespace

void write_json(const std::string& path, const nlohmann::ordered_json& j, int indent) {
  write_alone(path, j, indent);
}

void write_json(const std::string& path, const nlohmann::json& j, int indent) {
  write_alone(path, j, indent);
}

void write_json(OutputSet& out, const std::string& path, const nlohmann::ordered_json& j,
                int indent) {
  write_any(out, path, j, indent);
}

void write_json(OutputSet& out, const std::string& path, const nlohmann::json& j, int indent) {
  write_any(out, path, j, indent);
}

nlohmann::ordered_json read_json(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read '" + path + "'");
  try {
    return nlohmann::ordered_json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error("'" + path + "': " + e.what());
  }
}

}  // namespace fxr
