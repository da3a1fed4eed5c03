# hydraulics: oil, orifice, valve, pipeline and actuator chambers (auxiliary states).
amt_add_layer(hydraulics DEPENDS core)
