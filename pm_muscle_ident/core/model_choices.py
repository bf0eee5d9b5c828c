"""The choices a fit offers, and the conditions a model may carry (standard library only).

The command line builds its help and checks its arguments from these, so that
``pm-muscle --help`` and an argument error need none of the numerics.
"""

STRUCTURES = ('armax', 'arx', 'oe', 'bj')
"""The model structures, MATLAB's (see :mod:`pm_muscle_ident.core.fit`)."""
MAX_ORDER = 3
"""The highest model order fitted."""
MAX_DELAY = 20
"""The delays a delay search tries first (1…20); it widens while its best is at the last."""
CRITERIA = ('aic', 'bic')
"""The criteria an order is chosen by (MATLAB ``selstruc``'s 'aic' and 'mdl')."""
LOAD_RANGE_KG = (0.0, 1000.0)
SUPPLY_RANGE_BAR = (0.0, 100.0)
"""The operating conditions a model may carry: the offline tool's ``--load-kg`` and
``--supply-bar`` take these, and a bag's recorded condition is held to them."""
