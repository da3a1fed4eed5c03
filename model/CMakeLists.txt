# model: the AMT plant assembled from the elements; parameters; unmodelled effects.
amt_add_layer(model DEPENDS forces hydraulics PRIVATE_LIBS Eigen3::Eigen)
