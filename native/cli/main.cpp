#include "commands.h"

#include "segtransfer/core/errors.h"

#include <cstdio>
#include <exception>
#include <iostream>

int main(int argc, char** argv) {
    CLI::App app{"segtransfer: transfer a part segmentation from one mesh to many"};
    app.require_subcommand(1);
    app.set_version_flag("--version", "segtransfer 0.1.0");
    segtransfer::cli::add_transfer_command(app);
    segtransfer::cli::add_eval_command(app);
    segtransfer::cli::add_bench_command(app);
    segtransfer::cli::add_options_command(app);
    segtransfer::cli::add_skeleton_command(app);
    segtransfer::cli::add_match_command(app);
    try {
        app.parse(argc, argv);
    } catch (const CLI::RuntimeError& e) {  // a verb finished with a failure it already reported
        return e.get_exit_code();
    } catch (const CLI::ParseError& e) {
        return app.exit(e);
    } catch (const segtransfer::InputError& e) {
        std::cerr << "segtransfer: error: " << e.what() << "\n";
        return 2;
    } catch (const segtransfer::IoError& e) {
        std::cerr << "segtransfer: error: " << e.what() << "\n";
        return 2;
    } catch (const segtransfer::CancelledError& e) {
        std::cerr << "segtransfer: cancelled\n";
        return 130;
    } catch (const std::exception& e) {
        std::cerr << "segtransfer: internal error: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
