# diagnosis: the sim-to-real gap diagnosis (amtsim diagnose), as stage functions.
amt_add_layer(diagnosis DEPENDS studies PRIVATE_LIBS Boost::headers)
