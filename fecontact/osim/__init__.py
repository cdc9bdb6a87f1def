"""Muscle recruitment on OpenSim musculoskeletal models (any model; shipped: the
thoracoscapular shoulder model of Seth et al. 2019 as Hasan et al. 2025 solved the
Orthoload S8R raises).

Units: SI inside (m, N, N m, rad, s), as OpenSim; motion files give rotations in degrees
when their header says ``inDegrees=yes``; the glenohumeral force is also reported in body
weights. The OpenSim part (``linear_maps``) needs the optional package ``opensim``
(``pip install 'fecontact[opensim]'``); everything else works from its cached maps.
"""
