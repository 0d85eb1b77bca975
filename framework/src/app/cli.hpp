// The `wetbed` command line: run, check, plugins, describe, study, eval (cli.cpp).
#pragma once

namespace wetbed {
// Returns the process exit code (errors.hpp: 0 ok, 2 invalid input, 3 non-finite, 4 runtime).
int cli_main(int argc, char **argv);
}  // namespace wetbed
