#include "cli/cli.h"

int main(int argc, char** argv) { return lancer::cli::Main(argc, argv); }
