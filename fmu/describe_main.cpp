/** @file
amt_fmu_describe OUT: writes the FMU's modelDescription.xml (fmu/ModelDescription.h)
to OUT; the build packs it into amtsim_driveline.fmu. */
#include "fmu/ModelDescription.h"
#include "io/OutputFiles.h"

#include <exception>
#include <iostream>

int main(int argc, char** argv) {
    if (argc != 2) {
        std::cerr << "usage: amt_fmu_describe OUT.xml\n";
        return 2;
    }
    try {
        amt::writeFileAtomically(argv[1], amt::modelDescriptionXml());
    } catch (const std::exception& e) {
        std::cerr << "amt_fmu_describe: " << e.what() << "\n";
        return 1;
    }
    return 0;
}
