// fabl: train, evaluate and apply FABL behaviour-recognition models from the command line.

#include <iostream>

#include <CLI/CLI.hpp>

#include "cli_common.hpp"
#include "commands.hpp"
#include "fabl_core/errors.hpp"

int main(int argc, char ** argv)
{
  CLI::App app{"fabl - simultaneous feature and body-part learning for skeleton-based behaviour recognition"};
  app.set_version_flag("--version", FABL_VERSION);
  app.add_flag("-q,--quiet", fabl_cli::g_quiet, "No progress messages on stderr");
  app.require_subcommand(1);
  fabl_cli::add_train_command(app);
  fabl_cli::add_eval_command(app);
  fabl_cli::add_predict_command(app);
  fabl_cli::add_synth_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError & e) {
    return app.exit(e);
  } catch (const fabl_core::FablError & e) {
    std::cerr << "fabl: error: " << e.what() << std::endl;
    return 1;
  } catch (const std::exception & e) {
    std::cerr << "fabl: unexpected error: " << e.what() << std::endl;
    return 1;
  }
  return 0;
}
