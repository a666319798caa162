// Raw triangle lists in plain text (fxr/io/triangles.hpp; format and errors in docs/outputs.md).
#include "fxr/io/triangles.hpp"

#include <charconv>
#include <cmath>
#include <limits>
#include <sstream>

#include "fixedpoint/core.hpp"
#include "fxr/common/input_file.hpp"
#include "fxr/common/precision.hpp"

namespace fxr {
namespace {

// The four line layouts: flat colour (one r g b after the vertices) or per-vertex colours (r g b
// after each vertex's position).
constexpr const char* kClipFields[15] = {"x0", "y0", "z0", "w0", "x1", "y1", "z1", "w1",
                                         "x2", "y2", "z2", "w2", "r",  "g",  "b"};
constexpr const char* kWindowFields[12] = {"x0", "y0", "z0", "x1", "y1", "z1",
                                           "x2", "y2", "z2", "r",  "g",  "b"};
constexpr const char* kClipColourFields[21] = {"x0", "y0", "z0", "w0", "r0", "g0", "b0",
                                               "x1", "y1", "z1", "w1", "r1", "g1", "b1",
                                               "x2", "y2", "z2", "w2", "r2", "g2", "b2"};
constexpr const char* kWindowColourFields[18] = {"x0", "y0", "z0", "r0", "g0", "b0",
                                                 "x1", "y1", "z1", "r1", "g1", "b1",
                                                 "x2", "y2", "z2", "r2", "g2", "b2"};

enum class Space { Clip, Window };

struct LineContext {
  const std::string& source;
  int line;
  ConfigError error(const std::string& msg) const {
    return ConfigError(source + ":" + std::to_string(line), msg);
  }
  ConfigError field_error(const char* field, const std::string& msg) const {
    return error("field " + std::string(field) + ": " + msg);
  }
};

std::vector<std::string> split_fields(const std::string& raw) {
  std::string text = raw.substr(0, raw.find('#'));
  std::vector<std::string> out;
  std::size_t i = 0;
  auto space = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; };
  while (i < text.size()) {
    while (i < text.size() && space(text[i]))
      ++i;
    const std::size_t b = i;
    while (i < text.size() && !space(text[i]))
      ++i;
    if (i > b) out.push_back(text.substr(b, i - b));
  }
  return out;
}

// A decimal number (optional sign, fraction, exponent; nan and inf are recognised and judged by
// the caller), read with from_chars so that the locale never matters.
double parse_number(const LineContext& ctx, const char* field, const std::string& tok) {
  const char* b = tok.data();
  const char* e = b + tok.size();
  if (b != e && *b == '+') ++b;
  double v = 0;
  const auto [ptr, ec] = std::from_chars(b, e, v, std::chars_format::general);
  if (ec == std::errc::result_out_of_range)
    throw ctx.field_error(field, "'" + printable(tok) + "' is out of the double range");
  if (ec != std::errc() || ptr != e || b == e)
    throw ctx.field_error(field, "'" + printable(tok) + "' is not a number");
  return v;
}

float to_float(const LineContext& ctx, const char* field, const std::string& tok, double v) {
  if (std::isfinite(v) && std::fabs(v) > double(std::numeric_limits<float>::max()))
    throw ctx.field_error(field, "'" + printable(tok) + "' is outside the float range");
  return static_cast<float>(v);
}

// round(c * 255) half to even, exactly from c's binary value (c in [0, 1]).
std::uint8_t color8(double c) {
  const fxp::ExactDouble d = fxp::decompose(c);
  const fxp::i128 p = fxp::i128(d.mant) * 255;
  if (d.exp >= 0) return static_cast<std::uint8_t>(p << d.exp);
  if (-d.exp > 126) return 0;
  return static_cast<std::uint8_t>(fxp::round_shift(p, -d.exp, fxp::Quant::RndConv));
}

struct Layout {
  std::size_t fields;
  const char* const* names;
  bool per_vertex_colour;
};

std::string field_list(const Layout& l) {
  std::string out;
  for (std::size_t i = 0; i < l.fields; ++i)
    out += (i ? " " : "") + std::string(l.names[i]);
  return out;
}

// A list's record: clip or window space, and the front end's arithmetic.
template <class Tri>
struct ListOf;
template <class R>
struct ListOf<ClipTriangleT<R>> {
  static constexpr bool clip = true;
  using Real = R;
};
template <class R>
struct ListOf<WindowTriangleT<R>> {
  static constexpr bool clip = false;
  using Real = R;
};

// values (when given) receives each accepted line's numbers as the doubles they read as.
template <class Tri>
std::vector<Tri> parse(std::istream& in, const std::string& source, Space space,
                       std::vector<std::vector<double>>* values = nullptr) {
  const int pos_fields = space == Space::Clip ? 4 : 3;
  const Layout flat =
      space == Space::Clip ? Layout{15, kClipFields, false} : Layout{12, kWindowFields, false};
  const Layout smooth = space == Space::Clip ? Layout{21, kClipColourFields, true}
                                             : Layout{18, kWindowColourFields, true};
  std::vector<Tri> tris;
  std::string raw;
  std::vector<double> v;
  for (int line = 1; std::getline(in, raw); ++line) {
    const LineContext ctx{source, line};
    // A NUL would cut the message that quotes the field, and no number holds one.
    if (const auto at = raw.find('\0'); at != std::string::npos)
      throw ctx.error("a NUL byte at column " + std::to_string(at + 1) +
                      "; a triangle list is text");
    const std::vector<std::string> tok = split_fields(raw);
    if (tok.empty()) continue;
    if (tok.size() != flat.fields && tok.size() != smooth.fields) {
      throw ctx.error("expected " + std::to_string(flat.fields) + " fields (" + field_list(flat) +
                      ") or " + std::to_string(smooth.fields) + " (" + field_list(smooth) +
                      "), found " + std::to_string(tok.size()));
    }
    const Layout& l = tok.size() == flat.fields ? flat : smooth;
    const char* const* names = l.names;
    v.resize(l.fields);
    for (std::size_t i = 0; i < l.fields; ++i)
      v[i] = parse_number(ctx, names[i], tok[i]);
    auto colour = [&](std::size_t i) {
      if (!(v[i] >= 0 && v[i] <= 1))
        throw ctx.field_error(names[i], "colour " + tok[i] + " is outside [0, 1]");
    };
    // Per vertex: the position fields, then (per-vertex colours) r g b.
    const int stride = pos_fields + (l.per_vertex_colour ? 3 : 0);
    Tri t;
    t.id = std::uint32_t(tris.size());
    t.num_attributes = l.per_vertex_colour ? 4 : 0;
    for (int k = 0; k < 3; ++k) {
      for (int c = 0; c < pos_fields; ++c) {
        const std::size_t i = std::size_t(k * stride + c);
        if (space == Space::Window && !std::isfinite(v[i]))
          throw ctx.field_error(names[i], "'" + tok[i] + "' is not finite (window space)");
        // The value as FP32 (checked to be one), or its double for the FP64 front end (the same
        // lists are accepted by both).
        const float f = to_float(ctx, names[i], tok[i], v[i]);
        using Real = typename ListOf<Tri>::Real;
        const Real value = std::is_same_v<Real, float> ? Real(f) : Real(v[i]);
        if constexpr (ListOf<Tri>::clip) {
          t.v[k].pos[c] = value;
        } else {
          if (c == 2 && !(v[i] >= 0 && v[i] <= 1))
            throw ctx.field_error(names[i], "window depth " + tok[i] + " is outside [0, 1]");
          (c == 0 ? t.v[k].x : c == 1 ? t.v[k].y : t.v[k].z) = value;
        }
      }
      if constexpr (!ListOf<Tri>::clip) t.v[k].inv_w = 1;
      if (l.per_vertex_colour) {
        // Colour attributes 0..3 (RGBA): r g b rounded to the nearest FP32, alpha 1.
        for (int c = 0; c < 3; ++c) {
          const std::size_t i = std::size_t(k * stride + pos_fields + c);
          colour(i);
          t.v[k].attr[std::size_t(c)] = static_cast<float>(v[i]);
        }
        t.v[k].attr[3] = 1.0f;
      }
    }
    if (!l.per_vertex_colour) {
      for (int c = 0; c < 3; ++c) {
        const std::size_t i = l.fields - 3 + std::size_t(c);
        colour(i);
        t.flat_rgba[std::size_t(c)] = color8(v[i]);
      }
      t.flat_rgba[3] = 255;
    }
    tris.push_back(t);
    if (values) values->push_back(v);
  }
  if (in.bad()) throw ConfigError(source, "read error");
  return tris;
}

// The whole file through the bounded reader (fxr/common/input_file.hpp: a regular file of at
// most kTriangleFile.limit bytes); "PATH: cannot open: REASON" when it cannot be opened.
std::istringstream open(const std::string& path) {
  return std::istringstream(
      guard_input(path, [&] { return read_input_file(path, kTriangleFile); }));
}

}  // namespace

std::vector<ClipTriangle> parse_clip_triangles(std::istream& in, const std::string& source) {
  return parse<ClipTriangle>(in, source, Space::Clip);
}

std::vector<WindowTriangle> parse_window_triangles(std::istream& in, const std::string& source) {
  return parse<WindowTriangle>(in, source, Space::Window);
}

std::vector<ClipTriangle> load_clip_triangles(const std::string& path) {
  std::istringstream in = open(path);
  return guard_input(path, [&] { return parse_clip_triangles(in, path); });
}

std::vector<WindowTriangle> load_window_triangles(const std::string& path) {
  std::istringstream in = open(path);
  return guard_input(path, [&] { return parse_window_triangles(in, path); });
}

std::vector<ClipTriangle64> load_clip_triangles64(const std::string& path) {
  std::istringstream in = open(path);
  return guard_input(path, [&] { return parse<ClipTriangle64>(in, path, Space::Clip); });
}

std::vector<WindowTriangle64> load_window_triangles64(const std::string& path) {
  std::istringstream in = open(path);
  return guard_input(path, [&] { return parse<WindowTriangle64>(in, path, Space::Window); });
}

std::vector<ReferenceTriangle> load_reference_triangles(const std::string& path, bool window) {
  std::istringstream in = open(path);
  std::vector<std::vector<double>> values;
  guard_input(path, [&] {
    if (window)
      parse<WindowTriangle64>(in, path, Space::Window, &values);
    else
      parse<ClipTriangle64>(in, path, Space::Clip, &values);
  });
  const std::size_t pos = window ? 3 : 4;
  std::vector<ReferenceTriangle> out;
  out.reserve(values.size());
  for (const std::vector<double>& v : values) {
    ReferenceTriangle t;
    t.flat = v.size() == 3 * pos + 3;
    const std::size_t stride = t.flat ? pos : pos + 3;
    for (std::size_t k = 0; k < 3; ++k) {
      glm::dvec4 p(0, 0, 0, 1);
      for (std::size_t c = 0; c < pos; ++c)
        p[int(c)] = v[k * stride + c];
      t.pos[k] = p;
      const std::size_t ci = t.flat ? 3 * pos : k * stride + pos;
      t.rgba[k] = glm::dvec4(v[ci], v[ci + 1], v[ci + 2], 1.0);
    }
    out.push_back(t);
  }
  return out;
}

RenderResult render_triangle_file(const std::string& path, bool window, const RasterCoreConfig& cfg,
                                  timing::WorkRecorder* rec, int passes) {
  const bool fp64 = cfg.precision.vertex_arithmetic == VertexArithmetic::FP64;
  if (window)
    return fp64 ? render_window_triangles(load_window_triangles64(path), cfg, rec, passes)
                : render_window_triangles(load_window_triangles(path), cfg, rec, passes);
  ClipConfig clip;
  clip.viewport = cfg.viewport;
  clip.guard_band_bits = cfg.precision.guard_band_bits;
  return fp64 ? render_clip_triangles(load_clip_triangles64(path), cfg, clip, rec, passes)
              : render_clip_triangles(load_clip_triangles(path), cfg, clip, rec, passes);
}

}  // namespace fxr
