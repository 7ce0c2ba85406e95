"""What every explicit solver (2-D micro, 3-D solid) shares: time-step and stability checks."""
