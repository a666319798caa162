// fxraster — the command-line front end of the model. One subcommand per cmd_*.cpp (cli.hpp):
//
//   fxraster render SCENE.json [-o DIR] [--set KEY=VALUE ...] [--compare-reference] [--timing ...]
//   fxraster raster TRIS.txt --size WxH [--window] [--subpixel-bits S] [--depth F] ... -o PREFIX
//   fxraster info [SCENE.json] [--set KEY=VALUE ...] [--timing ...] | info --fields
//   fxraster zfight [--quick] [-o DIR] [--vectors DIR]
//   fxraster vectors --unit U --count N --seed S [--set precision.K=V] -o FILE.hex | --check FILE
//   fxraster sweep SPEC.json -o DIR [--dry-run] [--jobs N] [--shard K/N]
//   fxraster sweep-merge -o OUT DIR...
//
// Exit status (docs/cli.md): 0 success, 2 bad input (one line naming the file / key / line),
// 1 other failure (an output could not be written), 70 an internal error (a broken invariant of
// the model: a bug, whatever the input). Outputs are written atomically (fxr/io/atomic_file.hpp).
#include <cstdio>
#include <vector>

#include "cli.hpp"
#include "fxr/common/input_file.hpp"
#include "fxr/common/version.hpp"

namespace {

// One line, whatever the message holds (a key or a library's text with a newline in it).
void report(const char* kind, const char* what, const char* tail = "") {
  std::fprintf(stderr, "fxraster: %s: %s%s\n", kind, fxr::printable(what, 4096).c_str(), tail);
}

}  // namespace

int main(int argc, char** argv) {
  using namespace fxr::cli;
  CLI::App app{"fxraster — a bit-accurate, cycle-approximate model of a GPU raster unit"};
  app.set_version_flag("--version", std::string(fxr::version()));
  app.require_subcommand(1);

  const std::vector<Command> commands = {
      add_render(app),  add_raster(app), add_info(app),        add_zfight(app),
      add_vectors(app), add_sweep(app),  add_sweep_merge(app),
  };

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --version
    // CLI11's own report is two lines (the reason, then "Run with --help ..."): one line here.
    report("error", e.what(), " (--help lists the options)");
    return 2;
  }
  try {
    for (const Command& c : commands)
      if (*c.app) return c.run();
  } catch (const fxr::ConfigError& e) {
    report("error", e.what());
    return 2;
  } catch (const InputError& e) {
    report("error", e.what());
    return 2;
  } catch (const fxr::InternalError& e) {
    report("internal error", e.what(), " (a bug in the model, not in the input)");
    return fxr::kExitInternal;
  } catch (const std::exception& e) {
    // Not bad input: what reads an input turns a library's exceptions into a ConfigError
    // (fxr::guard_input), so what arrives here is an output that failed, or a bug.
    report("error", e.what());
    return 1;
  }
  return 0;
}
