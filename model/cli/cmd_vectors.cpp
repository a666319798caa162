// fxraster vectors --unit NAME --count N --seed S [--set precision.KEY=VALUE ...] -o FILE.hex
// fxraster vectors --unit NAME [--set ...] --layout     (print the field table)
// fxraster vectors --check FILE.hex                     (re-evaluate a file through the model)
//
// Golden vector files (vectors/README.md): FILE.hex and its sidecar FILE.hex.json, one
// transaction (both or neither, fxr/io/output_set.hpp). Same unit, count, seed and precision give
// identical bytes.
#include <cstdint>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "cli.hpp"
#include "fxr/vectors/units.hpp"

namespace fxr::cli {
namespace {

namespace vec = fxr::vectors;

struct VectorsOptions {
  std::string unit;
  std::string count = "1000";  // parsed strictly (parse_uint): CLI11 wraps "-1"
  std::string seed = "1";
  std::vector<std::string> sets;
  std::string out;
  std::string check;
  bool layout = false;
};

void print_layout(const vec::Layout& l) {
  std::printf("unit %s: %d bits, %d hex digits per line (fields MSB-first)\n", l.unit().c_str(),
              l.word_bits(), l.hex_digits());
  for (std::size_t i = 0; i < l.size(); ++i) {
    const vec::Field& f = l.fields()[i];
    std::printf("  %-14s %-3s %c%-3d [%d:%d]\n", f.name.c_str(),
                f.dir == vec::Dir::In ? "in" : "out", f.is_signed ? 's' : 'u', f.width, l.msb(i),
                l.lsb(i));
  }
}

std::string show(const vec::Layout& l, const vec::Values& v, vec::Dir dir) {
  std::string s;
  for (std::size_t i = 0; i < l.size(); ++i)
    if (l.fields()[i].dir == dir) s += " " + l.fields()[i].name + "=" + fxp::to_string(v[i]);
  return s;
}

int cmd_check(const std::string& path) {
  vec::LoadedFile f;
  long long bad = -1;
  vec::Values expect;
  try {
    f = vec::load_vector_file(path);
    bad = vec::check_vectors(f, &expect);
  } catch (const vec::VectorFileError& e) {
    throw InputError(e.what());
  }
  if (bad < 0) {
    std::printf("%s: %zu %s vectors agree with the model\n", path.c_str(), f.file.vectors.size(),
                f.file.unit.c_str());
    return 0;
  }
  const vec::Layout& l = f.file.layout;
  const vec::Values& got = f.file.vectors[std::size_t(bad)];
  std::fprintf(stderr,
               "fxraster: %s, line %lld: the model disagrees\n  inputs:%s\n  file:  %s\n"
               "  model: %s\n",
               path.c_str(), bad + 1, show(l, got, vec::Dir::In).c_str(),
               show(l, got, vec::Dir::Out).c_str(), show(l, expect, vec::Dir::Out).c_str());
  return 1;
}

int cmd_vectors(const VectorsOptions& o) {
  if (!o.check.empty()) {
    if (!o.unit.empty() || !o.out.empty() || !o.sets.empty())
      throw InputError("--check FILE takes no --unit, --set or -o (the sidecar has them)");
    return cmd_check(o.check);
  }
  if (o.unit.empty()) throw InputError("--unit is required (or --check FILE)");
  const fxr::PrecisionConfig p = vec::precision_from_sets(o.sets);
  const std::unique_ptr<vec::Unit> unit = vec::make_unit(o.unit, p);
  if (o.layout) {
    print_layout(unit->layout());
    return 0;
  }
  if (o.out.empty()) throw InputError("-o FILE.hex is required");
  const auto count = std::size_t(parse_uint("--count", o.count, 1, vec::kMaxVectorCount));
  const std::uint64_t seed = parse_uint("--seed", o.seed, 0, UINT64_MAX);
  std::size_t directed = 0;
  const std::vector<vec::Values> v = unit->generate(seed, count, &directed);
  vec::write_vector_file(o.out, unit->layout(), unit->sidecar(seed, count, directed), v);
  std::printf("%s: %zu %s vectors (%zu directed, %zu random), %d bits per vector; sidecar %s\n",
              o.out.c_str(), v.size(), o.unit.c_str(), directed, v.size() - directed,
              unit->layout().word_bits(), vec::sidecar_path(o.out).c_str());
  return 0;
}

}  // namespace

Command add_vectors(CLI::App& app) {
  auto o = std::make_shared<VectorsOptions>();
  CLI::App* c = app.add_subcommand(
      "vectors", "write golden test vectors of a raster block (vectors/README.md)");
  std::string units;
  for (const std::string& n : vec::unit_names())
    units += (units.empty() ? "" : ", ") + n;
  c->add_option("--unit", o->unit, "unit: " + units);
  c->add_option("--count", o->count, "number of vectors (directed cases first), 1..10000000")
      ->type_name("INT")
      ->capture_default_str();
  c->add_option("--seed", o->seed, "generator seed, 0..18446744073709551615")
      ->type_name("UINT64")
      ->capture_default_str();
  c->add_option("--set", o->sets, "override a precision key: precision.KEY=VALUE");
  c->add_option("-o,--output", o->out, "vector file FILE.hex (sidecar FILE.hex.json)");
  c->add_flag("--layout", o->layout, "print the unit's field layout and exit");
  c->add_option("--check", o->check, "re-evaluate every vector of FILE.hex through the model");
  return {c, [o] { return cmd_vectors(*o); }, o};
}

}  // namespace fxr::cli
