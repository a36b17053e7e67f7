// Runs `bench-dds` exactly as `pats bench-dds` does (same command file), for builds where the
// pats CLI is left out; also lets the comms tests exercise the benchmark end to end.
#include <CLI/CLI.hpp>

#include <exception>
#include <iostream>

#include "bench_dds_command.hpp"

int main(int argc, char** argv) {
  CLI::App app{"pats-bench-dds: the bench-dds command of pats, standalone"};
  app.require_subcommand(1);
  pats::cli::addBenchDdsCommand(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const std::exception& e) {
    std::cerr << "pats-bench-dds: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
