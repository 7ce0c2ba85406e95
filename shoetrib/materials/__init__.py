"""Viscoelastic material arithmetic built on the material contract: master curves, shift laws, fits and the run's frequency band."""
