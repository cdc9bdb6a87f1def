"""Studies built on the models: validation of the FE ball-socket against the algebraic model."""
