// pats: the command-line tool over the vision core (and, as layers land, the rest).
#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>

#include "commands.hpp"

int main(int argc, char** argv) {
  CLI::App app{"pats: Partition Tree Saliency for assisted pick-and-place"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "pats 0.1.0");
  pats::cli::addSaliencyCommand(app);
  pats::cli::addUcmCommand(app);
  pats::cli::addEvalCommand(app);
  pats::cli::addBenchCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "pats: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
