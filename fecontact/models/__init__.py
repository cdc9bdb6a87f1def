"""The shoulder models: algebraic ball-socket (S1); finite-element models follow."""
