# io: parameter and scenario files, measured data, CSV, output files, plots.
amt_add_layer(io DEPENDS rigs PUBLIC_LIBS yaml-cpp nlohmann_json::nlohmann_json)
