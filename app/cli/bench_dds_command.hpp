#pragma once
/// \file
/// \brief `pats bench-dds`: two-process DDS throughput / latency benchmark over loopback.

namespace CLI {
class App;
}

namespace pats::cli {

/// \brief Registers `bench-dds [--json] [--seconds S] [--ramp-seconds S] [--domain N]`.
/// The command re-executes the running binary (/proc/self/exe) with the hidden `--peer` flag
/// as the subscribing process.
void addBenchDdsCommand(CLI::App& app);

}  // namespace pats::cli
