// Raw per-pixel dumps (fxr/io/raw_io.hpp): uint32 little-endian, no header, row 0 = bottom.
#include "fxr/io/raw_io.hpp"

#include <fstream>
#include <iterator>
#include <stdexcept>

#include "fxr/io/outputs.hpp"

namespace fxr {

void write_raw_u32(OutputSet& out, const std::string& path,
                   const std::vector<std::uint32_t>& values) {
  // Bytes are assembled explicitly, so the file is little-endian on any host.
  std::vector<char> bytes(values.size() * 4);
  for (std::size_t i = 0; i < values.size(); ++i) {
    for (int b = 0; b < 4; ++b)
      bytes[4 * i + b] = char((values[i] >> (8 * b)) & 0xff);
  }
  out.stage(path, [&](std::ostream& os) { os.write(bytes.data(), std::streamsize(bytes.size())); });
}

void write_raw_u32(const std::string& path, const std::vector<std::uint32_t>& values) {
  OutputSet out;
  write_raw_u32(out, path, values);
  out.commit();
}

std::vector<std::uint32_t> read_raw_u32(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read '" + path + "'");
  const std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)),
                                         std::istreambuf_iterator<char>());
  if (bytes.size() % 4 != 0)
    throw std::runtime_error("'" + path + "': size " + std::to_string(bytes.size()) +
                             " is not a multiple of 4");
  std::vector<std::uint32_t> v(bytes.size() / 4);
  for (std::size_t i = 0; i < v.size(); ++i) {
    v[i] = std::uint32_t(bytes[4 * i]) | std::uint32_t(bytes[4 * i + 1]) << 8 |
           std::uint32_t(bytes[4 * i + 2]) << 16 | std::uint32_t(bytes[4 * i + 3]) << 24;
  }
  return v;
}

void write_coverage_raw(OutputSet& out, const std::string& path, const Framebuffer& fb) {
  write_raw_u32(out, path, fb.coverage);
}

void write_coverage_raw(const std::string& path, const Framebuffer& fb) {
  write_raw_u32(path, fb.coverage);
}

void write_depth_raw(OutputSet& out, const std::string& path, const Framebuffer& fb) {
  write_raw_u32(out, path, fb.depth.data());
}

void write_depth_raw(const std::string& path, const Framebuffer& fb) {
  write_raw_u32(path, fb.depth.data());
}

void write_raw_dumps(OutputSet& out, const std::string& prefix, const Framebuffer& fb) {
  const OutputPaths p = output_paths(prefix);
  write_coverage_raw(out, p.coverage_raw, fb);
  write_depth_raw(out, p.depth_raw, fb);
}

void write_raw_dumps(const std::string& prefix, const Framebuffer& fb) {
  OutputSet out;
  write_raw_dumps(out, prefix, fb);
  out.commit();
}

}  // namespace fxr
