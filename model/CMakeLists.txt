# model: the AMT plant assembled from the elements; parameters; unmodelled effects.
amt_add_layer(model DEPENDS forces hydraulics PUBLIC_LIBS yaml-cpp nlohmann_json::nlohmann_json PRIVATE_LIBS Eigen3::Eigen)
