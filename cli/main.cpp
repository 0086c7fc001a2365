// The `vantage` program: parses the command line (CLI11) and dispatches to a subcommand.
// Bad usage or bad input prints one line naming the problem and exits with status 2.
#include <exception>
#include <iostream>
#include <vector>

#include "commands.hpp"
#include "ranks.hpp"
#include "vantage/vantage.hpp"

namespace {

// Under mpirun every rank reports its own failure (naming its rank) and ends the others, which
// would otherwise wait for it in a gather.
int fail(const std::string& message, int status) {
  const auto& ranks = vantage::cli::Ranks::world();
  std::cerr << "vantage: error: ";
  if (ranks.size() > 1) std::cerr << "(rank " << ranks.rank() << " of " << ranks.size() << ") ";
  std::cerr << message << '\n';
  if (ranks.size() > 1) ranks.abort(status);
  return status;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace vantage::cli;
  const Ranks ranks(&argc, &argv);  // MPI, when started by mpirun
  CLI::App app{"Vantage: information-gain Next-Best-View planning for active 3-D mapping", "vantage"};
  app.set_version_flag("--version", std::string("vantage ") + VANTAGE_VERSION_STRING);
  app.require_subcommand(1);
  app.fallthrough(false);

  std::vector<Command> commands;
  commands.push_back(addInfoCommand(app));
  // scoring
  commands.push_back(addScoreCommand(app));

  // world (scene, scan, survey)
  commands.push_back(addSceneCommand(app));
  commands.push_back(addScanCommand(app));
  commands.push_back(addSurveyCommand(app));

  // mapping (map, coverage)
  commands.push_back(addMapCommand(app));
  commands.push_back(addCoverageCommand(app));

  // mission (simulate, experiments)
  commands.push_back(addSimulateCommand(app));
  commands.push_back(addExperimentsCommand(app));

  // CLI11 reports an unknown subcommand or a leading unknown flag as "A subcommand is required";
  // name the offending word instead.
  if (argc > 1) {
    const std::string first = argv[1];
    const bool is_flag = !first.empty() && first[0] == '-';
    const bool known_flag =
        first == "--help" || first == "-h" || first == "--help-all" || first == "--version";
    bool known_command = false;
    for (const auto& c : commands) known_command = known_command || c.app->get_name() == first;
    if (is_flag && !known_flag)
      return fail("unknown option '" + first + "' (see 'vantage --help')", kUsageError);
    if (!is_flag && !known_command)
      return fail("unknown subcommand '" + first + "' (see 'vantage --help')", kUsageError);
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return app.exit(e);  // --help, --help-all, --version
    std::string what = e.what();
    if (argc <= 1) what = "a subcommand is required (see 'vantage --help')";
    return fail(what, kUsageError);
  }

  // Only `score` and `experiments compare` share their work out over MPI ranks; any other command
  // would run N times into the same files.
  if (ranks.size() > 1)
    for (const auto& c : commands)
      if (c.app->parsed() && c.app->get_name() != "score" && c.app->get_name() != "experiments")
        return fail("'" + c.app->get_name() + "' runs as one process; only 'score' and 'experiments compare' " +
                        "run under mpirun with more than one rank",
                    kUsageError);

  try {
    for (const auto& c : commands)
      if (c.app->parsed()) return c.run();
  } catch (const vantage::InputError& e) {
    return fail(e.what(), kUsageError);
  } catch (const vantage::FileError& e) {
    return fail(e.what(), kUsageError);
  } catch (const std::exception& e) {
    return fail(e.what(), 1);
  }
  return fail("no subcommand given (see 'vantage --help')", kUsageError);
}
