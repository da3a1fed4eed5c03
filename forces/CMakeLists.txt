# forces: the Force::Custom elements and the unilateral contacts.
amt_add_layer(forces DEPENDS core)
