// amtsim's entry point; the program is amtsimMain (apps/amtsim.cpp).
#include "Amtsim.h"

int main(int argc, char** argv) { return amtsimMain(argc, argv); }
