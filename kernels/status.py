"""Values of the status flag (`status[0]`) that the 2-D and 3-D explicit kernels raise: the element kernels
when an element inverts, the ledger kernels on a non-finite sum or an energy blow-up. The host turns a
non-zero value into a SimulationError (shoetrib.explicit.checks)."""

import warp as wp

STATUS_OK = wp.constant(0)
STATUS_NOT_FINITE = wp.constant(1)
STATUS_ENERGY_BLOWUP = wp.constant(2)
STATUS_ELEMENT_INVERTED = wp.constant(3)
