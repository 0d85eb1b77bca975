#include "app/cli.hpp"

int main(int argc, char **argv) { return wetbed::cli_main(argc, argv); }
