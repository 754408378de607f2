// hexflow: the command-line entry point; everything lives in run_cli for testability.
#include <iostream>

#include "cli.h"
#include "huge_pages.h"
#include "hexflow/engine/interrupt.h"

int main(int argc, char** argv) {
  hexflow::apps::reexec_with_huge_pages(argv);  // first: nothing has run yet
  hexflow::install_interrupt_handlers();  // Ctrl-C leaves no temporary file behind
  return hexflow::apps::run_cli(argc, argv, std::cout, std::cerr);
}
