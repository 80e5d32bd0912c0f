// ambstudio-cli entry point. No Qt application here: only the figure command starts one
// (widgets::ensure_gui_application), so that commands which draw nothing need no display stack.
#include <iostream>

#include "app/cli/cli_app.hpp"

int main(int argc, char** argv) {
  ambstudio::cli::install_interrupt_handlers();
  return ambstudio::cli::run_cli(argc, argv, std::cout, std::cerr);
}
