"""Regenerate the shipped cartilage meshes: python meshes/generate.py

Glenoid cartilage layer of Terrier et al. 2008 (articular arc R 26 centred (2, 0), bone arc
R 30 centred (4, 0), +-33 degree rims through the articular centre), 4-node
quadrilaterals, boundaries tagged articular / bone / superior_rim / inferior_rim."""

from pathlib import Path

from fecontact.shoulder2d.mesh import cartilage_mesh, load_mesh, save_mesh

HERE = Path(__file__).parent

for size in (0.7, 0.35, 0.175):
    path = HERE / f"glenoid_cartilage_{size:g}mm.vtu"
    save_mesh(cartilage_mesh(size), path)
    m = load_mesh(path)
    print(f"{path.name}: {m.nvertices} nodes, {m.nelements} elements")
