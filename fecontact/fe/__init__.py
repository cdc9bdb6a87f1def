"""The finite-element kernel: points and rigid bodies as kinematic maps, components that
each contribute a residual and a Jacobian (continuum, trusses, contact, loads, the ratio
element, constraints), their assembly into one coupled system, the materials, and the
Newton solver with its incremental driver.

None of it knows about shoulders (``fecontact.shoulder2d`` composes it). It has no unit
system of its own: it is consistent in whatever units its inputs are (the 2D shoulder uses
mm, N, MPa). Contracts: ``contribution.Component`` (what the assembly sums) and
``contribution.OwnsUnknowns`` (a component that owns a block of unknowns).
"""
