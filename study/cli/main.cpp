#include "study/cli/cli.h"

int main(int argc, char** argv) { return whipple::study::run_cli(argc, argv); }
