# control: sampled controllers in the loop of the plant (the built-in shift
# controller, plugins loaded from shared libraries), above the model.
amt_add_layer(control DEPENDS model PRIVATE_LIBS ${CMAKE_DL_LIBS})
