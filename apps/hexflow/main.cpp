// hexflow: the command-line entry point; everything lives in run_cli for testability.
#include <iostream>

#include "cli.h"

int main(int argc, char** argv) { return hexflow::apps::run_cli(argc, argv, std::cout, std::cerr); }
