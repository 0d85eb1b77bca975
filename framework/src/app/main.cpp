// The `wetbed` executable: everything is in cli_main (cli.cpp).
#include "app/cli.hpp"

int main(int argc, char **argv) { return wetbed::cli_main(argc, argv); }
