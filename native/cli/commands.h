#pragma once
//! \file commands.h
//! One function per verb: adds its subcommand (arguments, help) to the app and sets its callback.
//! A callback returns normally on success and throws segtransfer errors on failure; main maps
//! InputError/IoError to exit code 2 with one line on stderr.

#include <CLI/CLI.hpp>

namespace segtransfer::cli {

void add_transfer_command(CLI::App& app);
void add_eval_command(CLI::App& app);
void add_bench_command(CLI::App& app);
void add_options_command(CLI::App& app);
void add_skeleton_command(CLI::App& app);
void add_match_command(CLI::App& app);

}  // namespace segtransfer::cli
