# rigs: the benches, each a plant of one subsystem with its boundary inputs.
amt_add_layer(rigs DEPENDS control)
