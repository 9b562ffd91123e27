# The controller program: startup, the cycle loop, fault handling.
