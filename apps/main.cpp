// polyhex: closed triangle surface -> polycube map -> all-hex mesh. Exit codes (CONTRACT.md):
// 0 success, 2 invalid input or usage, 3 meshing failed, 1 internal error.
#include <cstdio>
#include <new>

#include "commands.h"
#include "core/error.h"
#include "polyhex/version.h"

int main(int argc, char** argv) {
  using namespace polyhex;
  CLI::App app{"polyhex: all-hexahedral meshes of closed surfaces through optimized polycube maps", "polyhex"};
  app.set_version_flag("--version", std::string("polyhex ") + kVersion);
  app.require_subcommand(1);
  app::GlobalOptions global;
  app.add_flag("--quiet,-q", global.quiet, "no progress on stderr")->configurable(false);
  app.fallthrough();

  const app::Command commands[] = {app::add_check(app, global), app::add_quality(app, global),
                                   app::add_convert(app, global), app::add_example(app, global),
                                   app::add_polycube(app, global), app::add_volmap(app, global),
                                   app::add_hex(app, global), app::add_common(app, global)};

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "polyhex: usage error: %s (see polyhex --help)\n", e.what());
    return 2;
  }
  try {
    for (const auto& c : commands)
      if (c.sub->parsed()) return c.run();
    return 2;
  } catch (const InvalidInput& e) {
    std::fprintf(stderr, "polyhex: invalid input: %s\n", e.what());
    return 2;
  } catch (const IoError& e) {
    std::fprintf(stderr, "polyhex: %s\n", e.what());
    return 2;
  } catch (const MeshingError& e) {
    std::fprintf(stderr, "polyhex: meshing failed: %s\n", e.what());
    return 3;
  } catch (const SolverError& e) {
    std::fprintf(stderr, "polyhex: meshing failed: %s\n", e.what());
    return 3;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "polyhex: internal error: out of memory\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "polyhex: internal error: %s\n", e.what());
    return 1;
  }
}
