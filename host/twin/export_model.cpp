// gaitlab-twin-model: prints the twin's MJCF for the default robot (optionally with a payload in
// grams as the first argument), e.g. to refresh models/quadruped.xml or to open it in a viewer.
#include <cstdlib>
#include <exception>
#include <iostream>
#include <string>

#include "twin/model_builder.h"

int main(int argc, char** argv) {
    try {
        gl::twin::TwinOptions o;
        if (argc > 1) {
            char* end = nullptr;
            o.payload_g = std::strtod(argv[1], &end);
            if (end == argv[1] || *end != '\0') {
                std::cerr << "gaitlab-twin-model: payload '" << argv[1] << "' is not a number of grams\n";
                return 2;
            }
        }
        std::cout << gl::twin::build_mjcf(o);
        return 0;
    } catch (const std::exception& e) {
        std::cerr << "gaitlab-twin-model: " << e.what() << '\n';
        return 1;
    }
}
