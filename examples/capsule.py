"""A passive capsule added to the articular-contact model as a new part, without editing the
package, and what it does at the lowest angles.

Below about 3 degrees the model has no equilibrium with the head in the socket: the load has
almost no moment, the muscles (whose forces follow the middle deltoid) fall slack, and the
arm's weight pulls the head over the inferior rim, because nothing passive holds it. The
capsule is lumped here as one tension-only spring from a scapular anchor above the joint to
the head centre, the simplest restraint of inferior translation: it makes no moment about
the head centre, so it leaves the muscle forces alone, and it carries load only once the
head has dropped by more than its laxity. (A capsule that wraps over the head, or separate
superior ligaments, would need more geometry; the part contract is the same.)

Run: python examples/capsule.py
"""

from dataclasses import dataclass

import numpy as np

from fecontact import ShoulderParameters
from fecontact.fe.truss import Truss
from fecontact.shoulder2d.fe_model import ShoulderFE


@dataclass
class Capsule:
    """A tension-only spring from ``anchor_mm`` (on the scapula) to the head centre.

    Its slack length is the anchor's distance from the head centre at rest plus
    ``laxity_mm``; beyond it the spring pulls with ``stiffness_N_per_mm`` per mm of stretch.
    """

    anchor_mm: tuple = (0.0, 20.0)
    laxity_mm: float = 0.6
    stiffness_N_per_mm: float = 50.0

    def build(self, model):                      # the Part contract of fecontact.shoulder2d.fe_parts
        anchor = model.pointset.add_fixed(self.anchor_mm)
        self.slack_length_mm = float(np.hypot(*self.anchor_mm)) + self.laxity_mm
        self.truss = Truss([model.centre], [anchor], self.slack_length_mm,
                           self.stiffness_N_per_mm * self.slack_length_mm, tension_only=True)
        return [self.truss]

    def outputs(self, model, st):
        return {"capsule_N": float(self.truss.axial_forces(st.x)[0])}


params = ShoulderParameters()
angles = np.array([0.0, 1.0, 2.0, 3.0, 5.0, 10.0, 30.0, 90.0, 150.0, 175.0])
capsule = Capsule()
without = ShoulderFE(params, head="free").sweep(angles)
with_capsule = ShoulderFE(params, head="free", parts=[capsule]).sweep(angles)
rows = {r["alpha_deg"]: r for r in with_capsule.rows}
plain = {r["alpha_deg"]: r for r in without.rows}

print(f"without the capsule: {without.message}")
print(f"with the capsule:    {with_capsule.message}")
print(" alpha  translation (mm)       capsule (N)   F_MD (N)   F_GH (N)")
print("        without     with")
for a in angles:
    r = rows[a]
    before = f"{plain[a]['translation_mm']:7.3f}" if a in plain else "    ---"
    print(f"{a:6.0f} {before} {r['translation_mm']:8.3f} {r['capsule_N']:13.2f} {r['forces'][0]:10.2f} "
          f"{np.linalg.norm(r['F_GH']):10.2f}")
