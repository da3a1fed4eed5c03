/** @file
The amtsim program as a function, so that the fuzz target of the command
line (tests/fuzz/fuzz_cli.cpp) can call it in-process. */
#pragma once

/** Parses argv, runs the chosen subcommand and returns the exit status:
0 success, 1 internal error, 2 bad input, 3 solver failure, 4 a failed
scenario check with --strict. Never throws. */
int amtsimMain(int argc, char** argv);
