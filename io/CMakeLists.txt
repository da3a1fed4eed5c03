# io: parameter and scenario files, measured data, CSV, output files, plots;
# OpenSSL (libcrypto) for the SHA-256 of the files a run read (io/Sha256).
amt_add_layer(io DEPENDS rigs PUBLIC_LIBS yaml-cpp nlohmann_json::nlohmann_json PRIVATE_LIBS OpenSSL::Crypto)
