"""Meshes for brakefe's import and NAFEMS validation tests, generated with Gmsh.

Usage: python3 meshes.py OUTDIR   (needs the `gmsh` PyPI package; runs headless)

Writes MSH 4.1 files, ASCII unless the name ends in `_bin.msh`:
- box_tet10.msh, box_tet10_bin.msh: unit cube, Tet10; box_hex20.msh, box_hex20_bin.msh:
  unit cube, transfinite Hex20 (serendipity). Physical groups: volume "solid", surfaces
  "xmin" … "zmax" (from the face centres), and an unnamed surface group 77 on z = 1.
- square_tri6.msh, square_quad8_bin.msh: unit square, Tri6 / Quad8, curves "xmin" …
  "ymax", surface "plate".
- t4_tri6.msh, t4_quad8.msh, t4_quad8_bin.msh: the NAFEMS T4 plate 0.6 m × 1.0 m, curves
  "ab" (y = 0), "left" (x = 0), "right" (x = 0.6), "top" (y = 1.0), surface "plate".
- t3_quad8.msh, t3_tri6_bin.msh: the NAFEMS T3 bar 0.1 m × 0.01 m, curves "x0", "x1",
  surface "bar".
- slab_tet10.msh, slab_hex20.msh: the slab 0.1 m × 0.02 m × 0.02 m (x, y, z), Tet10 /
  transfinite Hex20, surfaces "xmin" … "zmax", volume "solid" (the `model = "mesh"` tests).
- annulus_tri6.msh, annulus_quad8.msh: the r–x section r ∈ [0.05, 0.15] m, x ∈ [0, 0.01]
  m of an annulus (r along x), curves "inner", "outer", "face" (y = 0), "back" (y =
  0.01), surface "disc".
- reference.json: Gmsh's own reference coordinates of element types 8, 9, 11, 16, 17
  (gmsh.model.mesh.getElementProperties), for the node-order test.
"""
import json
import os
import sys

import gmsh


def name_boundary(dim, entity, names, tol=1e-9):
    """Physical groups of the boundary entities of `entity`, named by the side their
    centre of mass lies on: names = {label: (axis, value)}."""
    groups = {k: [] for k in names}
    for d, tag in gmsh.model.getBoundary([(dim, entity)], oriented=False):
        c = gmsh.model.occ.getCenterOfMass(d, tag)
        for label, (axis, value) in names.items():
            if abs(c[axis] - value) < tol:
                groups[label].append(tag)
    for label, tags in groups.items():
        if tags:
            gmsh.model.setPhysicalName(dim - 1, gmsh.model.addPhysicalGroup(dim - 1, tags), label)
    return groups


def write(path, binary):
    gmsh.option.setNumber("Mesh.MshFileVersion", 4.1)
    gmsh.option.setNumber("Mesh.Binary", 1 if binary else 0)
    gmsh.write(path)
    gmsh.model.remove()


def options(order2_serendipity):
    gmsh.option.setNumber("Mesh.ElementOrder", 2)
    gmsh.option.setNumber("Mesh.SecondOrderIncomplete", 1 if order2_serendipity else 0)


def box(path, hexes, binary):
    gmsh.model.add("box")
    v = gmsh.model.occ.addBox(0, 0, 0, 1, 1, 1)
    gmsh.model.occ.synchronize()
    gmsh.model.setPhysicalName(3, gmsh.model.addPhysicalGroup(3, [v]), "solid")
    sides = {"xmin": (0, 0), "xmax": (0, 1), "ymin": (1, 0), "ymax": (1, 1),
             "zmin": (2, 0), "zmax": (2, 1)}
    groups = name_boundary(3, v, sides)
    gmsh.model.addPhysicalGroup(2, groups["zmax"], tag=77)  # unnamed: group_77
    if hexes:
        for d, t in gmsh.model.getEntities(1):
            gmsh.model.mesh.setTransfiniteCurve(t, 4)
        for d, t in gmsh.model.getEntities(2):
            gmsh.model.mesh.setTransfiniteSurface(t)
            gmsh.model.mesh.setRecombine(2, t)
        gmsh.model.mesh.setTransfiniteVolume(v)
    else:
        gmsh.option.setNumber("Mesh.MeshSizeMax", 0.3)
    options(hexes)
    gmsh.model.mesh.generate(3)
    write(path, binary)


def rectangle(path, lx, ly, quads, binary, sides, surface, n):
    gmsh.model.add("rect")
    s = gmsh.model.occ.addRectangle(0, 0, 0, lx, ly)
    gmsh.model.occ.synchronize()
    gmsh.model.setPhysicalName(2, gmsh.model.addPhysicalGroup(2, [s]), surface)
    name_boundary(2, s, sides)
    if quads:
        for d, t in gmsh.model.getEntities(1):
            x0, y0, _, x1, y1, _ = gmsh.model.getBoundingBox(d, t)
            # a horizontal curve (Gmsh pads bounding boxes by 1e-7)
            count = n[0] if abs(y1 - y0) < 1e-3 * ly else n[1]
            gmsh.model.mesh.setTransfiniteCurve(t, count + 1)
        gmsh.model.mesh.setTransfiniteSurface(s)
        gmsh.model.mesh.setRecombine(2, s)
    else:
        gmsh.option.setNumber("Mesh.MeshSizeMax", max(lx / n[0], ly / n[1]))
    options(quads)
    gmsh.model.mesh.generate(2)
    write(path, binary)


def slab(path, hexes):
    gmsh.model.add("slab")
    v = gmsh.model.occ.addBox(0, 0, 0, 0.1, 0.02, 0.02)
    gmsh.model.occ.synchronize()
    gmsh.model.setPhysicalName(3, gmsh.model.addPhysicalGroup(3, [v]), "solid")
    sides = {"xmin": (0, 0), "xmax": (0, 0.1), "ymin": (1, 0), "ymax": (1, 0.02),
             "zmin": (2, 0), "zmax": (2, 0.02)}
    name_boundary(3, v, sides)
    if hexes:
        for d, t in gmsh.model.getEntities(1):
            x0, _, _, x1, _, _ = gmsh.model.getBoundingBox(d, t)
            gmsh.model.mesh.setTransfiniteCurve(t, 6 if abs(x1 - x0) > 0.05 else 2)
        for d, t in gmsh.model.getEntities(2):
            gmsh.model.mesh.setTransfiniteSurface(t)
            gmsh.model.mesh.setRecombine(2, t)
        gmsh.model.mesh.setTransfiniteVolume(v)
    else:
        gmsh.option.setNumber("Mesh.MeshSizeMax", 0.012)
    options(hexes)
    gmsh.model.mesh.generate(3)
    write(path, False)


def annulus(path, quads):
    gmsh.model.add("annulus")
    s = gmsh.model.occ.addRectangle(0.05, 0, 0, 0.1, 0.01)
    gmsh.model.occ.synchronize()
    gmsh.model.setPhysicalName(2, gmsh.model.addPhysicalGroup(2, [s]), "disc")
    sides = {"inner": (0, 0.05), "outer": (0, 0.15), "face": (1, 0.0), "back": (1, 0.01)}
    name_boundary(2, s, sides)
    if quads:
        for d, t in gmsh.model.getEntities(1):
            x0, y0, _, x1, y1, _ = gmsh.model.getBoundingBox(d, t)
            gmsh.model.mesh.setTransfiniteCurve(t, 21 if abs(x1 - x0) > 0.05 else 3)
        gmsh.model.mesh.setTransfiniteSurface(s)
        gmsh.model.mesh.setRecombine(2, s)
    else:
        gmsh.option.setNumber("Mesh.MeshSizeMax", 0.004)
    options(quads)
    gmsh.model.mesh.generate(2)
    write(path, False)


def main(out):
    os.makedirs(out, exist_ok=True)
    gmsh.initialize()
    gmsh.option.setNumber("General.Terminal", 0)
    ref = {}
    for t in (8, 9, 11, 16, 17):
        name, dim, order, nn, coords, _ = gmsh.model.mesh.getElementProperties(t)
        ref[str(t)] = [list(coords[i * dim:(i + 1) * dim]) for i in range(nn)]
    with open(os.path.join(out, "reference.json"), "w") as f:
        json.dump(ref, f)
    box(os.path.join(out, "box_tet10.msh"), False, False)
    box(os.path.join(out, "box_tet10_bin.msh"), False, True)
    box(os.path.join(out, "box_hex20.msh"), True, False)
    box(os.path.join(out, "box_hex20_bin.msh"), True, True)
    sq = {"xmin": (0, 0), "xmax": (0, 1), "ymin": (1, 0), "ymax": (1, 1)}
    rectangle(os.path.join(out, "square_tri6.msh"), 1, 1, False, False, sq, "plate", (6, 6))
    rectangle(os.path.join(out, "square_quad8_bin.msh"), 1, 1, True, True, sq, "plate", (5, 4))
    t4 = {"ab": (1, 0.0), "left": (0, 0.0), "right": (0, 0.6), "top": (1, 1.0)}
    rectangle(os.path.join(out, "t4_tri6.msh"), 0.6, 1.0, False, False, t4, "plate", (24, 40))
    rectangle(os.path.join(out, "t4_quad8.msh"), 0.6, 1.0, True, False, t4, "plate", (24, 40))
    rectangle(os.path.join(out, "t4_quad8_bin.msh"), 0.6, 1.0, True, True, t4, "plate", (24, 40))
    t3 = {"x0": (0, 0.0), "x1": (0, 0.1)}
    rectangle(os.path.join(out, "t3_quad8.msh"), 0.1, 0.01, True, False, t3, "bar", (20, 1))
    rectangle(os.path.join(out, "t3_tri6_bin.msh"), 0.1, 0.01, False, True, t3, "bar", (40, 4))
    slab(os.path.join(out, "slab_tet10.msh"), False)
    slab(os.path.join(out, "slab_hex20.msh"), True)
    annulus(os.path.join(out, "annulus_tri6.msh"), False)
    annulus(os.path.join(out, "annulus_quad8.msh"), True)
    gmsh.finalize()


if __name__ == "__main__":
    if len(sys.argv) != 2:
        sys.exit("usage: meshes.py OUTDIR")
    main(sys.argv[1])
